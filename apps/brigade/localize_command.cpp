// brigade localize: one scan against a prior map with the Monte Carlo filter's own weighting.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "brigade/core/clock.hpp"
#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/io/pointcloud_io.hpp"
#include "brigade/io/pose_array_scan.hpp"
#include "brigade/core/geodesy.hpp"
#include "brigade/localization/scan_localization.hpp"
#include "brigade/robot/localization_node.hpp"
#include "brigade/robot/odometry_node.hpp"
#include "brigade/robot/team_config.hpp"
#include "brigade/sim/mapping_pilot.hpp"
#include "brigade/sim/prior_map_export.hpp"
#include "brigade/sim/simulated_odometry.hpp"
#include "brigade/sim/simulation.hpp"
#include "commands.hpp"
#include "number_list.hpp"

namespace brigade::app {
namespace {


msgs::PointCloud readScan(const std::string& path) {
  const std::string ext = io::extensionOf(path);
  if (ext == "pcd" || ext == "ply") return io::readPointCloud(path);
  if (ext == "bin") return io::readPoseArrayScan(path);
  throw Error(fmt::format("--scan {}: expected a .pcd, .ply or PoseArray .bin scan", path));
}


// brigade bench localization: the robot's own Bus nodes (LOAM's OdometryNode or the simulator's
// SimulatedOdometry, and the MCL LocalizationNode, from its onboard file) in the simulator with
// its full sensor models (the OS1 sweep ray cast and skewed by the motion, compass, altimeter,
// GPS with the chosen fault), on the `map truth` prior map. Evaluation code: the pilots fly from
// ground truth, and the poses are scored against it.
struct BenchOptions {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string robot = "m210_1";
  std::string sensors = "lidar,alt,yaw";
  int particles = 1000;
  std::string gps_fault = "none", gating = "on", baseline = "brigade", odometry = "simulated";
  double seconds = 0;
  std::string filter_params, trace;
  bool json = false;
};

// An ellipse around the building (the union of the solids named tower* and annex*), through the
// corners of its footprint grown by 3 m, 2 m/s, at 2 to 15 m, the heading along the path
// swinging +-0.3 rad.
struct Loop {
  Eigen::Vector2d centre, radius;
  double period_s = 0;
  Pose3 at(double t) const {
    const double th = 2 * kPi * t / period_s;
    const double x = centre.x() + radius.x() * std::cos(th), y = centre.y() + radius.y() * std::sin(th);
    const double heading = std::atan2(radius.y() * std::cos(th), -radius.x() * std::sin(th));
    const double z = 8.5 - 6.5 * std::cos(2 * kPi * t / 70.0);
    return makePose(x, y, z, 0, 0, heading + 0.3 * std::sin(t / 5.0));
  }
};

Loop loopAround(const sim::World& world) {
  Eigen::AlignedBox3d box;
  for (const auto& solid : world.solids) {
    const auto& name = world.surfaces[solid.surface].name;
    if (name.rfind("tower", 0) == 0 || name.rfind("annex", 0) == 0) box.extend(solid.min), box.extend(solid.max);
  }
  if (box.isEmpty()) throw Error("bench localization: the arena has no building (solids named tower*/annex*)");
  Loop l;
  l.centre = box.center().head<2>();
  // An ellipse through the corners of the box grown by 3 m: semi-axes sqrt(2) times its half sizes.
  l.radius = (box.sizes().head<2>() / 2 + Eigen::Vector2d::Constant(3.0)) * std::sqrt(2.0);
  const double a = l.radius.x(), b = l.radius.y();
  const double perimeter = kPi * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));  // Ramanujan
  l.period_s = perimeter / 2.0;
  return l;
}

// The UAV's pilot for the bench: take off, fly to the loop's start, then follow the loop (its
// time starts there) with the path's velocity ahead plus a pull onto it, at 10 Hz from truth.
class LoopPilot {
 public:
  LoopPilot(sim::Simulation& sim, comm::InProcessNetwork& network, std::size_t robot, std::string name, Loop loop)
      : sim_(&sim), network_(&network), robot_(robot), name_(std::move(name)), loop_(loop), bus_(network, name_) {}
  void start() {
    const Duration period = std::chrono::milliseconds(100);
    comm::scheduleEvery(*network_, name_, network_->now() + period, period, [this] { control(); });
  }
  double loopStart() const { return loop_start_; }

