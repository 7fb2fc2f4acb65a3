#include "brigade/planning/local_planner.hpp"

#include <cmath>

#include <fmt/format.h>

#include "brigade/core/polyline.hpp"
#include "brigade/core/clock.hpp"
#include "brigade/planning/global_planner.hpp"
#include "brigade/planning/line_of_sight.hpp"

namespace brigade::planning {

LocalPlanner::LocalPlanner(LocalPlannerParams params, const map::VoxelGrid* prior) : params_(params), prior_(prior) {}

void LocalPlanner::addCloud(const msgs::PointCloud& cloud, const Pose3& sensor_pose) {
  std::vector<Eigen::Vector3f> world;
  world.reserve(cloud.points.size());
  const Eigen::Matrix3f r = sensor_pose.linear().cast<float>();
  const Eigen::Vector3f t = sensor_pose.translation().cast<float>();
  for (const auto& p : cloud.points) world.push_back(r * p + t);
  scans_.push_back(std::move(world));
  while (static_cast<int>(scans_.size()) > params_.scans_kept) scans_.pop_front();
}

void LocalPlanner::addScan(const msgs::LaserScan& scan, const Pose3& sensor_pose) {
  msgs::PointCloud cloud;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!std::isfinite(r)) continue;
    const float a = scan.angle_min + scan.angle_increment * static_cast<float>(i);
    cloud.points.emplace_back(r * std::cos(a), r * std::sin(a), 0.0f);
  }
  addCloud(cloud, sensor_pose);
}

