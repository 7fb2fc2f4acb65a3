// brigade localize: one scan against a prior map with the Monte Carlo filter's own weighting.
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
#include "brigade/sim/lidar.hpp"
#include "brigade/sim/prior_map_export.hpp"
#include "brigade/sim/ray_caster.hpp"
#include "brigade/sim/sensor_models.hpp"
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


// brigade bench localization: the filter on a simulated UAV flight around the building, with the
// simulator's LIDAR (ray cast, OS1 model, skewed by the motion), IMU compass, altimeter and GPS
// models and their faults, against the truth export of the prior map. Evaluation code: it uses
// ground truth to fly, to deskew the scans (a stand-in for the odometry's deskew) and to score.
struct BenchOptions {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string robot = "m210_1";
  std::string sensors = "lidar,alt,yaw";
  int particles = 1000;
  std::string gps_fault = "none", gating = "on", baseline = "brigade", odometry = "simulated";
  double seconds = 0;
  bool json = false;
};

// An ellipse around the building (the union of the solids named tower* and annex*), 5 m off
// its corners' bounding box, at 2 to 15 m, 2 m/s, the heading along the path swinging +-0.3 rad.
struct Loop {
  Eigen::Vector2d centre, radius;
  double period_s = 0;
  Pose3 at(double t) const {
    const double th = 2 * kPi * t / period_s;
    const double x = centre.x() + radius.x() * std::cos(th), y = centre.y() + radius.y() * std::sin(th);
    const double heading = std::atan2(radius.y() * std::cos(th), -radius.x() * std::sin(th));
    const double z = 8.5 + 6.5 * std::sin(2 * kPi * t / 70.0);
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
  if (o.odometry != "simulated") throw Error("bench localization: --odometry loam needs the LOAM node (not yet)");
  auto has = [&](const char* s) { return ("," + o.sensors + ",").find(std::string(",") + s + ",") != std::string::npos; };
  for (std::stringstream in(o.sensors); in.good();) {
    std::string f;
    std::getline(in, f, ',');
    if (f != "lidar" && f != "alt" && f != "yaw" && f != "gps") throw Error(fmt::format("--sensors: unknown sensor '{}' (lidar, alt, yaw, gps)", f));
  }
  if (!has("lidar")) throw Error("--sensors: the filter needs the lidar");
  const auto scenario = sim::loadScenario(o.scenario, o.seed);
  const sim::RobotSpec* robot = nullptr;
  for (const auto& r : scenario.spec.robots) if (r.name == o.robot) robot = &r;
  if (!robot) throw Error(fmt::format("{}: no robot '{}'", o.scenario, o.robot));
  if (robot->loaded.kind != "uav") throw Error(fmt::format("bench localization: '{}' is a UGV; the UGV drive is not there yet", o.robot));
  const auto& prof = robot->loaded;
  const bool mcl3d = o.baseline == "mcl3d";
  const auto grid = sim::priorMapGrid(scenario.world, 0.2);
  const auto calibration = sim::truthCalibration(scenario);
  localization::LocalizerParams p;
  p.particles = o.particles;
  p.baseline = o.baseline;
  p.threads = 1;
  p.gps.gating = o.gating == "on";
  const auto lk = map::LikelihoodGrid::build(grid, p.sigma_m, mcl3d ? map::LikelihoodModel::Mcl3dSquaredTwice : map::LikelihoodModel::Gaussian);
  sim::RayCaster caster(scenario.world.mesh);
  sim::LidarModel lidar(prof.lidar);
  const auto stream = RandomStream(o.seed).child("bench_localization");
  sim::ImuModel imu(prof.imu, stream.child("imu"));
  sim::AltimeterModel altimeter(prof.altimeter, stream.child("altimeter"));
  sim::GpsParams gp = prof.gps;
  if (o.gps_fault != "scenario") gp.faults = faultsFor(o.gps_fault);
  else gp.faults.insert(gp.faults.end(), robot->gps_faults.begin(), robot->gps_faults.end());
  const auto& go = scenario.spec.geo_origin;
  const GeoPoint origin{go[0], go[1], go[2]};
  sim::GpsModel gps(gp, origin, stream.child("gps"));
  const LocalTangentPlane plane(origin);
  double last_fault = 0;
  for (const auto& f : gp.faults) last_fault = std::max(last_fault, f.end_s);
  const double seconds = o.seconds > 0 ? o.seconds : std::max(300.0, last_fault + 60.0);
  const Loop loop = loopAround(scenario.world);
  const Eigen::Vector3d lidar_offset = prof.lidar_offset;

  localization::Localizer loc(grid, lk, p, stream.child("filter"));
  const Pose3 start = loop.at(0);
  loc.initialize({start.translation().x(), start.translation().y(), start.translation().z(), yawOf(start)}, {0.1, 0.1, 0.1, 0.02});
  // Simulated odometry, LOAM-like: 1 % scale error and 0.2 deg of yaw drift per metre.
  Pose3 odom = start, previous = start;
  double sum_pos2 = 0, sum_yaw2 = 0, max_err = 0, update_ms = 0;
  int samples = 0, updates = 0, lost = 0, gps_used = 0, gps_rejected = 0;
  const double dt = lidar.sweepSeconds();
  for (std::uint64_t k = 0; k * dt < seconds; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Pose3 truth = loop.at(t);
    const Pose3 inc = yawOnly(previous).inverse() * yawOnly(truth);
    const double dist = inc.translation().norm();
    odom = odom * makePose(1.01 * inc.translation().x(), 1.01 * inc.translation().y(), inc.translation().z(), 0, 0,
                           yawOf(inc) + 0.0035 * dist);
    previous = truth;
    const auto sensor_at = [&](double s) -> Pose3 { return loop.at(t + s) * Eigen::Translation3d(lidar_offset); };
    const auto raw = lidar.scan(caster, sensor_at, Time::fromSeconds(t), stream.child("lidar").child(k), "lidar");
    msgs::PointCloud body;
    body.header.frame_id = "base_link";
    body.points.reserve(raw.size());
    const Pose3 to_body = truth.inverse();
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const Pose3 sensor = sensor_at(raw.hasTime() ? raw.time[i] : 0.0);
      body.points.push_back((to_body * (sensor * raw.points[i].cast<double>())).cast<float>());
    }
    if (body.empty()) continue;
    localization::StepInput in;
    in.odom = odom;
    in.scan = &body;
    in.time_s = t;
    if (has("yaw")) {
      const auto m = imu.measure(truth, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Time::fromSeconds(t), k);
      in.compass_yaw = wrapAngle(yawOf(m.orientation.toRotationMatrix()) + calibration.compass_offset_rad);
    }
    if (has("alt")) {
      if (const auto a = altimeter.measure(caster, truth.translation(), Time::fromSeconds(t), k)) in.altitude_m = a->height_m;
    }
    if (has("gps") && k % 2 == 0) {
      const auto fix = gps.measure(caster, truth.translation(), Time::fromSeconds(t), k / 2);
      if (fix.status != msgs::GpsFix::Status::NoFix) {
        in.gps_xy = calibration.gpsToMap(plane.toEnu({fix.latitude_deg, fix.longitude_deg, fix.altitude_m}).head<2>());
        in.gps_sigma_m = std::sqrt(std::max(fix.position_covariance(0, 0), 1e-4));
      }
    }
    Stopwatch watch;
    const auto r = loc.step(in);
    const double ms = watch.milliseconds();
    if (r.updated) update_ms += ms, ++updates;
    lost += r.relocalized;
    gps_used += r.gps_used;
    gps_rejected += r.gps_rejected;
    const auto e = loc.estimate();
    const double pos_err = (e.pose.position() - truth.translation()).norm();
    const double yaw_err = angleDifference(e.pose.yaw, yawOf(truth));
    sum_pos2 += pos_err * pos_err;
    sum_yaw2 += yaw_err * yaw_err;
    max_err = std::max(max_err, pos_err);
    ++samples;
  }
  if (samples == 0 || updates == 0) throw Error("bench localization: no scan was processed");
  const nlohmann::json j = {{"scenario", o.scenario}, {"robot", o.robot}, {"sensors", o.sensors},
                            {"particles", o.particles}, {"gps_fault", o.gps_fault}, {"gps_gating", o.gating},
                            {"baseline", o.baseline}, {"odometry", o.odometry}, {"seconds", seconds},
                            {"rmse_pos_m", std::sqrt(sum_pos2 / samples)}, {"rmse_yaw_rad", std::sqrt(sum_yaw2 / samples)},
                            {"max_pos_err_m", max_err}, {"ms_per_update_mean", update_ms / updates},
                            {"updates", updates}, {"lost_count", lost}, {"gps_used", gps_used},
                            {"gps_rejected", gps_rejected}};
  if (o.json) {
    printJson(j);
  } else {
    std::cout << fmt::format("{} {} [{}]: rmse {:.3f} m / {:.4f} rad, max {:.3f} m, {:.2f} ms/update, {} updates, lost {}\n",
                             o.robot, o.gps_fault, o.sensors, j["rmse_pos_m"].get<double>(), j["rmse_yaw_rad"].get<double>(),
                             max_err, update_ms / updates, updates, lost);
  }
  return 0;
}