 private:
  void control() {
    const auto truth = sim_->truth(robot_);
    const double now = network_->now().seconds();
    if (truth.crashed) return;
    if (phase_ == 0) {
      bus_.publish(name_ + "/flight_mode", msgs::FlightModeCommand{{network_->now(), ""}, msgs::FlightModeCommand::Action::TakeOff});
      phase_ = 1;
      return;
    }
    if (phase_ == 1 && (!truth.airborne || truth.pose.translation().z() < 1.0)) return;
    Pose3 target = loop_.at(0);
    Eigen::Vector3d ahead = Eigen::Vector3d::Zero();
    double yaw_rate = 0;
    if (phase_ == 1) {
      phase_ = 2;
    }
    if (phase_ == 2 && (truth.pose.translation() - target.translation()).norm() < 0.5 &&
        std::abs(angleDifference(yawOf(target), yawOf(truth.pose))) < 0.1) {
      phase_ = 3;
      loop_start_ = now;
    }
    if (phase_ == 3) {
      const double t = now - loop_start_;
      target = loop_.at(t);
      constexpr double h = 0.05;
      ahead = (loop_.at(t + h).translation() - loop_.at(t - h).translation()) / (2 * h);
      yaw_rate = angleDifference(yawOf(loop_.at(t + h)), yawOf(loop_.at(t - h))) / (2 * h);
    }
    msgs::VelocityCommand cmd;
    cmd.header = {network_->now(), "map"};
    Eigen::Vector3d v = ahead + 0.8 * (target.translation() - truth.pose.translation());
    if (phase_ == 2 && v.norm() > 2.0) v *= 2.0 / v.norm();
    cmd.linear = v;
    cmd.yaw_rate = std::clamp(yaw_rate + 1.5 * angleDifference(yawOf(target), yawOf(truth.pose)), -0.8, 0.8);
    bus_.publish(name_ + "/cmd_vel", cmd);
  }
  sim::Simulation* sim_;
  comm::InProcessNetwork* network_;
  std::size_t robot_;
  std::string name_;
  Loop loop_;
  comm::Bus bus_;
  int phase_ = 0;  ///< 0 landed, 1 taking off, 2 to the loop's start, 3 on the loop
  double loop_start_ = 0;
};

std::vector<sim::GpsFault> faultsFor(const std::string& kind) {
  auto make = [](std::string k, double a, double b, Eigen::Vector3d v) {
    sim::GpsFault f;
    f.kind = std::move(k);
    f.start_s = a;
    f.end_s = b;
    (f.kind == "drift" ? f.velocity : f.offset) = v;
    return f;
  };
  // The paper's: 0.033 m/s for 450 s (15 m), then a 15 m jump.
  if (kind == "paper") return {make("drift", 30, 480, {0, 0.033, 0}), make("jump", 480, 540, {0, 15, 0})};
  if (kind == "jump") return {make("jump", 60, 120, {15, 0, 0})};
  if (kind == "slow-drift") return {make("drift", 30, 630, {0.01, 0, 0})};
  if (kind == "dropout") return {make("dropout", 60, 120, {0, 0, 0})};
  return {};
}

