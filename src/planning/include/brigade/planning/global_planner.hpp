#pragma once
// The global planner: Lazy Theta* on the prior map (3D for UAVs, a 2D slice of the floor for the
// UGV) between world points. A start or goal inside an (inflated) obstacle is snapped to the
// nearest usable cell within `snap_radius_m`, or refused with a message saying so.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/params.hpp"
#include "brigade/planning/lazy_theta_star.hpp"
#include "brigade/planning/reachability.hpp"

namespace brigade::planning {

struct GlobalPlannerParams {
  LazyThetaStarParams search;
  double snap_radius_m = 1.0;
  bool check_reachability = true;  ///< label free regions once, and fail at once between separate ones
  /// A start outside the map (a gust or a manoeuvre carried the UAV past its edge) is planned from
  /// the nearest point inside, with the straight line back in first, when within this of the map.
  double return_from_outside_m = 15.0;
  void visit(ParamVisitor& v) {
    v.group("search", search, "Lazy Theta* parameters");
    v.value("snap_radius_m", snap_radius_m, "how far a blocked start or goal may be moved to a free cell [m]", {.min = 0.0, .max = 20.0});
    v.value("check_reachability", check_reachability, "fail at once when start and goal lie in separate free regions");
    v.value("return_from_outside_m", return_from_outside_m, "how far outside the map a start may be: planned from the nearest point inside [m]", {.min = 0.0, .max = 100.0});
  }
};

struct PlannedPath {
  bool found = false;
  std::string failure;
  std::vector<Eigen::Vector3d> points;  ///< world, start first
  double length_m = 0.0;
  double min_clearance_m = 0.0;         ///< to the nearest (uninflated) obstacle, over the cells passed
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), goal = Eigen::Vector3d::Zero();  ///< as used, after snapping
  bool start_snapped = false, goal_snapped = false;
  GridPath grid_path;
  SearchStatistics stats;
};

/// The usable cell nearest to `p` (2D grids: in their layer) within `radius_m`; `moved` says
/// whether it is another cell than the one holding `p`. False when there is none.
bool nearestFreeCell(const map::NavGrid& grid, const Eigen::Vector3d& p, double radius_m, Eigen::Vector3i& cell, bool& moved);

class GlobalPlanner {
 public:
  /// `grid` must outlive the planner. For a 2D grid, points keep the z of the request's start.
  GlobalPlanner(const map::NavGrid& grid, GlobalPlannerParams params);
  PlannedPath plan(const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  const map::NavGrid& grid() const { return *grid_; }

 private:
  const map::NavGrid* grid_;
  GlobalPlannerParams params_;
  LazyThetaStar search_;
  std::unique_ptr<Reachability> reachability_;  ///< built at the first query
};

}  // namespace brigade::planning
