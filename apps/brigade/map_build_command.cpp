// brigade map build: the prior-map workflow's mapping run. In the simulator, with the trial's
// clutter removed, one UAV flies the mapping flight and the UGV drives the ground floor; each runs
// its own LOAM node on the Bus from its surveyed start; their registered scans merge into one map.
// The robots' estimates make the map and the calibrations; the truth only scores them.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <unordered_map>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/core/geodesy.hpp"
#include "brigade/io/files.hpp"
#include "brigade/io/pointcloud_io.hpp"
#include "brigade/io/trajectory.hpp"
#include "brigade/io/trajectory_metrics.hpp"
#include "brigade/map/map_builder.hpp"
#include "brigade/map/prior_map_calibration.hpp"
#include "brigade/map/voxel_key.hpp"
#include "brigade/odometry/features.hpp"
#include "brigade/robot/odometry_node.hpp"
#include "brigade/robot/team_config.hpp"
#include "brigade/sim/mapping_pilot.hpp"
#include "brigade/sim/simulation.hpp"
#include "commands.hpp"
#include "map_build.hpp"
#include "mapping_evaluation.hpp"
#include "team_check.hpp"

namespace brigade::app {

namespace {

/// One robot of the mapping run: its stack (the odometry node) and what evaluation records.
struct Mapper {
  std::string name;
  bool uav = false;
  std::size_t index = 0;  ///< in the scenario
  robot::OnboardConfig onboard;
  std::unique_ptr<comm::Bus> bus;
  std::unique_ptr<robot::OdometryNode> node;
  TimedPoses estimate, truth;
  std::unique_ptr<map::MapBuilder> own_map;
  std::unordered_map<std::uint64_t, Eigen::Vector3f> truth_hits;  ///< 0.2 m voxel -> a true hit point
  std::vector<std::pair<double, Eigen::Vector2d>> gps_enu;        ///< fixes in the datum's ENU
  std::vector<std::pair<double, double>> compass;                  ///< (time, compass yaw)
  std::vector<comm::Subscription> subscriptions;
  std::size_t scans = 0, raw_scans = 0;
};


double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

}  // namespace

nlohmann::json buildPriorMap(const MapBuildRequest& request) {
  const auto wall_start = std::chrono::steady_clock::now();
  sim::Scenario scenario = sim::loadScenario(request.scenario, request.seed, {.clutter = false});
  const std::filesystem::path team_file = request.team.empty() ? robot::teamFileFor(request.scenario) : std::filesystem::path(request.team);
  if (!std::filesystem::exists(team_file))
    throw FileError(team_file, "no team file (give --team FILE, or put <scenario>.team.yaml beside the scenario)");
  const robot::TeamConfig team = robot::loadTeamConfig(team_file);
  checkTeamAgainstScenario(team, scenario);
  const sim::MappingFlightParams flight = request.flight;
  // Mapping needs no thermal camera: the simulator renders none.
  for (auto& r : scenario.spec.robots) r.loaded.thermal_cameras.clear();

  const std::filesystem::path out = request.out;
  if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
    throw FileError(out, "--out must be a folder, this is a file");
  const sim::World world = scenario.world;  // the truth, for scoring only
  comm::InProcessNetwork network(1);
  sim::Simulation simulation(std::move(scenario), network);
  sim::MappingPilots pilots(simulation, network, flight);
  const auto& spec = simulation.scenario().spec;
  const LocalTangentPlane enu(GeoPoint{team.datum[0], team.datum[1], team.datum[2]});

  map::MapBuilder merged(world.bounds_min, world.bounds_max);
  std::vector<std::unique_ptr<Mapper>> mappers;
  bool have_uav = false;
  for (std::size_t i = 0; i < spec.robots.size(); ++i) {
    const auto& rs = spec.robots[i];
    const bool uav = rs.loaded.kind == "uav";
    if (uav && (have_uav || (!flight.uav.empty() && rs.name != flight.uav))) continue;
    if (!uav && !flight.drive_ugv) continue;
    have_uav |= uav;
    auto m = std::make_unique<Mapper>();
    m->name = rs.name;
    m->uav = uav;
    m->index = i;
    const robot::TeamRobot* tr = team.find(rs.name);
    m->onboard = robot::loadOnboardConfig(team.onboardPath(*tr));
    m->bus = std::make_unique<comm::Bus>(network, rs.name);
    m->node = std::make_unique<robot::OdometryNode>(*m->bus, rs.name, m->onboard, tr->startPose(),
                                                    RandomStream(spec.seed).child("compute").child(rs.name));
    m->own_map = std::make_unique<map::MapBuilder>(world.bounds_min, world.bounds_max);
    Mapper* raw = m.get();
    const Pose3 lidar_mount = m->onboard.lidar.pose();
    // The estimate and the map it makes (the robot's side).
    m->subscriptions.push_back(m->bus->subscribe<msgs::Odometry>(rs.name + "/odom", [raw](const msgs::Odometry& od) {
      raw->estimate.add(od.header.stamp.seconds(), od.pose);
    }));
    m->subscriptions.push_back(m->bus->subscribe<msgs::PointCloud>(
        rs.name + "/lidar/registered", [raw, &merged, lidar_mount](const msgs::PointCloud& c) {
          raw->own_map->addPoints(c.points);
          merged.addPoints(c.points);
          // Free space from every 10th scan's rays, from where the robot thought it was.
          if (raw->scans++ % 10 == 0 && !raw->estimate.poses.empty()) {
            const Eigen::Vector3d origin = (raw->estimate.poses.back() * lidar_mount).translation();
            const auto sparse = odometry::voxelDownsample(c.points, 0.4);
            raw->own_map->addRays(origin, sparse);
            merged.addRays(origin, sparse);
          }
        }));
    // GPS and compass, for the calibrations (the robot's side).
    m->subscriptions.push_back(m->bus->subscribe<msgs::GpsFix>(rs.name + "/gps/fix", [raw, &enu](const msgs::GpsFix& f) {
      if (f.status == msgs::GpsFix::Status::NoFix) return;
      const Eigen::Vector3d e = enu.toEnu(GeoPoint{f.latitude_deg, f.longitude_deg, f.altitude_m});
      raw->gps_enu.emplace_back(f.header.stamp.seconds(), e.head<2>());
    }));
    m->subscriptions.push_back(m->bus->subscribe<msgs::Imu>(rs.name + "/imu", [raw](const msgs::Imu& imu) {
      if (raw->compass.empty() || imu.header.stamp.seconds() - raw->compass.back().first >= 0.1)
        raw->compass.emplace_back(imu.header.stamp.seconds(), yawOf(imu.orientation.toRotationMatrix()));
    }));
    // The truth (evaluation only): the trajectory, and where every 5th scan's rays really hit.
    m->subscriptions.push_back(m->bus->subscribe<msgs::Odometry>("/sim/" + rs.name + "/ground_truth", [raw](const msgs::Odometry& g) {
      raw->truth.add(g.header.stamp.seconds(), g.pose);
    }));
    Pose3 true_mount = Pose3::Identity();
    true_mount.translation() = rs.loaded.lidar_offset;
    m->subscriptions.push_back(m->bus->subscribe<msgs::PointCloud>(rs.name + "/lidar/points", [raw, true_mount](const msgs::PointCloud& c) {
      if (raw->raw_scans++ % 5 != 0 || raw->truth.size() < 2) return;
      const double t0 = c.header.stamp.seconds();
      float last = -1;
      Pose3 pose = Pose3::Identity();
      for (std::size_t k = 0; k < c.size(); ++k) {
        if (c.time[k] != last) {
          last = c.time[k];
          pose = raw->truth.at(t0 + last) * true_mount;
        }
        const Eigen::Vector3f w = (pose * c.points[k].cast<double>()).cast<float>();
        raw->truth_hits.try_emplace(map::voxelKey(w, 5.0f), w);
      }
    }));
    mappers.push_back(std::move(m));
  }

  simulation.start();
  pilots.start();
  const bool live = request.live;
  double t = 0;
  while (!pilots.finished() && t < request.max_seconds) {
    t += 1.0;
    network.runUntil(Time::fromSeconds(t));
    if (live && static_cast<int>(t) % 5 == 0) {
      std::size_t scans = 0;
      std::string drift;
      for (const auto& m : mappers) {
        scans += m->node->statistics().scans;
        if (!m->estimate.poses.empty() && m->truth.covers(m->estimate.t.back())) {
          const double err = (m->estimate.poses.back().translation() - m->truth.at(m->estimate.t.back()).translation()).norm();
          drift += fmt::format("  {} error {:.2f} m", m->name, err);
        }
      }
      std::cout << fmt::format("\r[map build] sim {:6.0f} s  {:5.0f} % of the routes  {} scans{}   ", t, 100.0 * pilots.progress(), scans, drift)
                << std::flush;
    }
  }
  if (live) std::cout << "\n";
  network.runUntil(Time::fromSeconds(t + 0.5));  // the last results leave the compute stages

  // Calibrations from the flight (the robot's side: fixes and compass against its estimate).
  map::PriorMapCalibration cal;
  nlohmann::json cal_json = nlohmann::json::object();
  Mapper* flyer = nullptr;
  for (const auto& m : mappers)
    if (m->uav) flyer = m.get();
  if (!flyer) throw Error("map build: no UAV flew, so the GPS frame and the compass cannot be calibrated");
  {
    // The simulated GPS reports the arena's ENU at the scenario's geo origin; the team's datum
    // may sit elsewhere: the known translation is the geo origin in the datum's ENU.
    const Eigen::Vector2d known_gps =
        -enu.toEnu(GeoPoint{spec.geo_origin[0], spec.geo_origin[1], spec.geo_origin[2]}).head<2>();
    std::vector<Eigen::Vector2d> from, to;
    for (const auto& [tt, e] : flyer->gps_enu)
      if (flyer->estimate.covers(tt)) {
        from.push_back(e);
        to.push_back(flyer->estimate.at(tt).translation().head<2>());
      }
    const map::GpsFrameFit fit = map::fitGpsFrame(from, to);
    // Nothing is written from a flight too short to observe the frame: no made-up numbers.
    constexpr std::size_t kMinFixes = 20;
    constexpr double kMinSpan = 10.0;
    if (fit.inliers < kMinFixes || fit.span_m < kMinSpan)
      throw Error(fmt::format("map build: {} usable GPS fixes over {:.1f} m of flight: too little to calibrate the GPS frame "
                              "(need {} over {:.0f} m); fly longer (--max-seconds) or further (--flight)",
                              fit.inliers, fit.span_m, kMinFixes, kMinSpan));
    cal.gps_to_map_xy = fit.translation;
    cal.gps_to_map_yaw_rad = wrapAngle(fit.yaw);
    cal.gps_sigma_m = std::max(0.05, fit.rms_m);
    std::vector<double> offsets, true_offsets;
    for (const auto& [tt, yaw] : flyer->compass) {
      if (!flyer->estimate.covers(tt)) continue;
      offsets.push_back(angleDifference(yawOf(flyer->estimate.at(tt)), yaw));
      if (flyer->truth.covers(tt)) true_offsets.push_back(angleDifference(yawOf(flyer->truth.at(tt)), yaw));
    }
    cal.compass_offset_rad = wrapAngle(circularMean(offsets));
    double sq = 0;
    for (double v : offsets) sq += std::pow(angleDifference(v, cal.compass_offset_rad), 2);
    cal.compass_sigma_rad = offsets.empty() ? 0.05 : std::max(0.005, std::sqrt(sq / static_cast<double>(offsets.size())));
    cal_json = {{"gps_to_map_xy", {cal.gps_to_map_xy.x(), cal.gps_to_map_xy.y()}},
                {"gps_to_map_yaw_rad", cal.gps_to_map_yaw_rad},
                {"gps_sigma_m", cal.gps_sigma_m},
                {"gps_fixes_used", fit.inliers},
                {"gps_fixes_rejected", fit.outliers},
                {"compass_offset_rad", cal.compass_offset_rad},
                {"compass_sigma_rad", cal.compass_sigma_rad},
                {"gps_fixes_span_m", fit.span_m},
                {"known_gps_to_map_xy", {known_gps.x(), known_gps.y()}},
                {"known_compass_offset_rad", wrapAngle(circularMean(true_offsets))}};
  }

  // Outputs: the robots' map and trajectories.
  std::error_code made;
  std::filesystem::create_directories(out, made);
  if (made) throw FileError(out, "cannot create the output folder: " + made.message());
  const auto merged_points = merged.points();
  merged.writeOctomap(out / "map.bt");
  msgs::PointCloud cloud;
  cloud.points = merged_points;
  io::writePointCloud(out / "map.pcd", cloud);

  nlohmann::json robots = nlohmann::json::object();
  double worst_drift = 0, worst_max = 0, worst_ape = 0, worst_rpe = 0, worst_ms = 0, worst_p95 = 0;
  std::size_t total_scans = 0;
  std::unordered_map<std::uint64_t, Eigen::Vector3f> all_hits;
  for (const auto& m : mappers) {
    // Truth at the estimates' stamps (estimates the truth does not cover are left out).
    TimedPoses truth_at_est, est;
    for (std::size_t i = 0; i < m->estimate.size(); ++i)
      if (m->truth.covers(m->estimate.t[i])) {
        truth_at_est.add(m->estimate.t[i], m->truth.at(m->estimate.t[i]));
        est.add(m->estimate.t[i], m->estimate.poses[i]);
      }
    const auto est_traj = toTrajectory(est), true_traj = toTrajectory(truth_at_est);
    io::writeTumTrajectory(out / fmt::format("trajectory_est_{}.tum", m->name), est_traj);
    io::writeTumTrajectory(out / fmt::format("trajectory_true_{}.tum", m->name), true_traj);
    if (m->uav) {
      io::writeTumTrajectory(out / "trajectory_est.tum", est_traj);
      io::writeTumTrajectory(out / "trajectory_true.tum", true_traj);
    }
    double max_err = 0;
    for (std::size_t i = 0; i < est.size(); ++i)
      max_err = std::max(max_err, (est.poses[i].translation() - truth_at_est.poses[i].translation()).norm());
    const double drift = driftPercent(truth_at_est.poses, est.poses);
    double ape = 0, rpe = 0;
    if (est.size() > 2) ape = io::absolutePoseError(true_traj, est_traj, io::AlignMode::SE3).stats.rmse;
    try {
      rpe = io::relativePoseError(true_traj, est_traj, 10.0).stats.rmse;
    } catch (const Error&) {
      rpe = 0;  // a path shorter than 10 m
    }
    const auto& ms = m->node->statistics().ms_per_scan;
    double mean_ms = 0;
    for (double v : ms) mean_ms += v;
    mean_ms = ms.empty() ? 0 : mean_ms / static_cast<double>(ms.size());
    const auto own = m->own_map->points();
    std::vector<Eigen::Vector3d> hits;
    for (const auto& [k, p] : m->truth_hits) {
      hits.push_back(p.cast<double>());
      all_hits.try_emplace(k, p);
    }
    std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) { return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z()); });
    double accuracy = 0;
    for (const auto& p : own) accuracy += distanceToSurfaces(world, p.cast<double>());
    accuracy = own.empty() ? 0 : accuracy / static_cast<double>(own.size());
    const auto inner = groundFloorInnerWallSamples(world);
    nlohmann::json r = {{"kind", m->uav ? "uav" : "ugv"},
                        {"drift_pct", drift},
                        {"max_error_m", max_err},
                        {"ape_rmse_m", ape},
                        {"rpe_rmse_m", rpe},
                        {"ms_per_scan_mean", mean_ms},
                        {"ms_per_scan_p95", percentile(ms, 0.95)},
                        {"scans", m->node->statistics().scans},
                        {"unreliable_scans", m->node->statistics().unreliable},
                        {"path_m", 0.0},
                        {"map_points", own.size()},
                        {"map_accuracy_m", accuracy},
                        {"map_coverage", coveredShare(hits, own)},
                        {"interior_coverage", coveredShare(inner, own)}};
    double path = 0;
    for (std::size_t i = 1; i < truth_at_est.size(); ++i)
      path += (truth_at_est.poses[i].translation() - truth_at_est.poses[i - 1].translation()).norm();
    r["path_m"] = path;
    robots[m->name] = r;
    worst_drift = std::max(worst_drift, drift);
    worst_max = std::max(worst_max, max_err);
    worst_ape = std::max(worst_ape, ape);
    worst_rpe = std::max(worst_rpe, rpe);
    worst_ms = std::max(worst_ms, mean_ms);
    worst_p95 = std::max(worst_p95, percentile(ms, 0.95));
    total_scans += m->node->statistics().scans;
  }

  map::savePriorMapCalibration(out / "calibration.yaml", cal);

  std::vector<Eigen::Vector3d> hits;
  for (const auto& [k, p] : all_hits) hits.push_back(p.cast<double>());
  double accuracy = 0;
  for (const auto& p : merged_points) accuracy += distanceToSurfaces(world, p.cast<double>());
  accuracy = merged_points.empty() ? 0 : accuracy / static_cast<double>(merged_points.size());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const nlohmann::json j = {{"scenario", request.scenario.string()},
                            {"out", out.string()},
                            {"sim_seconds", t},
                            {"wall_seconds", wall},
                            {"routes_finished", pilots.finished()},
                            {"drift_pct", worst_drift},
                            {"max_error_m", worst_max},
                            {"ape_rmse_m", worst_ape},
                            {"rpe_rmse_m", worst_rpe},
                            {"ms_per_scan_mean", worst_ms},
                            {"ms_per_scan_p95", worst_p95},
                            {"scans", total_scans},
                            {"map_points", merged_points.size()},
                            {"map_accuracy_m", accuracy},
                            {"map_coverage", coveredShare(hits, merged_points)},
                            {"interior_coverage", coveredShare(groundFloorInnerWallSamples(world), merged_points)},
                            {"robots", robots},
                            {"calibration", cal_json}};
  if (!pilots.finished())
    std::cerr << fmt::format("brigade: warning: the mapping routes were not finished after {:.0f} s (--max-seconds)\n", t);
  return j;
}