int runLocalizationBench(const BenchOptions& o) {
  auto has = [&](const char* s) { return ("," + o.sensors + ",").find(std::string(",") + s + ",") != std::string::npos; };
  for (std::stringstream in(o.sensors); in.good();) {
    std::string f;
    std::getline(in, f, ',');
    if (f != "lidar" && f != "alt" && f != "yaw" && f != "gps") throw Error(fmt::format("--sensors: unknown sensor '{}' (lidar, alt, yaw, gps)", f));
  }
  if (!has("lidar")) throw Error("--sensors: the filter needs the lidar");
  auto scenario = sim::loadScenario(o.scenario, o.seed);
  // Only the robot under test flies (the others' sensors would cost time and change nothing).
  auto& robots = scenario.spec.robots;
  robots.erase(std::remove_if(robots.begin(), robots.end(), [&](const sim::RobotSpec& r) { return r.name != o.robot; }), robots.end());
  if (robots.empty()) throw Error(fmt::format("{}: no robot '{}'", o.scenario, o.robot));
  sim::RobotSpec& spec = robots.front();
  spec.loaded.thermal_cameras.clear();
  const bool uav = spec.loaded.kind == "uav";
  if (o.gps_fault != "scenario") {
    spec.gps_faults = faultsFor(o.gps_fault);
    spec.loaded.gps.faults.clear();
  }
  double last_fault = 0;
  for (const auto* faults : {&spec.gps_faults, &spec.loaded.gps.faults})
    for (const auto& f : *faults) last_fault = std::max(last_fault, f.end_s);
  const double seconds = o.seconds > 0 ? o.seconds : std::max(300.0, uav && has("gps") ? last_fault + 60.0 : 0.0);

  // What the robot was told: its onboard file and surveyed start from the team file.
  const auto team_file = robot::teamFileFor(o.scenario);
  if (!std::filesystem::exists(team_file)) throw FileError(team_file, "bench localization needs the scenario's team file");
  const auto team = robot::loadTeamConfig(team_file);
  const robot::TeamRobot* tr = team.find(o.robot);
  if (!tr) throw FileError(team_file, fmt::format("has no robot '{}'", o.robot));
  auto onboard = robot::loadOnboardConfig(team.onboardPath(*tr));
  onboard.odometry_source = o.odometry;
  if (!o.filter_params.empty()) onboard.localization = loadParams<localization::LocalizerParams>(o.filter_params);
  auto& lp = onboard.localization;
  lp.particles = o.particles;
  lp.baseline = o.baseline;
  lp.threads = 1;
  lp.gps.gating = o.gating == "on";
  lp.use_altimeter = has("alt");
  lp.use_compass = has("yaw");
  lp.use_gps = has("gps");
  const bool mcl3d = o.baseline == "mcl3d";
  const GeoPoint datum{team.datum.at(0), team.datum.at(1), team.datum.at(2)};

  const auto grid = sim::priorMapGrid(scenario.world, 0.2);
  const auto calibration = sim::truthCalibration(scenario);
  const std::string cache_dir =
#ifdef BRIGADE_CACHE_DIR
      BRIGADE_CACHE_DIR;
#else
      "";
#endif
  const auto lk = map::LikelihoodGrid::loadOrBuild(grid, lp.sigma_m, cache_dir, nullptr,
                                                   mcl3d ? map::LikelihoodModel::Mcl3dSquaredTwice : map::LikelihoodModel::Gaussian);
  const Loop loop = loopAround(scenario.world);
  const Pose3 start = tr->startPose();
  const auto stream = RandomStream(o.seed).child("bench_localization");

  Stopwatch wall;
  comm::InProcessNetwork network(1);
  sim::Simulation simulation(std::move(scenario), network);
  std::unique_ptr<LoopPilot> loop_pilot;
  std::unique_ptr<sim::MappingPilots> drive;
  if (uav) {
    loop_pilot = std::make_unique<LoopPilot>(simulation, network, 0, o.robot, loop);
  } else {
    sim::MappingFlightParams route;  // its UGV route through the ground floor's interior
    drive = std::make_unique<sim::MappingPilots>(simulation, network, route);
  }
  comm::Bus bus(network, o.robot);
  std::unique_ptr<robot::OdometryNode> loam;
  std::unique_ptr<sim::SimulatedOdometry> simulated;
  if (o.odometry == "loam") loam = std::make_unique<robot::OdometryNode>(bus, o.robot, onboard, start, stream.child("odometry_compute"));
  else simulated = std::make_unique<sim::SimulatedOdometry>(simulation, network, o.robot, sim::SimulatedOdometryParams{}, stream.child("odometry"));
  robot::LocalizationNode node(bus, o.robot, onboard, grid, lk, calibration, datum, start, stream.child("filter"),
                               stream.child("filter_compute"));
  std::vector<msgs::Pose> poses;
  std::vector<std::pair<double, Pose3>> truth;
  std::vector<msgs::Odometry> odometry;
  auto s1 = bus.subscribe<msgs::Pose>(o.robot + "/pose", [&](const msgs::Pose& m) { poses.push_back(m); });
  auto s2 = bus.subscribe<msgs::Odometry>("/sim/" + o.robot + "/ground_truth", [&](const msgs::Odometry& m) {
    if (truth.empty() || m.header.stamp.seconds() - truth.back().first >= 0.0099) truth.emplace_back(m.header.stamp.seconds(), m.pose);
  });
  auto s3 = bus.subscribe<msgs::Odometry>(o.robot + "/odom", [&](const msgs::Odometry& m) { odometry.push_back(m); });
  simulation.start();
  if (loop_pilot) loop_pilot->start();
  if (drive) drive->start();
  const bool progress = !o.json && isatty(2);
  for (double t = 10; t < seconds + 10; t += 10) {
    network.runUntil(Time::fromSeconds(std::min(t, seconds)));
    if (progress) std::cerr << fmt::format("\r{:.0f} / {:.0f} s simulated, {} poses  ", std::min(t, seconds), seconds, poses.size()) << std::flush;
  }
  if (progress) std::cerr << "\n";
  const double wall_s = wall.milliseconds() / 1000.0;

  // Each pose against the truth at its stamp (the truth at the physics rate, thinned to 100 Hz).
  auto truthAt = [&](double t) -> const Pose3& {
    auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const auto& a, double v) { return a.first < v; });
    if (it == truth.end()) return truth.back().second;
    if (it != truth.begin() && t - std::prev(it)->first < it->first - t) --it;
    return it->second;
  };
  if (poses.empty() || truth.empty()) throw Error("bench localization: the filter published no pose");
  double sum_pos2 = 0, sum_yaw2 = 0, max_err = 0, max_err_at = 0;
  int lost_poses = 0;
  std::ofstream trace;
  if (!o.trace.empty()) {
    trace.open(o.trace);
    if (!trace) throw FileError(o.trace, "cannot be written");
    trace << "t,ex,ey,ez,eyaw,health,x,y,z\n";
  }
  for (const auto& p : poses) {
    const Pose3& tp = truthAt(p.header.stamp.seconds());
    const double pos_err = (p.pose.translation() - tp.translation()).norm();
    const double yaw_err = angleDifference(yawOf(p.pose), yawOf(tp));
    if (trace.is_open()) {
      const Eigen::Vector3d e = p.pose.translation() - tp.translation();
      trace << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.5f},{},{:.3f},{:.3f},{:.3f}\n", p.header.stamp.seconds(), e.x(), e.y(), e.z(), yaw_err,
                           static_cast<int>(p.health), tp.translation().x(), tp.translation().y(), tp.translation().z());
    }
    sum_pos2 += pos_err * pos_err;
    sum_yaw2 += yaw_err * yaw_err;
    if (pos_err > max_err) max_err = pos_err, max_err_at = p.header.stamp.seconds();
    lost_poses += p.health == msgs::LocalizationHealth::Lost;
  }
  const double n = static_cast<double>(poses.size());
  double odom_err = 0, travelled = 0;
  if (!odometry.empty()) odom_err = (odometry.back().pose.translation() - truthAt(odometry.back().header.stamp.seconds()).translation()).norm();
  for (std::size_t i = 1; i < truth.size(); ++i) travelled += (truth[i].second.translation() - truth[i - 1].second.translation()).norm();
  const auto& st = node.statistics();
  const nlohmann::json j = {{"scenario", o.scenario}, {"robot", o.robot}, {"sensors", o.sensors},
                            {"particles", o.particles}, {"gps_fault", o.gps_fault}, {"gps_gating", o.gating},
                            {"baseline", o.baseline}, {"odometry", o.odometry}, {"seconds", seconds},
                            {"rmse_pos_m", std::sqrt(sum_pos2 / n)}, {"rmse_yaw_rad", std::sqrt(sum_yaw2 / n)},
                            {"max_pos_err_m", max_err}, {"max_pos_err_at_s", max_err_at},
                            {"ms_per_update_mean", st.updates ? st.update_ms / static_cast<double>(st.updates) : 0.0},
                            {"deskew_ms_per_scan", st.steps ? st.deskew_ms / static_cast<double>(st.steps) : 0.0},
                            {"updates", st.updates}, {"lost_count", st.relocalizations}, {"lost_poses", lost_poses},
                            {"gps_used", st.gps_used}, {"gps_rejected", st.gps_rejected},
                            {"scans_dropped", st.scans_dropped}, {"travelled_m", travelled},
                            {"odometry_final_error_m", odom_err},
                            {"loam_ms_per_scan", loam && loam->statistics().scans ? loam->statistics().total_ms / static_cast<double>(loam->statistics().scans) : 0.0},
                            {"loam_unreliable_scans", loam ? loam->statistics().unreliable : 0},
                            {"collisions", simulation.statistics().collisions.size()}, {"wall_s", wall_s}};
  if (o.json) {
    printJson(j);
  } else {
    std::cout << fmt::format("{} {} [{}] {}: rmse {:.3f} m / {:.4f} rad, max {:.3f} m, {:.2f} ms/update, {} updates, lost {}\n",
                             o.robot, o.gps_fault, o.sensors, o.odometry, j["rmse_pos_m"].get<double>(), j["rmse_yaw_rad"].get<double>(),
                             max_err, j["ms_per_update_mean"].get<double>(), st.updates, st.relocalizations);
  }
  return 0;
}