void addBenchLocalization(CLI::App& app, Action& action) {
  // `brigade bench` is registered before this file's commands (main.cpp).
  CLI::App* bench = app.get_subcommand("bench");
  auto* cmd = bench->add_subcommand("localization", "Monte Carlo localization on a simulated UAV flight around the building");
  auto o = std::make_shared<BenchOptions>();
  cmd->add_option("--scenario", o->scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--seed", o->seed, "seed")->capture_default_str();
  cmd->add_option("--robot", o->robot, "a UAV of the scenario")->capture_default_str();
  cmd->add_option("--sensors", o->sensors, "comma-separated: lidar, alt, yaw, gps")->capture_default_str();
  cmd->add_option("--particles", o->particles, "particles")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--gps-fault", o->gps_fault, "GPS fault replacing the scenario's (scenario: keep them)")
      ->check(CLI::IsMember({"none", "paper", "jump", "slow-drift", "dropout", "scenario"}))->capture_default_str();
  cmd->add_option("--gps-gating", o->gating, "on or off")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  cmd->add_option("--baseline", o->baseline, "brigade or mcl3d")->check(CLI::IsMember({"brigade", "mcl3d"}))->capture_default_str();
  cmd->add_option("--odometry", o->odometry, "simulated (loam: not yet)")->check(CLI::IsMember({"simulated", "loam"}))->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "flight length (default: 300 s, or 60 s past the last GPS fault)")->check(CLI::NonNegativeNumber);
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
