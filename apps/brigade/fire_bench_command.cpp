// brigade bench fire: per seed, one attack of each kind (UAV facade water, UGV indoor water with
// its misaligned hose, with and without the wet-spot calibration, UAV indoor water through a
// window, UAV blanket) in the simulator, from detection to the end of the attack, with the real
// robot nodes: the FirePerceptionNode, the lead's BusPlatform and BusExtinguisher, the tasks'
// FireDetection3D and the extinguishing behaviours. Evaluation code: it places each robot at its
// approach start, publishes <robot>/pose from the truth with 0.10 m / 0.02 rad of noise plus a
// slow random-walk bias (the MCL is not wired in here), flies the approach from that pose, and
// scores against the truth.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "brigade/core/clock.hpp"
#include "brigade/control/pi_servo.hpp"
#include "brigade/core/error.hpp"
#include "brigade/robot/bus_extinguisher.hpp"
#include "brigade/robot/bus_platform.hpp"
#include "brigade/robot/fire_perception_node.hpp"
#include "brigade/robot/onboard_config.hpp"
#include "brigade/sim/prior_map_export.hpp"
#include "brigade/sim/simulation.hpp"
#include "brigade/station/station.hpp"
#include "brigade/tasks/extinguish_behaviours.hpp"
#include "brigade/tasks/fire_tasks.hpp"
#include "commands.hpp"
#include "number_list.hpp"

