#include "brigade/robot/onboard_config.hpp"

#include <cmath>

namespace brigade::robot {

Pose3 Mounting::pose() const {
  const double k = kPi / 180.0;
  return makePose(offset.x(), offset.y(), offset.z(), roll_pitch_yaw_deg.x() * k, roll_pitch_yaw_deg.y() * k,
                  roll_pitch_yaw_deg.z() * k);
}

void Mounting::visit(ParamVisitor& v) {
  v.value("offset", offset, "position on the body (base_link) [m]");
  v.value("roll_pitch_yaw_deg", roll_pitch_yaw_deg, "orientation on the body, Z-Y-X [deg]");
  for (int i = 0; i < 3; ++i)
    v.check(std::isfinite(offset[i]) && std::isfinite(roll_pitch_yaw_deg[i]) && std::abs(roll_pitch_yaw_deg[i]) <= 360.0,
            "roll_pitch_yaw_deg", "must be finite, within +-360 deg");
}

void NavigationParams::visit(ParamVisitor& v) {
  v.value("resolution_m", resolution_m, "planning grid cell (the prior map resampled) [m]", {.min = 0.05, .max = 2.0});
  v.value("inflation_m", inflation_m, "robot radius plus margin the obstacles grow by [m]", {.min = 0.0, .max = 5.0});
  v.value("body_centre_m", body_centre_m, "UAVs: the collision body's centre above base_link (obstacles lowered by it) [m]", {.min = 0.0, .max = 5.0});
  v.values("floor_slice_m", floor_slice_m, "UGV: [min, max] heights of the floor slice it plans on [m]", {}, 2);
  v.group("planner", planner, "global planner (Lazy Theta*)");
  v.group("uav_tracker", uav_tracker, "UAV path tracker");
  v.group("ugv_tracker", ugv_tracker, "UGV pure pursuit");
  v.group("motion", motion, "motion task timeouts and tolerances");
  v.group("local_planner", local_planner, "GoToGoal's local planner on the latest LIDAR scans");
  v.check(local_planner.planner.inflation_m <= inflation_m + 1e-9, "local_planner", "planner.inflation_m must not exceed inflation_m (the local grid would block the global path's cells)");
  v.check(floor_slice_m.size() != 2 || floor_slice_m[1] > floor_slice_m[0], "floor_slice_m", "must be [min, max] with max > min");
}

void OnboardConfig::visit(ParamVisitor& v) {
  v.choice("platform", platform, "the airframe or vehicle", {"m600", "m210", "siar"});
  v.choice("kind", kind, "aerial or ground robot", {"uav", "ugv"});
  v.group("lidar", lidar, "the OS1-16's mounting");
  v.group("imu", imu, "the IMU's mounting");
  v.group("altimeter", altimeter, "the altimeter's mounting (its range starts there)");
  v.choice("odometry_source", odometry_source, "who publishes <robot>/odom", {"loam", "simulated"});
  v.group("odometry", odometry, "LIDAR odometry and mapping (LOAM)");
  v.value("odometry_uses_gyro", odometry_uses_gyro, "LOAM predicts and deskews rotations with the IMU's rates");
  v.group("odometry_compute", odometry_compute, "onboard time of one LOAM scan");
  v.group("localization", localization, "Monte Carlo localization on the prior map");
  v.group("localization_compute", localization_compute, "onboard time of one filter update");
  v.group("navigation", navigation, "planning grid, planner, trackers");
  v.group("fire", fire, "thermal cameras, pan & tilt unit, nozzle and jet model, fire perception");
  v.group("facade_attack", facade_attack, "UAVs: the facade water attack (servos, attack distance, gust estimate)");
}

OnboardConfig loadOnboardConfig(const std::filesystem::path& file) { return loadParams<OnboardConfig>(file); }

}  // namespace brigade::robot