LocalPlan LocalPlanner::plan(const Eigen::Vector3d& robot, const std::vector<Eigen::Vector3d>& global_path) {
  Stopwatch clock;
  LocalPlan out;
  if (global_path.empty()) {
    out.failure = "no global path to follow";
    out.replan_global = true;
    return out;
  }
  // The window, aligned to the resolution so that cells keep their place as the robot moves.
  const double res = params_.resolution_m;
  map::GridGeometry geo;
  geo.resolution = res;
  Eigen::Vector3d size = params_.size_m;
  if (params_.planar) size.z() = res;
  geo.size = (size / res).array().round().cast<int>().max(1);
  geo.origin = ((robot - 0.5 * geo.size.cast<double>() * res) / res).array().floor() * res;
  if (params_.planar) geo.origin.z() = robot.z();
  std::vector<std::uint8_t> obstacle(geo.cellCount(), 0);
  // The prior map, sampled at the window's cell centres (for a 2D window: over the obstacle band).
  if (prior_) {
    const int layers = params_.planar ? std::max(1, static_cast<int>(std::ceil((params_.obstacle_z_max_m - params_.obstacle_z_min_m) / prior_->geometry().resolution))) : 1;
    for (int z = 0; z < geo.size.z(); ++z)
      for (int y = 0; y < geo.size.y(); ++y)
        for (int x = 0; x < geo.size.x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          Eigen::Vector3d p = geo.centerOf(c);
          if (!params_.planar) p.z() += params_.body_centre_m;  // where the body is with the base here
          bool occupied = false;
          for (int l = 0; l < layers && !occupied; ++l) {
            if (params_.planar) p.z() = robot.z() + params_.obstacle_z_min_m + (l + 0.5) * prior_->geometry().resolution;
            occupied = prior_->atWorld(p) == map::CellState::Occupied;
          }
          obstacle[geo.indexOf(c)] = occupied;
        }
  }
  const std::vector<std::uint8_t> prior_only = obstacle;
  // The latest scans.
  for (const auto& scan : scans_)
    for (const auto& pf : scan) {
      Eigen::Vector3d p = pf.cast<double>();
      if (!params_.planar) p.z() -= params_.body_centre_m;  // the base cell whose body holds it
      if (params_.planar) {
        const double h = p.z() - robot.z();
        if (h < params_.obstacle_z_min_m - res || h > params_.obstacle_z_max_m) continue;
        p.z() = geo.origin.z() + 0.5 * res;
      }
      const Eigen::Vector3i c = geo.cellOf(p);
      if (geo.contains(c)) obstacle[geo.indexOf(c)] = 1;
    }
  const map::NavGrid grid(geo, obstacle, map::NavGridParams{.inflation_m = params_.inflation_m, .unknown_is_obstacle = false});
  out.build_ms = clock.seconds() * 1e3;

  // The local goal: the look-ahead point on the global path, pulled back inside the window.
  const auto at = closestOnPath(global_path, robot, 0, params_.planar);
  const double remaining = pathLength(global_path) - at.along_m;
  double ahead = std::min(params_.lookahead_m, remaining);
  auto inside = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(res);
    Eigen::Vector3d q = p;
    if (params_.planar) q.z() = geo.origin.z() + 0.5 * res;
    return ((q - geo.origin).array() >= margin.array() * (params_.planar ? Eigen::Array3d(1, 1, 0) : Eigen::Array3d::Ones())).all() &&
           ((geo.maxCorner() - q).array() >= margin.array() * (params_.planar ? Eigen::Array3d(1, 1, 0) : Eigen::Array3d::Ones())).all();
  };
  Eigen::Vector3d goal = pointAlong(global_path, at, ahead);
  while (!inside(goal) && ahead > res) {
    ahead -= res;
    goal = pointAlong(global_path, at, ahead);
  }
  out.goal_is_final = ahead >= remaining - 1e-9;
  auto flat = [&](Eigen::Vector3d p) {
    if (params_.planar) p.z() = geo.origin.z() + 0.5 * res;
    return p;
  };
  // Does an obstacle the prior map lacks block the global path inside the window?
  {
    const CellMask scans_mask{obstacle.data(), geo.size};
    const Eigen::Vector3i a = geo.cellOf(flat(at.closest)), b = geo.cellOf(flat(goal));
    if (geo.contains(a) && geo.contains(b) && !lineOfSight(scans_mask, a, b)) {
      const CellMask prior_mask{prior_only.data(), geo.size};
      out.global_path_blocked = lineOfSight(prior_mask, a, b) || !prior_;
    }
  }
  // The global path itself while it is clear in the window and the robot is near it: a search
  // from the robot's cell would anchor the new path where the wind has pushed the robot, so the
  // tracker would never see (nor take back) the drift (trial1: an M600 sweeping a facade at 0.6 m/s
  // drifted 2 m off its path into tower_west, re-plan by re-plan).
  // Farther off, it is kept too while the straight way back to it is clear: a path searched from
  // the robot heads for the look-ahead point, which takes the drift back at a fifth of the
  // tracker's cross-track gain, and a gust that lasts outruns it (default seed 14: an M600 pushed
  // 2 m off its way over the annex met the AC unit, re-plan by re-plan).
  const CellMask inflated{grid.blockedMask().data(), geo.size};
  const bool way_back = params_.return_to_global && at.distance_m > params_.keep_global_within_m && [&] {
    const Eigen::Vector3i a = geo.cellOf(flat(robot)), b = geo.cellOf(flat(at.closest));
    return geo.contains(a) && geo.contains(b) && lineOfSight(inflated, a, b);
  }();
  if (at.distance_m <= params_.keep_global_within_m || way_back) {
    std::vector<Eigen::Vector3d> along{at.closest};
    for (const auto& v : verticesAhead(global_path, at, ahead)) along.push_back(global_path[v.index]);
    along.push_back(goal);
    bool clear = true;
    for (std::size_t i = 0; i + 1 < along.size() && clear; ++i) {
      const Eigen::Vector3i a = geo.cellOf(flat(along[i])), b = geo.cellOf(flat(along[i + 1]));
      clear = geo.contains(a) && geo.contains(b) && lineOfSight(inflated, a, b);
    }
    if (clear) {
      out.found = true;
      out.follows_global = true;
      out.local_goal = goal;
      out.path = along;
      if (params_.planar)
        for (auto& q : out.path) q.z() = robot.z();
      return out;
    }
  }
  LazyThetaStarParams sp = params_.search;
  sp.vertices = "centres";
  LazyThetaStar search(grid, sp);
  Eigen::Vector3i s, g;
  bool moved = false;
  if (!nearestFreeCell(grid, robot, params_.snap_radius_m, s, moved)) {
    out.failure = "the robot's cell and its surroundings are blocked in the local grid";
    out.replan_global = true;
    return out;
  }
  if (!nearestFreeCell(grid, goal, params_.snap_radius_m, g, moved)) {
    out.failure = fmt::format("the local goal ({:.2f}, {:.2f}, {:.2f}) is blocked", goal.x(), goal.y(), goal.z());
    out.replan_global = true;
    return out;
  }
  const GridPath path = search.plan(s, g);
  out.stats = path.stats;
  out.local_goal = geo.centerOf(g);
  if (!path.found) {
    out.failure = "no local path: " + path.failure;
    out.replan_global = true;
    return out;
  }
  out.found = true;
  out.path = pathPoints(path, geo);
  if (params_.planar)
    for (auto& p : out.path) p.z() = robot.z();
  out.path.front() = robot;
  return out;
}

}  // namespace brigade::planning
