#include "brigade/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "brigade/core/log.hpp"
#include "brigade/sim/thermal_camera.hpp"
#include "brigade/msgs/msgs.hpp"

namespace brigade::sim {

void Digest::add(const void* data, std::size_t size) {
  // FNV-1a over 8-byte words (then the tail bytes): scans are large, and byte-wise hashing of
  // every point cost a tenth of the simulation.
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h_ = (h_ ^ w) * 0x100000001b3ull;
  }
  for (; i < size; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ull;
}

struct Simulation::Robot {
  std::size_t index = 0;
  RobotSpec spec;
  std::unique_ptr<comm::Bus> bus;
  std::optional<UavDynamics> uav;
  std::optional<UgvDynamics> ugv;
  std::optional<LidarModel> lidar;
  std::optional<ImuModel> imu;
  std::optional<AltimeterModel> altimeter;
  std::optional<GpsModel> gps;
  std::vector<ThermalCamera> cameras;
  std::vector<std::uint64_t> camera_counts;
  std::optional<PlanarLidarModel> lidar2d;
  std::uint64_t lidar2d_count = 0;
  std::optional<PanTiltUnit> pan_tilt;
  std::optional<WaterJet> jet;
  Pose3 nozzle_error = Pose3::Identity();  ///< the scenario's mounting error, unknown to the robot
  std::vector<Pose3> camera_errors;        ///< per camera
  bool pump_on = false;
  double water_ml = 0;
  std::vector<Blanket> blankets;  ///< carried; the front one hangs on the magnets
  bool rolling_magnets = true, dropping_magnets = true;
  RandomStream stream{0};
  Eigen::Vector3d gust = Eigen::Vector3d::Zero();
  bool crashed = false;
  std::uint64_t lidar_count = 0, imu_count = 0, alt_count = 0, gps_count = 0;
  std::deque<std::pair<Time, Pose3>> history;  ///< body poses of the last physics steps
  comm::Subscription cmd_sub, mode_sub, pump_sub, pan_tilt_sub, magnet_sub;
  bool uavKind() const { return uav.has_value(); }

