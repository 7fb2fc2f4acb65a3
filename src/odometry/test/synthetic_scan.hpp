#pragma once
// A small analytic world for odometry tests: axis-aligned solid boxes and rooms (boxes seen from
// inside), scanned by an OS1-16-like LIDAR whose columns fire over the sweep from a moving pose.

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/msgs/sensors.hpp"

namespace brigade::odometry::testing {

struct Box {
  Eigen::Vector3d min, max;
  bool room = false;  ///< seen from inside: the ray leaves through its walls
};

struct World {
  std::vector<Box> boxes;
  /// Distance along the unit ray to the first surface, or infinity.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& b : boxes) {
      double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          if (o[a] < b.min[a] || o[a] > b.max[a]) t0 = std::numeric_limits<double>::infinity();
          continue;
        }
        double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      if (t0 > t1) continue;
      const double t = b.room ? t1 : t0;
      if (t > 1e-6 && t < best) best = t;
    }
    return best;
  }
};

struct ScanSpec {
  int rings = 16;
  double vertical_fov_deg = 33.2;
  int columns = 1024;
  double sweep_s = 0.1;
  double noise_m = 0.0;
  double max_range_m = 100.0;
  unsigned seed = 1;
};

/// `pose_at(t)` is the sensor pose t seconds into the sweep.
inline msgs::PointCloud scanWorld(const World& world, const std::function<Pose3(double)>& pose_at, const ScanSpec& spec = {}) {
  msgs::PointCloud cloud;
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise_m > 0 ? spec.noise_m : 1.0);
  const double half = spec.vertical_fov_deg * kPi / 360.0;
  for (int c = 0; c < spec.columns; ++c) {
    const double t = c * spec.sweep_s / spec.columns;
    const Pose3 pose = pose_at(t);
    const double az = -2.0 * kPi * c / spec.columns;
    for (int r = 0; r < spec.rings; ++r) {
      const double el = spec.rings > 1 ? -half + 2.0 * half * r / (spec.rings - 1) : 0.0;
      const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double range = world.cast(pose.translation(), pose.linear() * dir);
      if (!(range < spec.max_range_m)) continue;
      const double measured = range + (spec.noise_m > 0 ? noise(rng) * spec.noise_m : 0.0);
      cloud.points.push_back((dir * measured).cast<float>());
      cloud.ring.push_back(static_cast<std::uint16_t>(r));
      cloud.time.push_back(static_cast<float>(t));
    }
  }
  return cloud;
}

/// A hall with pillars and boxes: enough structure in every direction.
inline World structuredHall() {
  World w;
  w.boxes.push_back({{-20, -12, 0}, {25, 14, 7}, true});
  w.boxes.push_back({{-5, 4, 0}, {-3.5, 5.5, 7}});
  w.boxes.push_back({{6, -6, 0}, {7.2, -4.8, 7}});
  w.boxes.push_back({{12, 6, 0}, {15, 9, 2.5}});
  w.boxes.push_back({{-12, -8, 0}, {-9, -5, 1.5}});
  w.boxes.push_back({{2, 8, 0}, {3, 9, 4}});
  w.boxes.push_back({{18, -9, 0}, {19.5, -7.5, 5}});
  return w;
}

}  // namespace brigade::odometry::testing
