#pragma once
// What a robot knows about itself: its onboard configuration,
// scenarios/<arena>/onboard/<platform>.yaml. The sensors' mounting here is what the robot was
// told (its calibration); the simulator's profile holds the truth, which may differ.

#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "brigade/comm/compute_stage.hpp"
#include "brigade/control/pure_pursuit.hpp"
#include "brigade/control/uav_tracker.hpp"
#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/localization/params.hpp"
#include "brigade/odometry/params.hpp"
#include "brigade/planning/global_planner.hpp"
#include "brigade/robot/jet_model.hpp"
#include "brigade/robot/mounting.hpp"
#include "brigade/tasks/extinguish_behaviours.hpp"
#include "brigade/tasks/motion_tasks.hpp"

namespace brigade::robot {

/// How the robot moves on the prior map: the planning grid, the global planner, the trackers.
struct NavigationParams {
  /// The prior map resampled for planning: 0.2 m cells make the 3D search over the arena slow.
  double resolution_m = 0.4;
  double inflation_m = 0.8;                        ///< robot radius plus margin [m]
  /// UAVs: the collision body's centre above base_link, which the planners plan: both lower the
  /// obstacles by it (M600 0.85 m, M210 0.6 m: the body's radius above its landing gear).
  double body_centre_m = 0.0;
  std::vector<double> floor_slice_m{0.2, 1.0};     ///< UGV: heights of the floor slice it plans on [m]
  planning::GlobalPlannerParams planner;
  control::UavTrackerParams uav_tracker;
  control::PurePursuitParams ugv_tracker;
  tasks::MotionTaskParams motion;
  tasks::LocalPlanningParams local_planner;  ///< GoToGoal's rolling-grid re-planning (planar for a UGV)
  void visit(ParamVisitor& v);
};

struct OnboardConfig {
  std::string platform = "m210";  ///< m600, m210 or siar
  std::string kind = "uav";       ///< uav or ugv
  Mounting lidar;
  Mounting imu;
  /// The altimeter's mounting: its range starts there, not at base_link (only the height counts:
  /// it looks straight down).
  Mounting altimeter;
  std::string odometry_source = "loam";  ///< loam (the LOAM node) or simulated (the simulator's stand-in)
  odometry::OdometryParams odometry;
  bool odometry_uses_gyro = true;  ///< predict and deskew rotations with the IMU's rates
  /// What one LOAM scan costs on the robot's computer (charged in simulated time).
  comm::ComputeLatency odometry_compute{.mean_ms = 25.0, .jitter_ms = 5.0, .min_ms = 10.0};
  localization::LocalizerParams localization;  ///< map-based MCL (a UGV runs it in UGV mode)
  /// What one filter update costs on the robot's computer.
  comm::ComputeLatency localization_compute{.mean_ms = 8.0, .jitter_ms = 2.0, .min_ms = 3.0};
  NavigationParams navigation;
  FireOnboardConfig fire;  ///< thermal cameras, pan & tilt unit, nozzle and jet model, perception
  tasks::UavServoParams facade_attack;  ///< UAVs: the facade water attack's servos and attack distance
  void visit(ParamVisitor& v);
};

/// Reads and validates an onboard file; ParamError names the file, line and key.
OnboardConfig loadOnboardConfig(const std::filesystem::path& file);

}  // namespace brigade::robot