namespace brigade::app {
namespace {

constexpr double kTick = 0.05;  ///< the harness's and the tasks' step [s]
constexpr double kApproachSpeed = 0.8;  ///< of the approach's reference [m/s]

struct Waypoint {
  Eigen::Vector3d position;
  double yaw;
};

struct AttackSpec {
  std::string name;   ///< uav_facade_water, ugv_indoor_water, ugv_indoor_water_uncorrected, ...
  std::string robot;  ///< in the scenario
  std::string fire;
  tasks::ExtinguishVariant variant;
  msgs::FireKind kind;
  Waypoint start;                  ///< where the robot is put (on the ground)
  std::vector<Waypoint> approach;  ///< then flown to, in order
  Eigen::Vector3d sweep_axis = Eigen::Vector3d::Zero();  ///< confirmation motion while detecting
  bool calibrate = true;
};

struct AttackResult {
  std::string name, robot, fire, message;
  bool detected = false, succeeded = false;
  double fire_position_err_m = -1;
  double water_emitted_l = 0, water_on_target_l = 0, covered_fraction = 0;
  int false_detections = 0;
  int wet_spots = 0;
  double attack_s = 0, sim_s = 0;
  nlohmann::json toJson(bool water) const {
    nlohmann::json j{{"attack", name}, {"robot", robot}, {"fire", fire}, {"detected", detected}, {"succeeded", succeeded},
                     {"fire_position_err_m", fire_position_err_m}, {"water_emitted_l", water_emitted_l},
                     {"false_detections", false_detections}, {"attack_s", attack_s}};
    if (water) j["water_on_target_l"] = water_on_target_l;
    else j["covered_fraction"] = covered_fraction;
    if (name.rfind("ugv", 0) == 0) j["wet_spots"] = wet_spots;
    if (!message.empty()) j["message"] = message;
    return j;
  }
};

const sim::Fire& fireNamed(const sim::Scenario& s, const std::string& name, std::size_t& index) {
  for (std::size_t i = 0; i < s.fires.size(); ++i)
    if (s.fires[i].name == name) return index = i, s.fires[i];
  throw FileError(s.file, fmt::format("bench fire needs a fire named '{}'", name));
}

// The attacks of the bench scenarios, placed from their fires (fire-calm.yaml, fire-gusty.yaml).
std::vector<AttackSpec> attacksFor(const sim::Scenario& s) {
  std::size_t i = 0;
  std::vector<AttackSpec> out;
  {  // Facade: 2.5 m out from the wall, the plate's height.
    const auto& f = fireNamed(s, "facade_0", i);
    const Eigen::Vector3d n = f.normal.normalized();
    const double yaw = std::atan2(-n.y(), -n.x());
    AttackSpec a{"uav_facade_water", "m210_1", f.name, tasks::ExtinguishVariant::UavFacadeWater, msgs::FireKind::Facade,
                 {f.position + 5.0 * n - Eigen::Vector3d(0, 0, f.position.z()), yaw}, {}, {}, true};
    a.approach.push_back({f.position + 2.5 * n + Eigen::Vector3d(0, 0, 0.3), yaw});
    a.sweep_axis = Eigen::Vector3d(-n.y(), n.x(), 0);
    out.push_back(a);
  }
  {  // SIAR in the annex, 2.0 m from the plate, facing it.
    const auto& f = fireNamed(s, "indoor_0", i);
    const Eigen::Vector3d n = f.normal.normalized();
    const double yaw = std::atan2(-n.y(), -n.x());
    Eigen::Vector3d at = f.position + 2.0 * n;
    at.z() = 0;
    AttackSpec a{"ugv_indoor_water", "siar", f.name, tasks::ExtinguishVariant::UgvWater, msgs::FireKind::Indoor, {at, yaw}, {}, {}, true};
    out.push_back(a);
    a.name = "ugv_indoor_water_uncorrected";
    a.calibrate = false;
    out.push_back(a);
  }
  {  // First floor of the tower through the south UAV window (x 3.9..5.9, z 6..8), then 2.5 m
     // from the plate on the north wall.
    const auto& f = fireNamed(s, "indoor_1", i);
    const Eigen::Vector3d n = f.normal.normalized();
    const double yaw = std::atan2(-n.y(), -n.x());
    AttackSpec a{"uav_indoor_water", "m210_2", f.name, tasks::ExtinguishVariant::UavIndoorWater, msgs::FireKind::Indoor,
                 {{4.9, -3.0, 0.0}, kPi / 2}, {}, {}, true};
    // The simulator's collision sphere sits one radius (0.6 m) above the base: the base flies at
    // 6.4 m so the sphere passes the window's middle.
    a.approach = {{{4.9, -1.5, 6.4}, kPi / 2}, {{4.9, 2.5, 6.4}, kPi / 2}, {f.position + 2.5 * n + Eigen::Vector3d(0, 0, 0.3), yaw}};
    a.sweep_axis = Eigen::Vector3d(-n.y(), n.x(), 0);
    out.push_back(a);
  }
  {  // Blanket: 4 m above the disc.
    const auto& f = fireNamed(s, "outdoor_0", i);
    AttackSpec a{"uav_blanket", "m600", f.name, tasks::ExtinguishVariant::UavBlanket, msgs::FireKind::Outdoor,
                 {f.position + Eigen::Vector3d(-3.5, 0, 0), 0.0}, {}, {}, true};
    a.approach.push_back({f.position + Eigen::Vector3d(-0.8, 0, 4.0), 0.0});
    a.sweep_axis = Eigen::Vector3d::UnitY();
    out.push_back(a);
  }
  return out;
}

std::filesystem::path onboardFileFor(const std::filesystem::path& scenario, const std::string& platform) {
  for (auto dir = scenario.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    const auto f = dir / "onboard" / (platform + ".yaml");
    if (std::filesystem::exists(f)) return f;
    if (dir == dir.parent_path()) break;
  }
  throw FileError(scenario, fmt::format("bench fire: no onboard/{}.yaml beside the scenario or above it", platform));
}

// <robot>/pose from the truth: white noise plus a random-walk bias that relaxes over a minute.
class NoisyPosePublisher {
 public:
  NoisyPosePublisher(comm::Bus& bus, std::string robot, const RandomStream& stream) : bus_(&bus), robot_(std::move(robot)), stream_(stream) {
    sub_ = bus.subscribe<msgs::Odometry>("/sim/" + robot_ + "/ground_truth", [this](const msgs::Odometry& m) { onTruth(m); });
  }

