#pragma once
// Evaluation of a mapping run against ground truth (the simulator's side: the robots never see
// any of this): odometry drift in KITTI's manner, map accuracy and coverage against the true
// surfaces.

#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/io/trajectory.hpp"
#include "brigade/sim/world.hpp"

namespace brigade::app {

/// Poses by time, interpolated (slerp, linear) between samples.
struct TimedPoses {
  std::vector<double> t;
  std::vector<Pose3> poses;
  void add(double time, const Pose3& p) {
    t.push_back(time);
    poses.push_back(p);
  }
  bool covers(double time) const { return !t.empty() && time >= t.front() && time <= t.back(); }
  Pose3 at(double time) const;
  std::size_t size() const { return t.size(); }
};

/// The poses as a trajectory for io (TUM files, APE/RPE).
io::Trajectory toTrajectory(const TimedPoses& poses);

/// KITTI's odometry metric, scaled to the arena: the mean translation error over every sub-path
/// of `lengths` metres (measured on the truth, starting every `step`-th pose), in percent of
/// their length. Returns 0 when no sub-path fits.
double driftPercent(const std::vector<Pose3>& truth, const std::vector<Pose3>& estimate,
                    const std::vector<double>& lengths = {10, 20, 30, 40, 50}, std::size_t step = 10);

/// Distance from a point to the nearest surface of the world's solids (exact for boxes).
double distanceToSurfaces(const sim::World& world, const Eigen::Vector3d& p);

/// Points sampled every `spacing` metres on the vertical faces of solids that face indoor
/// ground-floor space: a point just off the face is in the open, has a solid above it within
/// 20 m (a slab or roof) and no solid below it down to the ground.
std::vector<Eigen::Vector3d> groundFloorInnerWallSamples(const sim::World& world, double spacing = 0.2);

/// Share of `samples` with a map point within `radius`.
double coveredShare(const std::vector<Eigen::Vector3d>& samples, const std::vector<Eigen::Vector3f>& map_points,
                    double radius = 0.2);


}  // namespace brigade::app