void addMapBuildCommand(CLI::App* map, Action& action) {
  auto* cmd = map->add_subcommand("build", "The mapping run: fly and drive the arena without clutter, LOAM on each robot, one merged prior map");
  struct Options {
    std::string scenario, team, out, flight;
    std::optional<std::uint64_t> seed;
    double max_seconds = 1200;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--scenario", o->scenario, "scenario YAML (its clutter is left out)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--team", o->team, "team file (default: <scenario>.team.yaml beside it)");
  cmd->add_option("--out", o->out, "output folder (map.bt, map.pcd, trajectories, calibration.yaml)")->required();
  cmd->add_option("--flight", o->flight, "mapping flight parameters (YAML, sim::MappingFlightParams)")->check(CLI::ExistingFile);
  cmd->add_option("--seed", o->seed, "seed (sensor noise; default: the scenario's)");
  cmd->add_option("--max-seconds", o->max_seconds, "stop after this much simulated time even if the routes are not done")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", o->json, "print the figures as JSON (no progress line)");
  cmd->callback([o, &action] {
    action = [o] {
      MapBuildRequest r;
      r.scenario = o->scenario;
      r.team = o->team;
      r.out = o->out;
      r.seed = o->seed;
      r.max_seconds = o->max_seconds;
      r.live = !o->json && isatty(STDOUT_FILENO);
      if (!o->flight.empty()) r.flight = loadParams<sim::MappingFlightParams>(o->flight);
      const nlohmann::json j = buildPriorMap(r);
      if (o->json) {
        printJson(j);
      } else {
        std::cout << fmt::format("prior map in {}: {} points (accuracy {:.3f} m, coverage {:.3f}, ground-floor interior {:.3f})\n",
                                 j["out"].get<std::string>(), j["map_points"].get<std::size_t>(), j["map_accuracy_m"].get<double>(),
                                 j["map_coverage"].get<double>(), j["interior_coverage"].get<double>());
        for (const auto& [name, rj] : j["robots"].items())
          std::cout << fmt::format("  {:8s} drift {:.2f} %, max error {:.2f} m, APE {:.3f} m, {} scans at {:.1f} ms\n", name,
                                   rj["drift_pct"].get<double>(), rj["max_error_m"].get<double>(), rj["ape_rmse_m"].get<double>(),
                                   rj["scans"].get<std::size_t>(), rj["ms_per_scan_mean"].get<double>());
        std::cout << fmt::format("  calibration: GPS to map ({:.2f}, {:.2f}) m, {:.4f} rad, sigma {:.2f} m; compass offset {:.4f} rad\n",
                                 j["calibration"]["gps_to_map_xy"][0].get<double>(), j["calibration"]["gps_to_map_xy"][1].get<double>(),
                                 j["calibration"]["gps_to_map_yaw_rad"].get<double>(), j["calibration"]["gps_sigma_m"].get<double>(),
                                 j["calibration"]["compass_offset_rad"].get<double>());
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