void addBenchLocalization(CLI::App& app, Action& action) {
  // `brigade bench` is registered before this file's commands (main.cpp).
  CLI::App* bench = app.get_subcommand("bench");
  auto* cmd = bench->add_subcommand("localization", "The robot's odometry and MCL nodes in the simulator, scored against the truth");
  auto o = std::make_shared<BenchOptions>();
  cmd->add_option("--scenario", o->scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--seed", o->seed, "seed")->capture_default_str();
  cmd->add_option("--robot", o->robot, "the robot: a UAV (loop round the building) or the UGV (drive through the ground floor)")->capture_default_str();
  cmd->add_option("--sensors", o->sensors, "comma-separated: lidar, alt, yaw, gps")->capture_default_str();
  cmd->add_option("--particles", o->particles, "particles")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--gps-fault", o->gps_fault, "GPS fault replacing the scenario's (scenario: keep them)")
      ->check(CLI::IsMember({"none", "paper", "jump", "slow-drift", "dropout", "scenario"}))->capture_default_str();
  cmd->add_option("--gps-gating", o->gating, "on or off")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  cmd->add_option("--baseline", o->baseline, "brigade or mcl3d")->check(CLI::IsMember({"brigade", "mcl3d"}))->capture_default_str();
  cmd->add_option("--odometry", o->odometry, "loam (the LOAM node) or simulated (the simulator's stand-in)")->check(CLI::IsMember({"simulated", "loam"}))->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "run length (default: 300 s, or 60 s past the last GPS fault)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--filter-params", o->filter_params, "YAML of the filter's parameters replacing the onboard file's")->check(CLI::ExistingFile);
  cmd->add_option("--trace", o->trace, "CSV of each pose's error against the truth");
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->callback([o, &action] { action = [o] { return runLocalizationBench(*o); }; });
}

}  // namespace

