#pragma once
// The local planner: a rolling grid around the robot (12 x 12 x 6 m at 0.2 m for UAVs; one layer
// for the UGV), rebuilt at every scan from the prior map and the latest LIDAR points (3D clouds,
// or the UGV's planar scans, as the paper's UGV used its 2D LIDAR), planned with Lazy Theta*
// towards a look-ahead point on the global path. Obstacles the prior map lacks that block the
// global path are reported, and a local failure asks for a global re-plan. While the global path
// is clear in the window the plan is that stretch of it (from the point closest to the robot), so a
// robot pushed off it is brought back instead of re-planned from where it drifted to.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/planning/lazy_theta_star.hpp"

namespace brigade::planning {

struct LocalPlannerParams {
  Eigen::Vector3d size_m{12.0, 12.0, 6.0};
  double resolution_m = 0.2;
  bool planar = false;              ///< one layer (UGV): points between obstacle_z_min/max above the robot count
  double obstacle_z_min_m = 0.1;    ///< planar: heights above the robot's base that are obstacles
  double obstacle_z_max_m = 1.2;
  double lookahead_m = 5.0;
  double inflation_m = 0.4;
  /// 3D: the robot's body centre above the base the planner plans (a UAV's collision body sits
  /// above its base_link): obstacles are lowered by it, so margins hold for the body [m].
  double body_centre_m = 0.0;
  int scans_kept = 3;               ///< the latest scans fused into the grid
  double snap_radius_m = 0.6;
  /// The global path is kept (not re-planned from the robot) while it is clear in the window and
  /// the robot is within this of it; 0: always search from the robot.
  double keep_global_within_m = 2.0;
  /// Farther off, the clear global path is kept too while the straight way back to it is clear.
  bool return_to_global = true;
  LazyThetaStarParams search;
  void visit(ParamVisitor& v) {
    v.value("size_m", size_m, "window size around the robot [m]");
    v.value("resolution_m", resolution_m, "cell size [m]", positive<double>());
    v.value("planar", planar, "plan on one layer (UGV)");
    v.value("obstacle_z_min_m", obstacle_z_min_m, "planar: lowest obstacle height above the base [m]");
    v.value("obstacle_z_max_m", obstacle_z_max_m, "planar: highest obstacle height above the base [m]");
    v.value("lookahead_m", lookahead_m, "local goal distance along the global path [m]", positive<double>());
    v.value("inflation_m", inflation_m, "robot radius [m]", {.min = 0.0});
    v.value("body_centre_m", body_centre_m, "3D: the body's centre above the planned base [m]", {.min = 0.0, .max = 5.0});
    v.value("scans_kept", scans_kept, "latest scans fused", {.min = 1, .max = 50});
    v.value("snap_radius_m", snap_radius_m, "how far a blocked local goal may move [m]", {.min = 0.0});
    v.value("return_to_global", return_to_global, "farther off, keep the clear global path while the way back to it is clear");
    v.value("keep_global_within_m", keep_global_within_m, "keep the global path while clear and the robot within this of it [m]", {.min = 0.0});
    v.group("search", search, "Lazy Theta* parameters of the local search");
    v.check((size_m.array() > 0).all(), "size_m", "must be positive on every axis");
  }
};

struct LocalPlan {
  bool found = false;
  std::string failure;
  std::vector<Eigen::Vector3d> path;      ///< world, from the robot to the local goal
  Eigen::Vector3d local_goal = Eigen::Vector3d::Zero();
  bool goal_is_final = false;             ///< the local goal is the global path's end
  bool follows_global = false;            ///< the path is the global path's own stretch (clear in the window)
  bool global_path_blocked = false;       ///< an obstacle missing from the prior map sits on the global path
  bool replan_global = false;             ///< ask the global planner again
  SearchStatistics stats;
  double build_ms = 0.0;                  ///< building the rolling grid
};

class LocalPlanner {
 public:
  /// `prior` may be null (no prior map: the scans alone).
  LocalPlanner(LocalPlannerParams params, const map::VoxelGrid* prior);

  /// A 3D cloud in its sensor frame and the sensor's world pose.
  void addCloud(const msgs::PointCloud& cloud, const Pose3& sensor_pose);
  /// A planar scan (the UGV's Hokuyo) and the sensor's world pose.
  void addScan(const msgs::LaserScan& scan, const Pose3& sensor_pose);
  /// Plans from `robot` towards the look-ahead point of `global_path`.
  LocalPlan plan(const Eigen::Vector3d& robot, const std::vector<Eigen::Vector3d>& global_path);
  const LocalPlannerParams& params() const { return params_; }

 private:
  LocalPlannerParams params_;
  const map::VoxelGrid* prior_;
  std::deque<std::vector<Eigen::Vector3f>> scans_;  ///< world points of the latest scans
};

}  // namespace brigade::planning
