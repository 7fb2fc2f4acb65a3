#include "brigade/odometry/organized_scan.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace brigade::odometry {

OrganizedScan organizeScan(const msgs::PointCloud& cloud, const FeatureParams& params,
                           double assumed_sweep_s) {
  OrganizedScan out;
  const std::size_t n = cloud.size();
  const bool has_ring = cloud.hasRing() && cloud.ring.size() == n;
  const bool has_time = cloud.hasTime() && cloud.time.size() == n;
  const float min_sq = static_cast<float>(params.min_range_m * params.min_range_m);
  const float max_sq = static_cast<float>(params.max_range_m * params.max_range_m);

  std::uint16_t max_ring = 0;
  std::vector<std::uint32_t> keep;
  keep.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const float r2 = p.squaredNorm();
    if (r2 < min_sq || r2 > max_sq) continue;
    if (has_time && !std::isfinite(cloud.time[i])) continue;
    keep.push_back(i);
    if (has_ring) max_ring = std::max(max_ring, cloud.ring[i]);
  }
  const std::size_t rings = has_ring ? std::size_t{max_ring} + 1 : 1;
  auto phase = [&](std::uint32_t i) -> float {
    if (has_time) return cloud.time[i];
    // Columns sweep clockwise seen from above, starting along +x.
    const auto& p = cloud.points[i];
    double a = -std::atan2(static_cast<double>(p.y()), static_cast<double>(p.x()));
    if (a < 0) a += 2.0 * kPi;
    return static_cast<float>(a / (2.0 * kPi) * assumed_sweep_s);
  };
  std::vector<float> ph(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) ph[k] = phase(keep[k]);
  // A stable sort by (ring, phase), done as a stable bucketing by ring and then a stable sort of
  // each ring by phase, which a LIDAR's own order (column by column) already satisfies: the same
  // order as one stable_sort of the whole cloud, without its cost.
  std::vector<std::uint32_t> ring_start(rings + 1, 0);
  for (std::size_t k = 0; k < keep.size(); ++k) ring_start[(has_ring ? cloud.ring[keep[k]] : 0) + 1u]++;
  for (std::size_t r = 0; r < rings; ++r) ring_start[r + 1] += ring_start[r];
  std::vector<std::uint32_t> order(keep.size());
  {
    std::vector<std::uint32_t> fill(ring_start.begin(), ring_start.end() - 1);
    for (std::uint32_t k = 0; k < keep.size(); ++k) order[fill[has_ring ? cloud.ring[keep[k]] : 0]++] = k;
  }
  const auto by_phase = [&](std::uint32_t a, std::uint32_t b) { return ph[a] < ph[b]; };
  for (std::size_t r = 0; r < rings; ++r) {
    const auto b = order.begin() + ring_start[r], e = order.begin() + ring_start[r + 1];
    if (!std::is_sorted(b, e, by_phase)) std::stable_sort(b, e, by_phase);
  }

  out.points.reserve(order.size());
  out.time.reserve(order.size());
  out.ring.reserve(order.size());
  out.ring_begin.assign(rings + 1, 0);
  for (std::uint32_t k : order) {
    const std::uint32_t i = keep[k];
    const std::uint16_t r = has_ring ? cloud.ring[i] : 0;
    out.points.push_back(cloud.points[i]);
    out.time.push_back(ph[k]);
    out.ring.push_back(r);
    out.ring_begin[r + 1]++;
  }
  for (std::size_t r = 0; r < rings; ++r) out.ring_begin[r + 1] += out.ring_begin[r];

  // The column period: the most common positive step between consecutive points of a ring.
  std::vector<float> steps;
  steps.reserve(out.size());
  for (std::size_t r = 0; r < rings; ++r)
    for (std::uint32_t i = out.ring_begin[r] + 1; i < out.ring_begin[r + 1]; ++i) {
      const float d = out.time[i] - out.time[i - 1];
      if (d > 0) steps.push_back(d);
    }
  if (!steps.empty()) {
    auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 4);  // lower quartile: gaps inflate the median
    std::nth_element(steps.begin(), mid, steps.end());
    out.column_step_s = *mid;
  }
  for (float t : out.time) out.sweep_s = std::max(out.sweep_s, static_cast<double>(t));
  return out;
}

Pose3 interpolateMotion(const Pose3& motion, double s) {
  const Eigen::Quaterniond q(motion.linear());
  Pose3 out = Pose3::Identity();
  out.linear() = Eigen::Quaterniond::Identity().slerp(s, q).toRotationMatrix();
  out.translation() = s * motion.translation();
  return out;
}

void deskewToStart(OrganizedScan& scan, const Pose3& motion, double interval_s) {
  if (interval_s <= 0 || scan.size() == 0) return;
  const MotionCorrection correct(Pose3::Identity(), motion, interval_s, scan.sweep_s);
  for (std::size_t i = 0; i < scan.size(); ++i) scan.points[i] = correct(scan.points[i], scan.time[i]);
}

// Poses at 257 knots over the sweep; a point takes its nearest knot (at 10 Hz and 2 rad/s the
// knot spacing is 0.8 mrad, below the beam divergence).
MotionCorrection::MotionCorrection(const Pose3& applied, const Pose3& wanted, double interval_s, double span_s) {
  const double span = span_s > 0 ? span_s : interval_s;
  scale_ = static_cast<float>(kKnots / span);
  for (int k = 0; k <= kKnots; ++k) {
    const double s = interval_s > 0 ? span * k / kKnots / interval_s : 0.0;
    const Pose3 p = interpolateMotion(wanted, s) * interpolateMotion(applied, s).inverse();
    R_[k] = p.linear().cast<float>();
    t_[k] = p.translation().cast<float>();
  }
}

}  // namespace brigade::odometry
