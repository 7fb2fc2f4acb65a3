#pragma once
// A scenario: the arena, the team (each robot from a platform profile), wind, GPS faults, the
// seed and the duration. Files: scenarios/<name>/default.yaml, robots/<platform>.yaml.

#include <filesystem>
#include <string>
#include <vector>

#include "brigade/core/params.hpp"
#include "brigade/sim/arena.hpp"
#include "brigade/sim/lidar.hpp"
#include "brigade/sim/sensor_models.hpp"
#include "brigade/sim/vehicles.hpp"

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
  }
};

struct RobotSpec {
  std::string name;
  std::string profile;  ///< path of the profile YAML, relative to the scenario file
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::vector<GpsFault> gps_faults;
  RobotProfile loaded;  ///< filled by loadScenario
  void visit(ParamVisitor& v) {
    v.value("name", name, "robot name (its host on the Bus)");
    v.value("profile", profile, "platform profile file, relative to this file");
    v.value("start", start, "start position of the base [m]");
    v.value("yaw", yaw, "start heading [rad]", {.min = -7.0, .max = 7.0});
    v.list("gps_faults", gps_faults, "GPS faults of this robot");
  }
};

struct WindSpec {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double gust_stddev = 1.0;          ///< m/s
  double gust_time_constant_s = 3.0;
  void visit(ParamVisitor& v) {
    v.value("mean", mean, "mean wind [m/s, ENU]");
    v.value("gust_stddev", gust_stddev, "gust standard deviation [m/s] (gusts reach about 3 sigma)", {.min = 0.0, .max = 10.0});
    v.value("gust_time_constant_s", gust_time_constant_s, "correlation time of gusts [s]", positive<double>());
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
  void visit(ParamVisitor& v) {
    v.value("name", name, "scenario name");
    v.value("arena", arena, "arena description, relative to this file");
    v.value("seed", seed, "seed of every random stream of the trial");
    v.value("duration_s", duration_s, "trial length [s] (15 min in Challenge 3)", positive<double>());
    v.value("physics_rate_hz", physics_rate_hz, "vehicle dynamics rate [Hz]", {.min = 10.0, .max = 2000.0});
    v.values("geo_origin", geo_origin, "latitude [deg], longitude [deg], altitude [m] of the map origin", {}, 3);
    v.group("wind", wind, "wind and gusts");
    v.list("robots", robots, "the team");
  }
};

struct Scenario {
  std::filesystem::path file;
  ScenarioSpec spec;
  World world;
};

/// Loads a scenario, its arena and its robot profiles; checks that robots start in free space
/// and that names are unique. Errors name the file and key.
Scenario loadScenario(const std::filesystem::path& file);

}  // namespace brigade::sim