void addLocalizeCommand(CLI::App& app, Action& action) {
  addBenchLocalization(app, action);
  auto* cmd = app.add_subcommand("localize", "Localize one LIDAR scan in a prior map (Monte Carlo, the filter's weighting)");
  struct Options {
    std::string map, scan, init, box;
    bool global = false, json = false;
    double sigma = 0, roll = 0, pitch = 0;
    int particles = 1000, global_particles = 20000, iterations = 60, threads = 0;
    std::uint64_t seed = 1;
    std::string baseline = "brigade";
    std::string cache_dir =
#ifdef BRIGADE_CACHE_DIR
        BRIGADE_CACHE_DIR;
#else
        "";
#endif
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--map", o->map, "OctoMap .bt")->required()->check(CLI::ExistingFile);
  cmd->add_option("--scan", o->scan, "scan in the robot frame: .pcd, .ply or a ROS PoseArray .bin")->required()->check(CLI::ExistingFile);
  auto* init = cmd->add_option("--init", o->init, "initial guess x,y,z,yaw [m, rad]");
  auto* global = cmd->add_flag("--global", o->global, "spread particles over the free space instead of a guess");
  cmd->add_option("--box", o->box, "--global: search box xmin,ymin,zmin,xmax,ymax,zmax (default: the map)")->needs(global);
  init->excludes(global);
  cmd->add_option("--sigma", o->sigma, "likelihood sigma [m] (default: max(0.05, half a map cell))")->check(CLI::PositiveNumber);
  cmd->add_option("--roll", o->roll, "IMU roll of the scan [rad]");
  cmd->add_option("--pitch", o->pitch, "IMU pitch of the scan [rad]");
  cmd->add_option("--particles", o->particles, "working particle count")->check(CLI::Range(1, 10000000))->capture_default_str();
  cmd->add_option("--global-particles", o->global_particles, "particles of a global start")->check(CLI::Range(1, 10000000))->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "weigh/resample iterations")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
  cmd->add_option("--threads", o->threads, "weighting threads (0: all; results do not depend on it)")->check(CLI::Range(0, 1024));
  cmd->add_option("--baseline", o->baseline, "brigade (this filter) or mcl3d (amcl3d/mcl3d's d^4 grid)")
      ->check(CLI::IsMember({"brigade", "mcl3d"}));
  cmd->add_option("--cache-dir", o->cache_dir, "likelihood grid cache folder (empty: no cache)")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->callback([o, &action] {
    action = [o] {
      if (!o->global && o->init.empty()) throw Error("localize: give --init x,y,z,yaw or --global");
      localization::ScanLocalizationOptions so;
      so.iterations = o->iterations;
      so.global = o->global;
      if (!o->init.empty()) {
        const auto v = parseNumberList(o->init, "--init", 4, "x,y,z,yaw");
        so.init = {v[0], v[1], v[2], v[3]};
      }
      if (!o->box.empty()) {
        const auto v = parseNumberList(o->box, "--box", 6, "xmin,ymin,zmin,xmax,ymax,zmax");
        const Eigen::Vector3d lo(v[0], v[1], v[2]), hi(v[3], v[4], v[5]);
        if ((lo.array() >= hi.array()).any()) throw Error("--box: every min must be below its max");
        so.box = Eigen::AlignedBox3d(lo, hi);
      }
      Stopwatch load_watch;
      const auto grid = map::voxelGridFromOctomap(io::readOctomap(o->map));
      const auto cloud = readScan(o->scan);
      const double load_ms = load_watch.milliseconds();

      localization::LocalizerParams p;
      p.sigma_m = o->sigma > 0 ? o->sigma : std::max(0.05, 0.5 * grid.geometry().resolution);
      p.particles = o->particles;
      p.global_particles = o->global_particles;
      p.threads = o->threads;
      p.baseline = o->baseline;
      Stopwatch grid_watch;
      bool cached = false;
      const auto model = o->baseline == "mcl3d" ? map::LikelihoodModel::Mcl3dSquaredTwice : map::LikelihoodModel::Gaussian;
      const auto likelihood = map::LikelihoodGrid::loadOrBuild(grid, p.sigma_m, o->cache_dir, &cached, model);
      const double grid_ms = grid_watch.milliseconds();
      localization::Localizer localizer(grid, likelihood, p, RandomStream(o->seed).child("localize"));
      const auto scan = localization::prepareScan(cloud, o->roll, o->pitch, p);
      Stopwatch watch;
      const auto r = localization::localizeScan(localizer, scan, so);
      const double ms = watch.milliseconds();
      // The score is always the true-distance Gaussian, whatever grid the filter ran on.
      const double score = o->baseline == "mcl3d"
                               ? [&] {
                                   const auto gauss = map::LikelihoodGrid::loadOrBuild(grid, p.sigma_m, o->cache_dir);
                                   localization::LocalizerParams q = p;
                                   q.baseline = "brigade";
                                   return localization::Localizer(grid, gauss, q, RandomStream(0)).score(r.pose, scan);
                                 }()
                               : r.score;
      const char* health = r.estimate.health == msgs::LocalizationHealth::Converged ? "converged"
                           : r.estimate.health == msgs::LocalizationHealth::Lost    ? "lost"
                                                                                    : "uncertain";
      const nlohmann::json j = {
          {"x", r.pose.x},
          {"y", r.pose.y},
          {"z", r.pose.z},
          {"yaw", r.pose.yaw},
          {"score", score},
          {"sigma_m", p.sigma_m},
          {"spread_m", r.estimate.spread_m},
          {"yaw_spread_rad", r.estimate.yaw_spread_rad},
          {"health", health},
          {"scan_points", cloud.size()},
          {"scan_points_used", scan.size()},
          {"particles", localizer.size()},
          {"iterations", r.iterations},
          {"baseline", o->baseline},
          {"likelihood_from_cache", cached},
          {"load_ms", load_ms},
          {"likelihood_ms", grid_ms},
          {"localize_ms", ms},
      };
      if (o->json) {
        printJson(j);
      } else {
        std::cout << fmt::format("x {:.3f}  y {:.3f}  z {:.3f}  yaw {:.4f}  score {:.4f}  ({}, spread {:.3f} m / {:.4f} rad, {:.0f} ms)\n",
                                 r.pose.x, r.pose.y, r.pose.z, r.pose.yaw, score, health, r.estimate.spread_m,
                                 r.estimate.yaw_spread_rad, ms);
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