  Pose3 pose() const { return uav ? uav->pose() : ugv->pose(); }
  Eigen::Vector3d position() const { return uav ? uav->position() : ugv->position(); }
  double radius() const { return uav ? uav->params().radius_m : ugv->params().radius_m; }
  Eigen::Vector3d centre() const { return position() + Eigen::Vector3d(0, 0, radius()); }
  Eigen::Vector3d velocity() const {
    if (uav) return uav->velocity();
    return Eigen::Vector3d(std::cos(ugv->yaw()), std::sin(ugv->yaw()), 0) * ugv->speed();
  }
  /// Body pose at time t, interpolated between physics steps.
  Pose3 poseAt(Time t) const {
    if (history.empty()) return pose();
    if (t <= history.front().first) return history.front().second;
    for (std::size_t i = 1; i < history.size(); ++i) {
      if (history[i].first >= t) {
        const auto& [t0, p0] = history[i - 1];
        const auto& [t1, p1] = history[i];
        const double a = toSeconds(t - t0) / toSeconds(t1 - t0);
        Pose3 p = Pose3::Identity();
        p.translation() = (1 - a) * p0.translation() + a * p1.translation();
        p.linear() = Eigen::Quaterniond(p0.linear()).slerp(a, Eigen::Quaterniond(p1.linear())).toRotationMatrix();
        return p;
      }
    }
    return history.back().second;
  }
};

struct Simulation::FireState {
  double water_ml = 0;
  std::vector<double> water_ml_by_robot;  ///< per robot, in team order
  Attacker by = Attacker::None;
  std::vector<GroundCover> covers;
  std::vector<std::size_t> cover_robot;  ///< who dropped each cover
  double phase[3] = {0, 0, 0};  ///< flame flicker
  std::vector<float> wetness;    ///< ml per cell of the plate's grid at wet_updated (empty: dry)
  Time wet_updated{};
};

namespace {

/// Lets the plate's wet cells dry (reheat) from their last update to `now`.
void dryUntil(std::vector<float>& wetness, Time& updated, Time now, double fade_time_s) {
  const double k = std::exp(-std::max(0.0, toSeconds(now - updated)) / fade_time_s);
  for (float& w : wetness) w = static_cast<float>(w * k);
  updated = now;
}

}  // namespace

struct Simulation::ReleasedBlanket {
  std::size_t robot = 0;
  Blanket blanket;
  bool landed = false;
};

Simulation::Simulation(Scenario scenario, comm::InProcessNetwork& network)
    : scenario_(std::move(scenario)), network_(&network), random_(RandomStream(scenario_.spec.seed).child("sim")) {
  caster_ = std::make_unique<RayCaster>(scenario_.world.mesh);
  const auto& origin = scenario_.spec.geo_origin;
  for (std::size_t i = 0; i < scenario_.spec.robots.size(); ++i) {
    auto r = std::make_unique<Robot>();
    r->index = i;
    r->spec = scenario_.spec.robots[i];
    const auto& prof = r->spec.loaded;
    r->stream = random_.child(r->spec.name);
    r->bus = std::make_unique<comm::Bus>(network, r->spec.name);
    if (prof.kind == "uav") {
      r->uav.emplace(prof.uav, r->spec.start, r->spec.yaw);
      r->altimeter.emplace(prof.altimeter, r->stream.child("altimeter"));
      GpsParams gps = prof.gps;
      gps.faults.insert(gps.faults.end(), r->spec.gps_faults.begin(), r->spec.gps_faults.end());
      r->gps.emplace(gps, GeoPoint{origin[0], origin[1], origin[2]}, r->stream.child("gps"));
    } else {
      r->ugv.emplace(prof.ugv, r->spec.start, r->spec.yaw);
    }
    r->lidar.emplace(prof.lidar);
    r->imu.emplace(prof.imu, r->stream.child("imu"));
    for (std::size_t c = 0; c < prof.thermal_cameras.size(); ++c)
      r->cameras.emplace_back(prof.thermal_cameras[c], r->stream.child("thermal").child(prof.thermal_cameras[c].name));
    r->camera_counts.assign(r->cameras.size(), 0);
    if (prof.lidar2d.enabled) r->lidar2d.emplace(prof.lidar2d);
    if (prof.has_pan_tilt) r->pan_tilt.emplace(prof.pan_tilt);
    if (prof.has_pump) r->jet.emplace(prof.pump);
    r->camera_errors.assign(r->cameras.size(), Pose3::Identity());
    for (const auto& m : scenario_.spec.mounting_errors) {
      if (m.robot != r->spec.name) continue;
      r->nozzle_error = m.nozzle.pose();
      for (const auto& ce : m.cameras)
        for (std::size_t c = 0; c < r->cameras.size(); ++c)
          if (r->cameras[c].params().name == ce.camera) r->camera_errors[c] = ce.pose();
    }
    r->water_ml = prof.has_pump ? 1000.0 * prof.water_litres : 0.0;
    if (r->uav)
      for (int b = 0; b < prof.blankets; ++b)
        r->blankets.emplace_back(prof.blanket, scenario_.spec.fire_targets.blanket_m, r->stream.child("blanket").child(static_cast<std::uint64_t>(b)));
    Robot* raw = r.get();
    const std::string& name = r->spec.name;
    r->cmd_sub = r->bus->subscribe<msgs::VelocityCommand>(name + "/cmd_vel", [raw](const msgs::VelocityCommand& c) {
      if (raw->crashed) return;
      if (raw->uav) raw->uav->command(c);
      else raw->ugv->command(c);
    });
    r->mode_sub = r->bus->subscribe<msgs::FlightModeCommand>(name + "/flight_mode", [raw](const msgs::FlightModeCommand& c) {
      if (raw->crashed || !raw->uav) return;
      if (c.action == msgs::FlightModeCommand::Action::TakeOff) raw->uav->takeOff();
      else raw->uav->land();
    });
    r->pump_sub = r->bus->subscribe<msgs::PumpCommand>(name + "/pump", [raw](const msgs::PumpCommand& c) {
      raw->pump_on = c.on && raw->jet && !raw->crashed;
    });
    r->pan_tilt_sub = r->bus->subscribe<msgs::PanTiltCommand>(name + "/pan_tilt", [raw](const msgs::PanTiltCommand& c) {
      if (raw->pan_tilt && !raw->crashed) raw->pan_tilt->command(c);
    });
    r->magnet_sub = r->bus->subscribe<msgs::MagnetCommand>(name + "/magnets", [this, raw](const msgs::MagnetCommand& c) {
      if (raw->blankets.empty() || raw->crashed) return;
      using Group = msgs::MagnetCommand::Group;
      if (c.group != Group::Dropping) raw->rolling_magnets = c.energized;
      if (c.group != Group::Rolling) raw->dropping_magnets = c.energized;
      Blanket& b = raw->blankets.front();
      b.setMagnets(raw->rolling_magnets, raw->dropping_magnets);
      if (!b.attached()) {
        released_.push_back({raw->index, std::move(b), false});
        raw->blankets.erase(raw->blankets.begin());
        raw->rolling_magnets = raw->dropping_magnets = true;  // re-armed for the next blanket
        ++stats_.blankets_released;
      }
    });
    robots_.push_back(std::move(r));
  }
  fire_state_.resize(scenario_.fires.size());
  for (auto& st : fire_state_) st.water_ml_by_robot.assign(robots_.size(), 0.0);
  stats_.fire_seen.assign(scenario_.fires.size(), false);
  for (std::size_t i = 0; i < fire_state_.size(); ++i) {
    auto rng = random_.child("flame").at(i);
    for (double& p : fire_state_[i].phase) p = 2 * kPi * rng.uniform();
  }
}

Simulation::~Simulation() = default;

std::size_t Simulation::robotCount() const { return robots_.size(); }

Simulation::Truth Simulation::truth(std::size_t i) const {
  const auto& r = *robots_.at(i);
  return {r.pose(), r.velocity(), r.uav && r.uav->mode() != UavDynamics::Mode::Landed, r.crashed};
}

void Simulation::scheduleEvery(Duration period, Duration phase, std::function<void()> fn) {
  comm::scheduleEvery(*network_, "sim", network_->now() + phase, period, std::move(fn));
}

void Simulation::readAnemometer(double dt) {
  // The mast feels the mean wind and a gust of its own (the same Ornstein-Uhlenbeck statistics as
  // the robots', an independent draw), read with the sensor's noise.
  const WindSpec& wind = scenario_.spec.wind;
  auto rng = random_.child("anemometer").at(mast_readings_++);
  const double decay = std::exp(-dt / wind.gust_time_constant_s);
  const double kick = wind.gust_stddev * std::sqrt(1 - decay * decay);
  msgs::Wind m;
  m.header = {network_->now(), "map"};
  for (int k = 0; k < 3; ++k) {
    mast_gust_[k] = decay * mast_gust_[k] + kick * rng.normal() * (k == 2 ? 0.3 : 1.0);
    m.velocity[k] = wind.mean[k] + mast_gust_[k] + wind.anemometer_noise_m_s * rng.normal();
  }
  m.variance = wind.gust_stddev * wind.gust_stddev + wind.anemometer_noise_m_s * wind.anemometer_noise_m_s;
  mast_bus_->publish("station/wind", std::move(m));
}

void Simulation::start() {
  const Duration dt = secondsToDuration(1.0 / scenario_.spec.physics_rate_hz);
  scheduleEvery(dt, dt, [this, dt] { physicsStep(toSeconds(dt)); });
  for (const auto& reset_spec : scenario_.spec.resets)
    for (auto& rp : robots_)
      if (rp->spec.name == reset_spec.robot) {
        Robot* r = rp.get();
        network_->schedule("sim", Time{} + secondsToDuration(reset_spec.time_s), [this, r] { reset(*r); });
      }
  if (const double rate = scenario_.spec.wind.anemometer_rate_hz; rate > 0) {
    mast_bus_ = std::make_unique<comm::Bus>(*network_, "station_mast");
    scheduleEvery(secondsToDuration(1.0 / rate), secondsToDuration(1.0 / rate), [this, rate] { readAnemometer(1.0 / rate); });
  }
  for (auto& rp : robots_) {
    Robot* r = rp.get();
    // Sensors of different robots fire a little apart, as unsynchronised hardware does.
    const Duration phase = std::chrono::microseconds(1700 * (r->index + 1));
    const auto& prof = r->spec.loaded;
    scheduleEvery(secondsToDuration(1.0 / prof.lidar.rate_hz), secondsToDuration(1.0 / prof.lidar.rate_hz) + phase,
                  [this, r] { scanLidar(*r, network_->now()); });
    for (std::size_t c = 0; c < r->cameras.size(); ++c) {
      const Duration period = secondsToDuration(1.0 / r->cameras[c].params().rate_hz);
      scheduleEvery(period, period + phase + std::chrono::microseconds(3100 * c), [this, r, c] { captureThermal(*r, c, network_->now()); });
    }
    if (r->lidar2d) {
      const Duration period = secondsToDuration(1.0 / r->lidar2d->params().rate_hz);
      scheduleEvery(period, period + phase, [this, r] {
        if (r->crashed) return;
        const Time now = network_->now();
        Pose3 mount = Pose3::Identity();
        mount.translation() = r->lidar2d->params().offset;
        // Cast from mid-sweep: a 25 ms sweep barely skews at UGV speeds.
        const Pose3 pose = r->poseAt(now - secondsToDuration(0.5 / r->lidar2d->params().rate_hz)) * mount;
        auto scan = r->lidar2d->scan(*caster_, pose, now - secondsToDuration(1.0 / r->lidar2d->params().rate_hz),
                                     r->stream.child("lidar2d").child(r->lidar2d_count++), r->spec.name + "/laser");
        ++stats_.planar_scans;
        stats_.digest.add(scan.ranges.data(), scan.ranges.size() * sizeof(float));
        r->bus->publish(r->spec.name + "/scan", std::move(scan));
      });
    }
    if (r->pan_tilt) {
      scheduleEvery(std::chrono::milliseconds(50), phase, [this, r] {
        msgs::PanTiltState m{{network_->now(), r->spec.name + "/base_link"}, r->pan_tilt->pan(), r->pan_tilt->tilt()};
        r->bus->publish(r->spec.name + "/pan_tilt/state", std::move(m));
      });
    }
    if (r->uav) {
      // DJI's flight_status at 10 Hz: what the autopilot says, not the truth's "airborne".
      scheduleEvery(std::chrono::milliseconds(100), phase, [this, r] {
        msgs::FlightStatus m;
        m.header = {network_->now(), r->spec.name + "/base_link"};
        switch (r->uav->mode()) {
          case UavDynamics::Mode::Landed: m.mode = msgs::FlightStatus::Mode::OnGround; break;
          case UavDynamics::Mode::TakingOff: m.mode = msgs::FlightStatus::Mode::TakingOff; break;
          case UavDynamics::Mode::Flying: m.mode = msgs::FlightStatus::Mode::InAir; break;
          case UavDynamics::Mode::Landing: m.mode = msgs::FlightStatus::Mode::Landing; break;
        }
        r->bus->publish(r->spec.name + "/flight_status", std::move(m));
      });
    }
    scheduleEvery(std::chrono::milliseconds(500), phase, [this, r] {
      msgs::PayloadState m{{network_->now(), r->spec.name + "/base_link"}, r->water_ml / 1000.0, r->pump_on, static_cast<int>(r->blankets.size())};
      r->bus->publish(r->spec.name + "/payload", std::move(m));
    });
    scheduleEvery(secondsToDuration(1.0 / prof.imu.rate_hz), phase, [this, r] {
      if (r->crashed) return;
      const Pose3 p = r->pose();
      // The gyro measures every body rate (a UAV tilts as it accelerates): the rotation over the
      // last physics step (the IMU fires between steps, so not "10 ms before now").
      Eigen::Vector3d w(0, 0, r->uav ? r->uav->yawRate() : r->ugv->yawRate());
      if (r->history.size() >= 2) {
        const auto& [t1, p1] = r->history[r->history.size() - 1];
        const auto& [t0, p0] = r->history[r->history.size() - 2];
        const Eigen::AngleAxisd turn(p0.linear().transpose() * p1.linear());
        if (turn.angle() > 0 && t1 > t0) w = turn.axis() * turn.angle() / toSeconds(t1 - t0);
      }
      const Eigen::Vector3d a = r->uav ? r->uav->acceleration() : Eigen::Vector3d::Zero();
      auto m = r->imu->measure(p, w, a, network_->now(), r->imu_count++);
      m.header.frame_id = r->spec.name + "/imu";
      stats_.digest.add(m.orientation.coeffs().data(), 4 * sizeof(double));
      ++stats_.imu_messages;
      r->bus->publish(r->spec.name + "/imu", std::move(m));
    });
    if (r->uav) {
      scheduleEvery(secondsToDuration(1.0 / prof.altimeter.rate_hz), phase, [this, r] {
        if (r->crashed) return;
        auto m = r->altimeter->measure(*caster_, r->position() + Eigen::Vector3d(0, 0, 0.05), network_->now(), r->alt_count++);
        if (!m) return;
        m->header.frame_id = r->spec.name + "/altimeter";
        stats_.digest.add(m->height_m);
        ++stats_.altimeter_messages;
        r->bus->publish(r->spec.name + "/altitude", std::move(*m));
      });
      scheduleEvery(secondsToDuration(1.0 / prof.gps.rate_hz), phase, [this, r] {
        if (r->crashed) return;
        auto m = r->gps->measure(*caster_, r->position() + Eigen::Vector3d(0, 0, 0.3), network_->now(), r->gps_count++);
        m.header.frame_id = r->spec.name + "/gps";
        if (m.status == msgs::GpsFix::Status::NoFix) ++stats_.gps_no_fix;
        else ++stats_.gps_fixes;
        stats_.digest.add(m.latitude_deg);
        stats_.digest.add(m.longitude_deg);
        stats_.digest.add(m.altitude_m);
        r->bus->publish(r->spec.name + "/gps/fix", std::move(m));
      });
    }
  }
}

void Simulation::reset(Robot& r) {
  // A reset refills water, swaps the battery and gives back the profile's blankets.
  const auto& prof = r.spec.loaded;
  r.water_ml = prof.has_pump ? 1000.0 * prof.water_litres : 0.0;
  r.pump_on = false;
  if (r.uav) {
    r.blankets.clear();
    for (int b = 0; b < prof.blankets; ++b)
      r.blankets.emplace_back(prof.blanket, scenario_.spec.fire_targets.blanket_m,
                              r.stream.child("blanket").child(static_cast<std::uint64_t>(100 * (stats_.resets + 1) + b)));
    r.rolling_magnets = r.dropping_magnets = true;
  }
  manual_mode_ = true;
  ++stats_.resets;
  logger("sim")->info("reset of {} at t = {:.1f} s: the run is now in manual mode", r.spec.name, network_->now().seconds());
}

Pose3 Simulation::mountPose(const Robot& r, const Pose3& body, const std::string& mount) const {
  return mount == "pan_tilt" && r.pan_tilt ? body * r.pan_tilt->headPose() : body;
}

FireAppearance Simulation::appearance(std::size_t i, Time t) const {
  const Fire& f = scenario_.fires.at(i);
  const FireState& st = fire_state_.at(i);
  FireAppearance a;
  const double s = t.seconds();
  if (f.flame) {
    // Flicker: two incommensurate tones in height, one in temperature, with seeded phases.
    a.flame_height_m = f.flame_height_m * (0.8 + 0.15 * std::sin(2 * kPi * 1.3 * s + st.phase[0]) + 0.05 * std::sin(2 * kPi * 5.1 * s + st.phase[1]));
    a.flame_celsius = f.flame_celsius * (0.9 + 0.1 * std::sin(2 * kPi * 2.2 * s + st.phase[2]));
  }
  a.covers = st.covers;
  if (!st.wetness.empty()) {
    // A film of soak_mm cools a cell 63 % of the way to the water; the plate reheats meanwhile.
    const auto& wet = scenario_.spec.wet_spots;
    const double cell = 2 * f.half_size_m / wet.cells;
    const double soak_ml = wet.soak_mm * 1e3 * cell * cell;
    const double k = std::exp(-std::max(0.0, toSeconds(t - st.wet_updated)) / wet.fade_time_s);
    const double span = std::max(0.0, f.celsius - wet.water_celsius);
    a.cooling.resize(st.wetness.size());
    for (std::size_t c = 0; c < st.wetness.size(); ++c)
      a.cooling[c] = static_cast<float>(span * (1 - std::exp(-k * st.wetness[c] / soak_ml)));
    a.cooling_cells = wet.cells;
  }
  return a;
}

void Simulation::captureThermal(Robot& r, std::size_t c, Time now) {
  if (r.crashed) return;
  const ThermalCamera& cam = r.cameras[c];
  std::vector<FireAppearance> looks(scenario_.fires.size());
  for (std::size_t i = 0; i < looks.size(); ++i) looks[i] = appearance(i, now);
  const Pose3 pose = mountPose(r, r.poseAt(now), cam.params().mount) * cam.mountPose() * r.camera_errors[c];
  std::vector<HotSpot> hot;
  for (const auto& h : scenario_.hot_objects)
    if (auto spot = h.seenFrom(pose.translation(), now, scenario_.spec.sun)) hot.push_back(*spot);
  const ThermalScene scene{&scenario_.world, caster_.get(), scenario_.fires, looks, hot};
  const std::string frame = r.spec.name + "/thermal_" + cam.params().name + "_optical";
  auto out = cam.render(scene, pose, now, r.camera_counts[c]++, frame);
  for (std::size_t i = 0; i < out.fire_pixels.size(); ++i)
    if (out.fire_pixels[i] >= 3) stats_.fire_seen[i] = true;
  ++stats_.thermal_frames;
  stats_.digest.add(out.image.celsius.data(), out.image.celsius.size() * sizeof(float));
  r.bus->publish(r.spec.name + "/thermal/" + cam.params().name + "/image", std::move(out.image));
}

void Simulation::stepActuators(Robot& r, double dt, Time now) {
  const Pose3 body = r.pose();
  Eigen::Vector3d wind = scenario_.spec.wind.mean + r.gust;
  if (r.pan_tilt) r.pan_tilt->step(dt);
  if (r.jet) {
    if (r.pump_on && r.water_ml > 0 && !r.crashed) {
      const double ml = std::min(r.jet->params().flow_ml_s * dt, r.water_ml);
      r.water_ml -= ml;
      stats_.water_emitted_ml += ml;
      const Pose3 nozzle = mountPose(r, body, r.jet->params().mount) * r.jet->nozzleMountPose() * r.nozzle_error;
      auto rng = r.stream.child("jet").at(physics_steps_);
      r.jet->emit(nozzle, r.velocity(), ml, rng);
      if (r.water_ml <= 0) r.pump_on = false;
    }
    if (!r.jet->drops().empty()) {
      // Under a roof or slab the jet is sheltered from the wind.
      const Eigen::Vector3f up_from = body.translation().cast<float>() + Eigen::Vector3f(0, 0, 0.5f);
      if (caster_->cast(Ray{up_from, {0, 0, 1}, 0.0f, 30.0f}).hit()) wind.setZero();
      std::vector<double> ml(scenario_.fires.size(), 0.0);
      std::vector<FaceHit> face_hits;
      r.jet->advance(dt, wind, *caster_, scenario_.fires, ml, &face_hits);
      const auto& wet = scenario_.spec.wet_spots;
      for (const auto& hit : face_hits) {
        FireState& st = fire_state_[hit.fire];
        const Fire& f = scenario_.fires[hit.fire];
        if (st.wetness.empty()) st.wetness.assign(static_cast<std::size_t>(wet.cells) * wet.cells, 0.0f), st.wet_updated = now;
        dryUntil(st.wetness, st.wet_updated, now, wet.fade_time_s);
        const auto cell = [&](double c) { return std::clamp(static_cast<int>(std::floor((c / f.half_size_m + 1) * 0.5 * wet.cells)), 0, wet.cells - 1); };
        // A cell holds at most three soaking films; the rest runs off the plate.
        const double cell_m = 2 * f.half_size_m / wet.cells;
        const double hold_ml = 3 * wet.soak_mm * 1e3 * cell_m * cell_m;
        float& w = st.wetness[static_cast<std::size_t>(cell(hit.uv.y())) * wet.cells + cell(hit.uv.x())];
        w = static_cast<float>(std::min(hold_ml, w + hit.ml));
      }
      const bool in_time = now.seconds() <= timeLimitSeconds();  // the judges stop counting at the limit
      for (std::size_t i = 0; i < ml.size(); ++i) {
        if (ml[i] <= 0 || !in_time) continue;
        fire_state_[i].water_ml += ml[i];
        fire_state_[i].water_ml_by_robot[r.index] += ml[i];
        stats_.water_on_target_ml += ml[i];
        if (fire_state_[i].by == Attacker::None) fire_state_[i].by = r.uav ? Attacker::Uav : Attacker::Ugv;
      }
    }
  }
  if (!r.blankets.empty()) {
    r.blankets.front().step(dt, body, r.velocity(), body.translation(), wind, [](double, double) { return 0.0; });
  }
}

double Simulation::timeLimitSeconds() const { return scenario_.spec.variant == "grand_challenge" ? 1500.0 : 900.0; }

void Simulation::blanketLanded(const ReleasedBlanket& b) {
  if (network_->now().seconds() > timeLimitSeconds()) return;
  const GroundCover cover = b.blanket.cover();
  for (std::size_t i = 0; i < scenario_.fires.size(); ++i) {
    const Fire& f = scenario_.fires[i];
    if (!f.isDisc()) continue;
    if ((cover.centre - f.position.head<2>()).norm() > cover.half_extents.norm() + f.half_size_m) continue;
    if (std::abs(b.blanket.position().z() - f.position.z()) > 0.3) continue;  // landed on something else
    fire_state_[i].covers.push_back(cover);
    fire_state_[i].cover_robot.push_back(b.robot);
    if (fire_state_[i].by == Attacker::None) fire_state_[i].by = robots_[b.robot]->uav ? Attacker::Uav : Attacker::Ugv;
  }
  logger("sim")->info("a blanket of {} landed at ({:.2f}, {:.2f}){}", robots_[b.robot]->spec.name, cover.centre.x(), cover.centre.y(),
                      b.blanket.fellRolled() ? ", still rolled" : "");
}

std::vector<FireOutcome> Simulation::fireOutcomes() const {
  std::vector<FireOutcome> out;
  for (std::size_t i = 0; i < scenario_.fires.size(); ++i) {
    const Fire& f = scenario_.fires[i];
    FireOutcome o;
    o.kind = f.kind;
    o.floor = f.floor;
    o.water_on_target_l = fire_state_[i].water_ml / 1000.0;
    o.covered_fraction = f.isDisc() ? coveredFraction(f, fire_state_[i].covers) : 0.0;
    o.by = fire_state_[i].by;
    const FireState& st = fire_state_[i];
    for (std::size_t k = 0; k < robots_.size(); ++k) {
      std::vector<GroundCover> mine;
      for (std::size_t c = 0; c < st.covers.size(); ++c)
        if (st.cover_robot[c] == k) mine.push_back(st.covers[c]);
      if (st.water_ml_by_robot[k] <= 0 && mine.empty()) continue;
      o.contributions.push_back({robots_[k]->spec.name, st.water_ml_by_robot[k] / 1000.0, f.isDisc() ? coveredFraction(f, mine) : 0.0});
    }
    out.push_back(o);
  }
  return out;
}

TrialScore Simulation::score() const {
  const auto variant = scenario_.spec.variant == "grand_challenge" ? ScoringVariant::GrandChallenge : ScoringVariant::Challenge3;
  return scoreTrial(fireOutcomes(), variant, manual_mode_);
}

double Simulation::maxAchievable() const {
  std::vector<Payload> team;
  for (const auto& r : robots_) {
    const auto& p = r->spec.loaded;
    team.push_back({p.kind == "uav", p.has_pump ? p.water_litres : 0.0, p.kind == "uav" ? p.blankets : 0});
  }
  std::vector<FireSlot> slots;
  for (const auto& f : scenario_.fires) slots.push_back({f.kind, f.floor});
  return sim::maxAchievable(team, slots);
}

void Simulation::physicsStep(double dt) {
  const Time now = network_->now();
  const auto& wind = scenario_.spec.wind;
  for (auto& rp : robots_) {
    Robot& r = *rp;
    if (r.crashed) continue;
    if (r.uav) {
      // Ornstein-Uhlenbeck gusts, exact discretisation (the UGV does not feel them).
      auto rng = r.stream.child("wind").at(physics_steps_);
      const double decay = std::exp(-dt / wind.gust_time_constant_s);
      const double kick = wind.gust_stddev * std::sqrt(1 - decay * decay);
      for (int k = 0; k < 3; ++k) r.gust[k] = decay * r.gust[k] + kick * rng.normal() * (k == 2 ? 0.3 : 1.0);
      const Eigen::Vector3f probe = (r.position() + Eigen::Vector3d(0, 0, 0.05)).cast<float>();
      const auto down = caster_->cast(Ray{probe, {0, 0, -1}, 0.0f, 100.0f});
      // Under a slab or roof (through a window, indoors) only a draught of the gust gets in, as
      // for the jet's drops; the gust state runs on, so it is back on the way out.
      const Eigen::Vector3f above = (r.centre() + Eigen::Vector3d(0, 0, r.radius())).cast<float>();
      const bool sheltered = wind.gust_stddev > 0 && caster_->cast(Ray{above, {0, 0, 1}, 0.0f, 30.0f}).hit();
      const Eigen::Vector3d gust = sheltered ? Eigen::Vector3d(wind.sheltered_gust_fraction * r.gust) : r.gust;
      r.uav->step(dt, gust, down.hit() ? probe.z() - down.t : scenario_.world.ground_z);
    } else {
      // The UGV follows the floor: probe down from above its step height at the new position.
      const double knee = r.ugv->position().z() + r.ugv->params().max_step_m + 0.05;
      r.ugv->step(dt, [&](double x, double y) {
        const auto floor = caster_->cast(Ray{Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(knee)), {0, 0, -1}, 0.0f, 100.0f});
        return floor.hit() ? knee - floor.t : scenario_.world.ground_z;
      });
    }
    stepActuators(r, dt, now);
    r.history.emplace_back(now, r.pose());
    while (r.history.size() > 2 && r.history.front().first < now - std::chrono::milliseconds(300)) r.history.pop_front();
    // Collisions with the world: the collision sphere sits on the base.
    for (const auto& solid : scenario_.world.solids) {
      if (solid.contains(r.centre(), 0.9 * r.radius())) {
        r.crashed = true;
        stats_.collisions.push_back({r.spec.name, now.seconds(), scenario_.world.surfaces[solid.surface].name});
        logger("sim")->warn("{} collided with {} at t = {:.2f} s", r.spec.name, stats_.collisions.back().with, now.seconds());
        break;
      }
    }
    msgs::Odometry truth;
    truth.header = {now, "map"};
    truth.child_frame_id = r.spec.name + "/base_link";
    truth.pose = r.pose();
    truth.linear_velocity = r.velocity();
    r.bus->publish("/sim/" + r.spec.name + "/ground_truth", std::move(truth));
  }
  // Released blankets fall under the downwash of the UAV that dropped them.
  for (auto& b : released_) {
    if (b.landed) continue;
    const Robot& r = *robots_[b.robot];
    const Eigen::Vector3d air = scenario_.spec.wind.mean + r.gust;
    b.blanket.step(dt, r.pose(), r.velocity(), r.position(), air, [&](double x, double y) {
      const auto floor = caster_->cast(Ray{Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(b.blanket.position().z() + 0.05)),
                                           {0, 0, -1}, 0.0f, 100.0f});
      return floor.hit() ? b.blanket.position().z() + 0.05 - floor.t : scenario_.world.ground_z;
    });
    if (b.blanket.state() == Blanket::State::Landed) {
      b.landed = true;
      blanketLanded(b);
    }
  }
  // Collisions between robots.
  for (std::size_t i = 0; i < robots_.size(); ++i)
    for (std::size_t j = i + 1; j < robots_.size(); ++j) {
      Robot& a = *robots_[i];
      Robot& b = *robots_[j];
      if (a.crashed && b.crashed) continue;
      if ((a.centre() - b.centre()).norm() < a.radius() + b.radius()) {
        for (Robot* r : {&a, &b}) {
          if (r->crashed) continue;
          r->crashed = true;
          stats_.collisions.push_back({r->spec.name, now.seconds(), (r == &a ? b : a).spec.name});
        }
      }
    }
  ++physics_steps_;
}

void Simulation::scanLidar(Robot& r, Time now) {
  if (r.crashed) return;
  const double sweep = r.lidar->sweepSeconds();
  const Time start = now - secondsToDuration(sweep);
  Pose3 mount = Pose3::Identity();
  mount.translation() = r.spec.loaded.lidar_offset;
  auto cloud = r.lidar->scan(*caster_, [&](double dt) { return r.poseAt(start + secondsToDuration(dt)) * mount; }, start,
                             r.stream.child("lidar").child(r.lidar_count++), r.spec.name + "/lidar");
  ++stats_.lidar_scans;
  stats_.lidar_points += cloud.size();
  stats_.lidar_rays += r.lidar->raysPerScan();
  stats_.digest.add(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
  r.bus->publish(r.spec.name + "/lidar/points", std::move(cloud));
}

}  // namespace brigade::sim
