#include "brigade/sim/simulation.hpp"

#include <cmath>
#include <cstring>
#include <optional>

#include "brigade/core/log.hpp"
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
  RandomStream stream{0};
  Eigen::Vector3d gust = Eigen::Vector3d::Zero();
  bool crashed = false;
  std::uint64_t lidar_count = 0, imu_count = 0, alt_count = 0, gps_count = 0;
  std::deque<std::pair<Time, Pose3>> history;  ///< body poses of the last physics steps
  comm::Subscription cmd_sub, mode_sub;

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
    robots_.push_back(std::move(r));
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

void Simulation::start() {
  const Duration dt = secondsToDuration(1.0 / scenario_.spec.physics_rate_hz);
  scheduleEvery(dt, dt, [this, dt] { physicsStep(toSeconds(dt)); });
  for (auto& rp : robots_) {
    Robot* r = rp.get();
    // Sensors of different robots fire a little apart, as unsynchronised hardware does.
    const Duration phase = std::chrono::microseconds(1700 * (r->index + 1));
    const auto& prof = r->spec.loaded;
    scheduleEvery(secondsToDuration(1.0 / prof.lidar.rate_hz), secondsToDuration(1.0 / prof.lidar.rate_hz) + phase,
                  [this, r] { scanLidar(*r, network_->now()); });
    scheduleEvery(secondsToDuration(1.0 / prof.imu.rate_hz), phase, [this, r] {
      if (r->crashed) return;
      const Pose3 p = r->pose();
      const Eigen::Vector3d w(0, 0, r->uav ? r->uav->yawRate() : r->ugv->yawRate());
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
      r.uav->step(dt, r.gust, down.hit() ? probe.z() - down.t : scenario_.world.ground_z);
    } else {
      // The UGV follows the floor: probe down from above its step height at the new position.
      const double knee = r.ugv->position().z() + r.ugv->params().max_step_m + 0.05;
      r.ugv->step(dt, [&](double x, double y) {
        const auto floor = caster_->cast(Ray{Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(knee)), {0, 0, -1}, 0.0f, 100.0f});
        return floor.hit() ? knee - floor.t : scenario_.world.ground_z;
      });
    }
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