 private:
  void onTruth(const msgs::Odometry& truth) {
    if (truth.header.stamp < next_) return;
    next_ = truth.header.stamp + secondsToDuration(0.05);  // 20 Hz
    auto rng = stream_.at(count_++);
    const double dt = 0.05, tau = 60.0;
    for (int i = 0; i < 3; ++i) bias_xyz_[i] = bias_xyz_[i] * (1 - dt / tau) + 0.012 * std::sqrt(dt) * rng.normal();
    bias_yaw_ = bias_yaw_ * (1 - dt / tau) + 0.002 * std::sqrt(dt) * rng.normal();
    msgs::Pose p;
    p.header = {truth.header.stamp, "map"};
    p.pose = truth.pose;
    p.pose.translation() += bias_xyz_ + 0.10 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * (1.0 / std::sqrt(3.0));
    const double yaw_error = bias_yaw_ + 0.02 * rng.normal();
    p.pose.linear() = Eigen::AngleAxisd(yaw_error, Eigen::Vector3d::UnitZ()).toRotationMatrix() * p.pose.linear();
    p.covariance.setZero();
    p.covariance.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * (0.10 * 0.10 / 3.0 + 0.05 * 0.05);
    p.covariance(3, 3) = p.covariance(4, 4) = p.covariance(5, 5) = 0.02 * 0.02;
    bus_->publish(robot_ + "/pose", p);  // no odometry: the robot's pose history uses it as it is
  }
  comm::Bus* bus_;
  std::string robot_;
  RandomStream stream_;
  Time next_{};
  std::uint64_t count_ = 0;
  Eigen::Vector3d bias_xyz_ = Eigen::Vector3d::Zero();
  double bias_yaw_ = 0;
  comm::Subscription sub_;
};

AttackResult runAttack(const std::filesystem::path& file, std::uint64_t seed, const AttackSpec& spec) {
  auto scenario = sim::loadScenario(file, seed);
  auto& robots = scenario.spec.robots;
  robots.erase(std::remove_if(robots.begin(), robots.end(), [&](const sim::RobotSpec& r) { return r.name != spec.robot; }), robots.end());
  if (robots.empty()) throw FileError(file, fmt::format("bench fire needs a robot named '{}'", spec.robot));
  robots.front().start = spec.start.position;
  robots.front().yaw = spec.start.yaw;
  std::size_t fire_index = 0;
  const sim::Fire target = fireNamed(scenario, spec.fire, fire_index);
  const std::vector<sim::Fire> all_fires = scenario.fires;
  auto onboard = robot::loadOnboardConfig(onboardFileFor(file, robots.front().loaded.platform));
  const bool uav = onboard.kind == "uav";
  const auto grid = sim::priorMapGrid(scenario.world, 0.2);
  const auto stream = RandomStream(seed).child("bench_fire").child(spec.name);

  comm::InProcessNetwork network(seed);
  sim::Simulation simulation(std::move(scenario), network);
  comm::Bus bus(network, spec.robot);
  comm::Bus bench(network, "bench");
  NoisyPosePublisher poses(bench, spec.robot, stream.child("pose"));
  robot::FirePerceptionNode perception(bus, spec.robot, onboard, &grid, stream.child("perception_compute"));
  robot::BusPlatform platform(bus, spec.robot, uav);
  robot::BusExtinguisher extinguisher(bus, spec.robot);
  tasks::FireDetection3DTask detect(perception);
  tasks::UgvWaterParams ugv_params;
  if (!spec.calibrate) ugv_params.calibration_shots = 0;
  tasks::UgvWaterBehaviour ugv(perception, extinguisher, ugv_params);
  tasks::UavWaterBehaviour facade(platform, perception, extinguisher, onboard.facade_attack);
  tasks::UavWaterBehaviour indoor(platform, perception, extinguisher, tasks::UavIndoorParams{});
  tasks::UavBlanketBehaviour blanket(platform, perception, extinguisher);
  tasks::FireExtinguishTask extinguish;
  extinguish.add(tasks::ExtinguishVariant::UgvWater, ugv);
  extinguish.add(tasks::ExtinguishVariant::UavFacadeWater, facade);
  extinguish.add(tasks::ExtinguishVariant::UavIndoorWater, indoor);
  extinguish.add(tasks::ExtinguishVariant::UavBlanket, blanket);

  AttackResult out;
  out.name = spec.name;
  out.robot = spec.robot;
  out.fire = spec.fire;
  // The station's part: the anemometer's readings over the last 60 s, relayed as the team state's
  // mean wind (what the facade's jet model and the blanket's release read).
  station::WindMean wind(station::StationParams{}.wind_window_s);
  auto wind_sub = bench.subscribe<msgs::Wind>("station/wind", [&](const msgs::Wind& w) {
    wind.add(w);
    msgs::TeamState team;
    team.header = {w.header.stamp, "map"};
    wind.fill(team);
    bench.publish("team/state", team);
  });

  enum class Stage { TakeOff, Approach, Detect, Attack, Done } stage = uav ? Stage::TakeOff : Stage::Detect;
  std::size_t waypoint = 0;
  Time stage_start{}, attack_start{};
  bool detect_started = false;
  // Approach and confirmation motions move a reference that a PI servo holds, with the gains of
  // the facade's attack-distance hold: a proportional hold on its own is carried off by the gusty
  // scenario's gusts.
  std::optional<Eigen::Vector3d> reference;
  control::PiServo hold{1.5, 1.5 * 0.5, 1.5};
  auto velocity = [&](const Eigen::Vector3d& v, double yaw_rate) {
    msgs::VelocityCommand c;
    c.header = {network.now(), "map"};
    c.linear = v;
    c.yaw_rate = yaw_rate;
    platform.sendVelocity(c);
  };
  auto followReference = [&](const Eigen::Vector3d& feed, const tasks::PlatformState& state, double yaw_rate) {
    if (!reference) reference = state.pose.translation();
    *reference += feed * kTick;
    velocity(feed + hold(*reference - state.pose.translation(), kTick), yaw_rate);
  };
  auto tick = [&] {
    const Time now = network.now();
    const auto state = platform.state();
    switch (stage) {
      case Stage::TakeOff:
        if (state.airborne && state.localized && state.pose.translation().z() > spec.start.position.z() + 0.8) {
          stage = Stage::Approach;
          stage_start = now;
        } else {
          platform.sendFlightMode(msgs::FlightModeCommand::Action::TakeOff);
        }
        return;
      case Stage::Approach: {
        if (waypoint >= spec.approach.size()) {
          velocity(Eigen::Vector3d::Zero(), 0);
          stage = Stage::Detect;
          stage_start = now;
          return;
        }
        const auto& w = spec.approach[waypoint];
        if (!reference) reference = state.pose.translation();
        const Eigen::Vector3d to_go = w.position - *reference;
        const Eigen::Vector3d feed = to_go.norm() > 1e-9 ? Eigen::Vector3d(to_go.normalized() * std::min(kApproachSpeed, to_go.norm() / kTick)) : Eigen::Vector3d::Zero();
        const double eyaw = wrapAngle(w.yaw - yawOf(state.pose));
        followReference(feed, state, std::clamp(1.0 * eyaw, -0.5, 0.5));
        if ((w.position - state.pose.translation()).norm() < 0.2 && to_go.norm() < 1e-6 && std::abs(eyaw) < 0.05) ++waypoint;
        return;
      }
      case Stage::Detect: {
        tasks::FireDetection3DFeedback fb;
        tasks::FireDetection3DResult r;
        if (!detect_started) {
          tasks::FireDetection3DGoal goal;
          goal.duration_s = 60.0;
          goal.kind = spec.kind;
          detect.start(goal, now);
          detect_started = true;
          stage_start = now;
        }
        if (uav) {  // the confirmation motion: sideways, +-0.45 m
          const double t = toSeconds(now - stage_start);
          followReference(spec.sweep_axis * (std::fmod(t + 1.5, 6.0) < 3.0 ? 0.3 : -0.3), state, 0);
        }
        const auto step = detect.step(now, fb, r);
        if (step == tasks::TaskStep::Running) return;
        if (uav) velocity(Eigen::Vector3d::Zero(), 0);
        if (step != tasks::TaskStep::Succeeded || !r.found) {
          out.message = "detection: " + r.message;
          stage = Stage::Done;
          return;
        }
        out.detected = true;
        out.fire_position_err_m = (r.fire.position - target.position).norm();
        const tasks::FireExtinguishGoal goal{spec.variant, r.fire.position};
        const std::string why = extinguish.check(goal);
        if (!why.empty()) {
          out.message = why;
          stage = Stage::Done;
          return;
        }
        extinguish.start(goal, now);
        attack_start = now;
        stage = Stage::Attack;
        return;
      }
      case Stage::Attack: {
        tasks::FireExtinguishFeedback fb;
        tasks::FireExtinguishResult r;
        const auto step = extinguish.step(now, fb, r);
        if (step == tasks::TaskStep::Running && toSeconds(now - attack_start) < 150.0) return;
        if (step == tasks::TaskStep::Running) {
          extinguish.stop(r);
          r.message = "attack timed out after 150 s";
        }
        out.succeeded = step == tasks::TaskStep::Succeeded;
        out.message = r.message;
        out.attack_s = toSeconds(now - attack_start);
        stage = Stage::Done;
        return;
      }
      case Stage::Done:
        return;
    }
  };
  simulation.start();
  comm::scheduleEvery(network, spec.robot, Time::fromSeconds(0.5), secondsToDuration(kTick), tick);
  const double limit_s = 320.0;
  double t = 0;
  while (stage != Stage::Done && t < limit_s) {
    t += 1.0;
    network.runUntil(Time::fromSeconds(t));
  }
  // Drops in flight land; then the score.
  network.runUntil(Time::fromSeconds(t + 3.0));
  if (stage != Stage::Done) out.message = fmt::format("not done after {:.0f} s of simulated time", limit_s);
  out.sim_s = t;
  out.water_emitted_l = simulation.statistics().water_emitted_ml / 1000.0;
  const auto outcomes = simulation.fireOutcomes();
  out.water_on_target_l = outcomes.at(fire_index).water_on_target_l;
  out.covered_fraction = outcomes.at(fire_index).covered_fraction;
  for (const auto& d : perception.tracks()) {
    double nearest = 1e9;
    for (const auto& f : all_fires) nearest = std::min(nearest, (f.position - d.position).norm());
    out.false_detections += nearest > 1.0;
  }
  out.wet_spots = ugv.wetSpotsFound();
  if (std::getenv("BRIGADE_BENCH_FIRE_DEBUG"))
    std::cerr << fmt::format("debug {} seed {}: t {} frames {} without pose {}, wet spots {}, aim correction {:.4f} {:.4f} rad, last miss {:.3f} {:.3f} {:.3f} m\n",
                             out.name, seed, t, perception.statistics().frames, perception.statistics().frames_without_pose,
                             perception.statistics().wet_spots, perception.aimCorrection().x(), perception.aimCorrection().y(),
                             perception.statistics().last_miss_m.x(), perception.statistics().last_miss_m.y(), perception.statistics().last_miss_m.z());
  return out;
}

struct Summary {
  std::vector<double> values;
  nlohmann::json toJson(bool higher_is_better) const {
    if (values.empty()) return nullptr;
    double sum = 0, worst = values.front();
    for (double v : values) sum += v, worst = higher_is_better ? std::min(worst, v) : std::max(worst, v);
    return {{"mean", sum / values.size()}, {"worst", worst}, {"n", values.size()}};
  }
};

}  // namespace

void addFireBenchCommand(CLI::App& app, Action& action) {
  CLI::App* bench = app.get_subcommand("bench");
  auto* cmd = bench->add_subcommand("fire", "Attacks of each kind in the simulator with the robot's perception, adapters and behaviours");
  struct Options {
    std::string scenario, seeds = "1..1", only;
    int jobs = 1;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--scenario", o->scenario, "bench scenario (scenarios/mbzirc2020_c3/bench/fire-calm.yaml)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--seeds", o->seeds, "seeds A..B (inclusive) or one seed");
  cmd->add_option("--only", o->only, "run only the attacks whose name contains this");
  cmd->add_option("--jobs", o->jobs, "attacks run at once (each is deterministic; results do not depend on it)")->check(CLI::Range(1, 64));
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->callback([o, &action] {
    action = [o] {
      const auto [first, last] = parseSeedRange(o->seeds, "--seeds");
      const auto probe = sim::loadScenario(o->scenario, first);
      const auto attacks = attacksFor(probe);
      Stopwatch wall;
      nlohmann::json runs = nlohmann::json::array();
      std::map<std::string, std::map<std::string, Summary>> summary;
      const bool progress = !o->json && isatty(2);
      // Every (seed, attack) is its own simulation: they run on `jobs` threads and are reported in order.
      std::vector<std::pair<std::uint64_t, const AttackSpec*>> todo;
      for (std::uint64_t seed = first; seed <= last; ++seed)
        for (const auto& a : attacks)
          if (o->only.empty() || a.name.find(o->only) != std::string::npos) todo.emplace_back(seed, &a);
      std::vector<AttackResult> results(todo.size());
      std::vector<std::string> errors(todo.size());
      std::atomic<std::size_t> next{0};
      std::vector<std::thread> pool;
      for (int j = 0; j < o->jobs; ++j)
        pool.emplace_back([&] {
          for (std::size_t k; (k = next++) < todo.size();) {
            try {
              results[k] = runAttack(o->scenario, todo[k].first, *todo[k].second);
            } catch (const std::exception& ex) {
              errors[k] = ex.what();
            }
          }
        });
      for (auto& th : pool) th.join();
      for (std::size_t k = 0; k < todo.size(); ++k)
        if (!errors[k].empty()) throw Error(fmt::format("seed {} {}: {}", todo[k].first, todo[k].second->name, errors[k]));
      for (std::size_t k = 0; k < todo.size(); ++k) {
        const auto seed = todo[k].first;
        const auto& a = *todo[k].second;
        const auto& r = results[k];
        const bool water = a.variant != tasks::ExtinguishVariant::UavBlanket;
        auto j = r.toJson(water);
        j["seed"] = seed;
        runs.push_back(j);
        auto& s = summary[a.name];
        s["fire_position_err_m"].values.push_back(r.detected ? r.fire_position_err_m : 99.0);
        s["water_emitted_l"].values.push_back(r.water_emitted_l);
        if (water) s["water_on_target_l"].values.push_back(r.water_on_target_l);
        else s["covered_fraction"].values.push_back(r.covered_fraction);
        s["false_detections"].values.push_back(r.false_detections);
        if (progress)
          std::cerr << fmt::format("seed {} {}: err {:.2f} m, emitted {:.3f} L, {} {:.3f}, false {} ({})\n", seed, a.name,
                                   r.fire_position_err_m, r.water_emitted_l, water ? "on target" : "covered",
                                   water ? r.water_on_target_l : r.covered_fraction, r.false_detections, r.message);
      }
      nlohmann::json sj;
      for (auto& [name, fields] : summary)
        for (auto& [field, s] : fields) {
          const bool higher = field == "water_on_target_l" || field == "covered_fraction";
          sj[name][field] = s.toJson(higher);
        }
      nlohmann::json out{{"scenario", o->scenario}, {"seeds", o->seeds}, {"summary", sj}, {"runs", runs},
                         {"wall_s", wall.milliseconds() / 1000.0}};
      if (o->json) {
        printJson(out);
      } else {
        for (auto& [name, fields] : sj.items()) {
          std::cout << name << ":";
          for (auto& [field, s] : fields.items())
            if (!s.is_null()) std::cout << fmt::format(" {} {:.3f} (worst {:.3f})", field, s["mean"].get<double>(), s["worst"].get<double>());
          std::cout << "\n";
        }
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
