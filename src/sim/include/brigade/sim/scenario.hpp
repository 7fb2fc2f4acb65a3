#pragma once
// A scenario: the arena, the team (each robot from a platform profile), wind, GPS faults, the
// seed and the duration. Files: scenarios/<name>/default.yaml, robots/<platform>.yaml.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "brigade/core/params.hpp"
#include "brigade/sim/arena.hpp"
#include "brigade/sim/blanket.hpp"
#include "brigade/sim/fires.hpp"
#include "brigade/sim/hot_objects.hpp"
#include "brigade/sim/lidar.hpp"
#include "brigade/sim/pan_tilt.hpp"
#include "brigade/sim/sensor_models.hpp"
#include "brigade/sim/thermal_camera.hpp"
#include "brigade/sim/vehicles.hpp"
#include "brigade/sim/water_jet.hpp"

namespace brigade::sim {

/// What one platform is: its sensors, dynamics and payload (robots/m600.yaml, ...).
struct RobotProfile {
  std::string platform = "m210";
  std::string kind = "uav";  ///< uav or ugv
  double water_litres = 1.0;
  int blankets = 0;
  Eigen::Vector3d lidar_offset{0.0, 0.0, 0.3};  ///< sensor position on the body [m]
  LidarParams lidar;
  ImuParams imu;
  AltimeterParams altimeter;
  GpsParams gps;
  UavDynamicsParams uav;
  UgvDynamicsParams ugv;
  std::vector<ThermalCameraParams> thermal_cameras{ThermalCameraParams{}};
  bool has_pump = true;
  PumpParams pump;
  bool has_pan_tilt = false;
  PanTiltParams pan_tilt;
  BlanketParams blanket;
  PlanarLidarParams lidar2d;
  void visit(ParamVisitor& v) {
    v.choice("platform", platform, "platform name", {"m600", "m210", "siar"});
    v.choice("kind", kind, "aerial or ground vehicle", {"uav", "ugv"});
    v.value("water_litres", water_litres, "water tank [L]", {.min = 0.0, .max = 20.0});
    v.value("blankets", blankets, "fire blankets carried", {.min = 0, .max = 4});
    v.value("lidar_offset", lidar_offset, "LIDAR position in the body frame [m]");
    v.group("lidar", lidar, "3D LIDAR");
    v.group("imu", imu, "IMU with magnetometer");
    v.group("altimeter", altimeter, "altimeter (UAVs)");
    v.group("gps", gps, "GPS receiver (UAVs)");
    v.group("uav", uav, "UAV dynamics (kind uav)");
    v.group("ugv", ugv, "UGV dynamics (kind ugv)");
    v.list("thermal_cameras", thermal_cameras, "radiometric thermal cameras");
    v.value("has_pump", has_pump, "carries a pump and a water tank");
    v.group("pump", pump, "pump and nozzle");
    v.value("has_pan_tilt", has_pan_tilt, "carries a pan & tilt unit (camera and hose)");
    v.group("pan_tilt", pan_tilt, "pan & tilt unit");
    v.group("blanket", blanket, "fire blanket gripper and fall (when blankets > 0)");
    v.group("lidar2d", lidar2d, "planar LIDAR for obstacle avoidance");
    bool mounts_ok = has_pan_tilt || pump.mount != "pan_tilt";
    for (const auto& c : thermal_cameras) mounts_ok = mounts_ok && (has_pan_tilt || c.mount != "pan_tilt");
    v.check(mounts_ok, "has_pan_tilt", "a camera or the nozzle is mounted on the pan & tilt unit, which this platform lacks");
  }
};

struct RobotSpec {
  std::string name;
  std::string profile;  ///< path of the profile YAML, relative to the scenario file
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::vector<GpsFault> gps_faults;
  std::vector<double> landing_zone;  ///< [x, y, z]; empty: where it started
  RobotProfile loaded;  ///< filled by loadScenario
  void visit(ParamVisitor& v) {
    v.value("name", name, "robot name (its host on the Bus)");
    v.value("profile", profile, "platform profile file, relative to this file");
    v.value("start", start, "start position of the base [m]");
    v.value("yaw", yaw, "start heading [rad]", {.min = -7.0, .max = 7.0});
    v.list("gps_faults", gps_faults, "GPS faults of this robot");
    v.values("landing_zone", landing_zone, "its own landing zone [x, y, z] (default: the start)");
    v.check(landing_zone.empty() || landing_zone.size() == 3, "landing_zone", "must be [x, y, z]");
  }
};

struct WindSpec {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double gust_stddev = 1.0;          ///< m/s
  double gust_time_constant_s = 3.0;
  /// Under a slab or roof (a UAV through a window, the UGV indoors) only this share of the gust
  /// reaches a vehicle: draughts through the openings, not the open-field wind.
  double sheltered_gust_fraction = 0.2;
  /// The control station's anemometer: readings of the wind at the mast (the mean plus a gust of
  /// its own, same statistics) with this noise per axis, published on "station/wind"; rate 0: none.
  double anemometer_rate_hz = 1.0;
  double anemometer_noise_m_s = 0.2;
  void visit(ParamVisitor& v) {
    v.value("mean", mean, "mean wind [m/s, ENU]");
    v.value("gust_stddev", gust_stddev, "gust standard deviation [m/s] (gusts reach about 3 sigma)", {.min = 0.0, .max = 10.0});
    v.value("gust_time_constant_s", gust_time_constant_s, "correlation time of gusts [s]", positive<double>());
    v.value("sheltered_gust_fraction", sheltered_gust_fraction, "share of the gust felt under a slab or roof", {.min = 0.0, .max = 1.0});
    v.value("anemometer_rate_hz", anemometer_rate_hz, "station anemometer readings per second (0: none) [Hz]", {.min = 0.0, .max = 50.0});
    v.value("anemometer_noise_m_s", anemometer_noise_m_s, "station anemometer noise per axis [m/s]", {.min = 0.0, .max = 5.0});
  }
};

/// A window of simulated time in which the Bus drops messages: every link to and from `host`,
/// or only the link between `host` and `peer` (both directions).
struct CommOutageSpec {
  double start_s = 0.0;
  double duration_s = 60.0;
  std::string host = "station";
  std::string peer;  ///< empty: every other host
  void visit(ParamVisitor& v) {
    v.value("start_s", start_s, "start [s of simulated time]", {.min = 0.0});
    v.value("duration_s", duration_s, "length [s]", positive<double>());
    v.value("host", host, "host cut off: a robot's name or 'station'");
    v.value("peer", peer, "only the link between host and this host (default: every link of host)");
  }
};

/// One mount's true pose against the robot's own configuration: the simulator applies it, the
/// robot does not know it (the cause of the paper's 350 ml: a misaligned hose).
struct MountErrorSpec {
  std::string camera;     ///< in a camera list: which camera
  double pan_deg = 0.0;   ///< about its z (left positive)
  double tilt_deg = 0.0;  ///< about its y (down positive, as the pan & tilt unit)
  double roll_deg = 0.0;  ///< about its x (the jet's or the view's axis)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< position error [m]
  void visit(ParamVisitor& v) {
    v.value("camera", camera, "camera name (in cameras)");
    v.value("pan_deg", pan_deg, "pan error [deg]", {.min = -45.0, .max = 45.0});
    v.value("tilt_deg", tilt_deg, "tilt error [deg]", {.min = -45.0, .max = 45.0});
    v.value("roll_deg", roll_deg, "roll error [deg]", {.min = -45.0, .max = 45.0});
    v.value("offset", offset, "position error [m]");
    v.check(offset.norm() <= 0.5, "offset", "a mounting error beyond 0.5 m is not an error but another robot");
  }
  /// The true pose is the configured one times this, in the nozzle's or camera's own frame
  /// (offset, then pan, tilt, roll).
  Pose3 pose() const {
    Pose3 p = Pose3::Identity();
    p.translation() = offset;
    p.linear() = rotationFromRollPitchYaw(roll_deg * kPi / 180.0, tilt_deg * kPi / 180.0, pan_deg * kPi / 180.0);
    return p;
  }
};

/// A robot's mounting errors: its nozzle (SIAR: against the camera on the same pan & tilt head,
/// so the water lands off where the camera centre looks) and its cameras.
struct MountingErrorSpec {
  std::string robot;
  MountErrorSpec nozzle;
  std::vector<MountErrorSpec> cameras;
  void visit(ParamVisitor& v) {
    v.value("robot", robot, "robot name");
    v.group("nozzle", nozzle, "true nozzle pose against the configured one");
    v.list("cameras", cameras, "true camera poses against the configured ones");
  }
};

/// Water cooling a hot plate where it lands, as a real thermal camera sees it; the spot fades back
/// (a cell holds at most three films, the rest runs off, so a soaked spot reheats within a minute).
struct WetSpotParams {
  int cells = 24;            ///< grid per plate side
  double soak_mm = 0.1;      ///< a film this thick cools a cell 63 % of the way to the water
  double water_celsius = 30.0;
  double fade_time_s = 20.0;  ///< time constant of the plate reheating
  void visit(ParamVisitor& v) {
    v.value("cells", cells, "grid cells per plate side", {.min = 2, .max = 256});
    v.value("soak_mm", soak_mm, "water film that cools a cell 63 % of the way [mm]", positive<double>());
    v.value("water_celsius", water_celsius, "temperature of the water [deg C]", {.min = -10.0, .max = 100.0});
    v.value("fade_time_s", fade_time_s, "reheating time constant [s]", positive<double>());
  }
};

/// Per-trial clutter drawn from the seed: boxes a prior map does not have.
struct RandomClutterSpec {
  int count = 0;
  Eigen::Vector3d region_min{-20.0, -12.0, 0.0};
  Eigen::Vector3d region_max{24.0, 18.0, 0.0};
  double min_size_m = 0.6;
  double max_size_m = 2.0;
  double max_height_m = 1.6;
  double keep_clear_m = 2.5;  ///< from robots' starts, fires, the take-off zone and other geometry
  std::string material = "concrete";
  void visit(ParamVisitor& v) {
    v.value("count", count, "number of boxes", {.min = 0, .max = 200});
    v.value("region_min", region_min, "minimum corner of the area they stand in [m] (z ignored)");
    v.value("region_max", region_max, "maximum corner of the area [m] (z ignored)");
    v.value("min_size_m", min_size_m, "smallest footprint side [m]", positive<double>());
    v.value("max_size_m", max_size_m, "largest footprint side [m]", positive<double>());
    v.value("max_height_m", max_height_m, "tallest box [m]", positive<double>());
    v.value("keep_clear_m", keep_clear_m, "clearance kept around robots, fires and geometry [m]", {.min = 0.0});
    v.value("material", material, "arena material of the boxes");
    v.check(max_size_m >= min_size_m, "max_size_m", "must not be below min_size_m");
  }
};

/// An axis-aligned area on the ground.
struct ZoneSpec {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool empty() const { return !(max.array() > min.array()).head<2>().all(); }
  bool contains(const Eigen::Vector3d& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  void visit(ParamVisitor& v) {
    v.value("min", min, "minimum corner [m]");
    v.value("max", max, "maximum corner [m]");
  }
};

/// A reset the team calls (refill, battery, blanket): points are kept, the run becomes manual.
struct ResetSpec {
  double time_s = 0.0;
  std::string robot;
  void visit(ParamVisitor& v) {
    v.value("time_s", time_s, "when [s of simulated time]", {.min = 0.0});
    v.value("robot", robot, "which robot is refilled");
  }
};

struct ScenarioSpec {
  std::string name = "scenario";
  std::string arena = "arena.yaml";
  std::uint64_t seed = 1;
  double duration_s = 900.0;
  double physics_rate_hz = 100.0;
  std::vector<double> geo_origin{24.4167, 54.4350, 5.0};
  WindSpec wind;
  std::vector<RobotSpec> robots;
  std::string variant = "challenge3";
  std::string fire_placement = "drawn";
  std::vector<FireSpec> fires;
  FireTargetParams fire_targets;
  std::vector<BoxSpec> clutter;
  RandomClutterSpec random_clutter;
  ZoneSpec takeoff_zone;
  std::vector<ResetSpec> resets;
  SunSpec sun;
  std::vector<HotObjectSpec> hot_objects;
  WetSpotParams wet_spots;
  std::vector<CommOutageSpec> comm_outages;
  std::vector<MountingErrorSpec> mounting_errors;
  void visit(ParamVisitor& v) {
    v.value("name", name, "scenario name");
    v.value("arena", arena, "arena description, relative to this file");
    v.value("seed", seed, "seed of every random stream of the trial");
    v.value("duration_s", duration_s, "trial length [s] (15 min in Challenge 3)", positive<double>());
    v.value("physics_rate_hz", physics_rate_hz, "vehicle dynamics rate [Hz]", {.min = 10.0, .max = 2000.0});
    v.values("geo_origin", geo_origin, "latitude [deg], longitude [deg], altitude [m] of the map origin", {}, 3);
    v.group("wind", wind, "wind and gusts");
    v.list("robots", robots, "the team");
    v.choice("variant", variant, "rules: challenge3 (8 fires, 15 min) or grand_challenge (no blanket fires, 25 min)",
             {"challenge3", "grand_challenge"});
    v.choice("fire_placement", fire_placement, "drawn from the arena's fire sites under the seed, or fixed by 'fires'",
             {"drawn", "fixed"});
    v.list("fires", fires, "the fires when fire_placement is fixed");
    v.group("fire_targets", fire_targets, "target sizes of the rules");
    v.list("clutter", clutter, "per-trial boxes the prior map does not have");
    v.group("random_clutter", random_clutter, "per-trial boxes drawn from the seed");
    v.group("takeoff_zone", takeoff_zone, "the shared take-off zone every UAV starts in (empty: anywhere)");
    v.list("resets", resets, "resets called during the trial");
    v.group("sun", sun, "where the sun is (glints)");
    v.list("hot_objects", hot_objects, "hot things that are not fires (thermal cameras only: not scored, not in the prior map)");
    v.group("wet_spots", wet_spots, "water cooling the plates it lands on");
    v.list("comm_outages", comm_outages, "windows in which the Bus drops messages (applyCommOutages)");
    v.list("mounting_errors", mounting_errors, "true mounts against the robots' configuration (simulator only)");
  }
};

struct Scenario {
  std::filesystem::path file;
  ScenarioSpec spec;
  World world;
  std::vector<Fire> fires;
  std::vector<HotObject> hot_objects;
};

struct ScenarioLoadOptions {
  /// false: the per-trial clutter (fixed and random) is left out, as for the mapping flight,
  /// which happens before the trial.
  bool clutter = true;
};

/// Loads a scenario, its arena and its robot profiles; places fires (drawn or fixed) and clutter;
/// checks that robots start in free space, names are unique, fires sit on surfaces. Errors name
/// the file and key. `seed` overrides the file's seed (fires and clutter are drawn from it).
Scenario loadScenario(const std::filesystem::path& file, std::optional<std::uint64_t> seed = std::nullopt,
                      ScenarioLoadOptions options = {});

}  // namespace brigade::sim
