#include "brigade/odometry/features.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <numeric>
#include <unordered_map>

#include "brigade/map/voxel_key.hpp"

namespace brigade::odometry {

std::vector<float> computeCurvature(const OrganizedScan& scan, const FeatureParams& params) {
  const int h = params.curvature_half_window;
  std::vector<float> c(scan.size(), -1.f);
  // A window of 2h+1 consecutive points must cover at most 2h + gap columns of firing time.
  const double max_span = scan.column_step_s > 0 ? (2 * h + params.max_column_gap + 0.5) * scan.column_step_s
                                                 : std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < scan.rings(); ++r) {
    const int b = static_cast<int>(scan.ring_begin[r]), e = static_cast<int>(scan.ring_begin[r + 1]);
    for (int i = b + h; i < e - h; ++i) {
      if (scan.time[i + h] - scan.time[i - h] > max_span) continue;
      Eigen::Vector3f d = -2.f * h * scan.points[i];
      for (int j = 1; j <= h; ++j) d += scan.points[i - j] + scan.points[i + j];
      c[i] = d.squaredNorm();
    }
  }
  return c;
}

namespace {

/// LOAM's unreliable points: on the near side of an occlusion border's far surface and on
/// surfaces nearly parallel to the beam. They are marked picked so they are never features.
void rejectUnreliable(const OrganizedScan& scan, const FeatureParams& params, std::vector<char>& picked) {
  const int h = params.curvature_half_window;
  const double max_step = scan.column_step_s > 0 ? 1.5 * scan.column_step_s : std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < scan.rings(); ++r) {
    const int b = static_cast<int>(scan.ring_begin[r]), e = static_cast<int>(scan.ring_begin[r + 1]);
    for (int i = b + h; i < e - h - 1; ++i) {
      const Eigen::Vector3f& p = scan.points[i];
      const Eigen::Vector3f& q = scan.points[i + 1];
      const bool adjacent = scan.time[i + 1] - scan.time[i] <= max_step;
      const float dp = p.norm(), dq = q.norm();
      if (adjacent && (q - p).squaredNorm() > 0.1f) {
        // Compare at equal depth: a large jump in depth but not in direction is an occlusion.
        if (dp > dq) {
          const float gap = (p - q * (dp / dq)).norm() / dq;
          if (gap < params.occlusion_depth_jump)
            for (int j = i - h; j <= i; ++j) picked[j] = 1;
        } else {
          const float gap = (q - p * (dq / dp)).norm() / dp;
          if (gap < params.occlusion_depth_jump)
            for (int j = i + 1; j <= i + h + 1; ++j) picked[j] = 1;
        }
      }
      const float prev = (p - scan.points[i - 1]).squaredNorm();
      const float next = (q - p).squaredNorm();
      const float lim = static_cast<float>(params.parallel_beam_factor) * dp * dp;
      if (prev > lim && next > lim) picked[i] = 1;
    }
  }
}

/// The points of ring `r` fired within `half` columns of `time` (the ring is in firing order).
template <class Fn>
void forColumnsNear(const OrganizedScan& scan, std::size_t r, float time, double half_s, Fn&& fn) {
  const auto b = scan.time.begin() + scan.ring_begin[r], e = scan.time.begin() + scan.ring_begin[r + 1];
  for (auto it = std::lower_bound(b, e, static_cast<float>(time - half_s)); it != e && *it <= time + half_s; ++it)
    fn(static_cast<std::size_t>(it - scan.time.begin()));
}

/// True when point i and its neighbours on its own and the adjacent rings lie on one plane.
bool onPlanarPatch(const OrganizedScan& scan, std::size_t i, const FeatureParams& params) {
  if (params.edge_planarity <= 0 || scan.column_step_s <= 0) return false;
  const double half = (params.curvature_half_window + 0.5) * scan.column_step_s;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  int n = 0, other_rings = 0;
  const std::size_t r = scan.ring[i];
  for (std::size_t rr = (r > 0 ? r - 1 : 0); rr <= r + 1 && rr < scan.rings(); ++rr) {
    forColumnsNear(scan, rr, scan.time[i], half, [&](std::size_t j) {
      const Eigen::Vector3d p = scan.points[j].cast<double>();
      sum += p;
      outer += p * p.transpose();
      ++n;
      other_rings += rr != r;
    });
  }
  if (other_rings < 3) return false;  // no patch to judge by: keep the candidate
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0) < params.edge_planarity * es.eigenvalues()(1);
}

struct Candidate {
  float curvature;
  int index;
};

/// Calls `visit(index)` on the candidates in `less` order until it returns false, sorting only
/// as far as the walk gets (a partial sort of the first few, the rest only when needed).
template <class Less, class Visit>
void walkInOrder(std::vector<Candidate>& c, const Less& less, Visit&& visit) {
  constexpr std::size_t kFirst = 24;
  const std::size_t head = std::min(kFirst, c.size());
  std::partial_sort(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(head), c.end(), less);
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (k == head) std::sort(c.begin() + static_cast<std::ptrdiff_t>(head), c.end(), less);
    if (!visit(c[k].index)) return;
  }
}

}  // namespace

ScanFeatures extractFeatures(const OrganizedScan& scan, const FeatureParams& params) {
  ScanFeatures out;
  const auto curvature = computeCurvature(scan, params);
  std::vector<char> picked(scan.size(), 0);
  std::vector<signed char> label(scan.size(), 0);  // 2 sharp, 1 less sharp, -1 flat, 0 other
  rejectUnreliable(scan, params, picked);
  const int h = params.curvature_half_window;
  const float gap_sq = static_cast<float>(params.neighbour_gap_sq_m2);
  auto suppress = [&](int i, int b, int e) {
    picked[i] = 1;
    for (int j = 1; j <= h && i + j < e; ++j) {
      if ((scan.points[i + j] - scan.points[i + j - 1]).squaredNorm() > gap_sq) break;
      picked[i + j] = 1;
    }
    for (int j = 1; j <= h && i - j >= b; ++j) {
      if ((scan.points[i - j] - scan.points[i - j + 1]).squaredNorm() > gap_sq) break;
      picked[i - j] = 1;
    }
  };

  FeatureCloud less_flat_all;
  less_flat_all.points.reserve(scan.size());
  less_flat_all.ring.reserve(scan.size());
  less_flat_all.time.reserve(scan.size());
  std::vector<Candidate> edge_candidates, flat_candidates;
  const auto sharpest_first = [](const Candidate& a, const Candidate& b) {
    return a.curvature != b.curvature ? a.curvature > b.curvature : a.index < b.index;
  };
  const auto flattest_first = [](const Candidate& a, const Candidate& b) {
    return a.curvature != b.curvature ? a.curvature < b.curvature : a.index > b.index;
  };
  for (std::size_t r = 0; r < scan.rings(); ++r) {
    const int rb = static_cast<int>(scan.ring_begin[r]), re = static_cast<int>(scan.ring_begin[r + 1]);
    if (re - rb < 2 * h + 2) continue;
    for (int s = 0; s < params.sectors; ++s) {
      const int sb = rb + h + (re - rb - 2 * h) * s / params.sectors;
      const int se = rb + h + (re - rb - 2 * h) * (s + 1) / params.sectors;
      // A-LOAM sorts the sector by curvature and walks it from the sharpest end for edges, from
      // the flattest for planes; both walks stop after a few points. The same walks here: the
      // candidates above the edge threshold in descending order (ties by index), those below it
      // in ascending order (ties by descending index, A-LOAM's reverse walk), each sorted
      // lazily, a few at a time, as the walk goes.
      edge_candidates.clear();
      flat_candidates.clear();
      for (int i = sb; i < se; ++i) {
        if (curvature[i] < 0) continue;
        if (curvature[i] > params.edge_curvature)
          edge_candidates.push_back({curvature[i], i});
        else if (curvature[i] < params.edge_curvature)
          flat_candidates.push_back({curvature[i], i});
      }
      int sharp = 0;
      walkInOrder(edge_candidates, sharpest_first, [&](int i) {
        if (picked[i] || onPlanarPatch(scan, static_cast<std::size_t>(i), params)) return true;
        ++sharp;
        if (sharp > params.less_sharp_per_sector) return false;
        label[i] = sharp <= params.sharp_per_sector ? 2 : 1;
        suppress(i, rb, re);
        return true;
      });
      int flat = 0;
      walkInOrder(flat_candidates, flattest_first, [&](int i) {
        if (flat >= params.flat_per_sector) return false;
        if (picked[i]) return true;
        ++flat;
        label[i] = -1;
        suppress(i, rb, re);
        return flat < params.flat_per_sector;
      });
      for (int i = sb; i < se; ++i) {
        if (label[i] > 0 || curvature[i] < 0) continue;
        less_flat_all.push(scan.points[i], scan.ring[i], scan.time[i]);
      }
    }
  }
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (label[i] == 2) out.sharp.push(scan.points[i], scan.ring[i], scan.time[i]);
    if (label[i] >= 1) out.less_sharp.push(scan.points[i], scan.ring[i], scan.time[i]);
    if (label[i] == -1) out.flat.push(scan.points[i], scan.ring[i], scan.time[i]);
  }
  out.less_flat = voxelDownsample(less_flat_all, params.less_flat_voxel_m);
  return out;
}

FeatureCloud voxelDownsample(const FeatureCloud& cloud, double voxel_m) {
  const float inv = static_cast<float>(1.0 / voxel_m);
  // Open addressing in one flat table (a node-based map allocated once per voxel, and those
  // allocations were a tenth of LOAM's time). Voxels keep the order of their first point.
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // voxelKey uses 63 bits: never this
  std::size_t capacity = 16;
  while (capacity < 2 * cloud.size()) capacity *= 2;
  const int shift = 64 - std::countr_zero(capacity);
  std::vector<std::uint64_t> keys(capacity, kEmpty);
  std::vector<std::uint32_t> slots(capacity);
  std::vector<Eigen::Vector3f> sum;
  std::vector<double> time_sum;
  std::vector<std::uint32_t> count;
  sum.reserve(cloud.size());
  time_sum.reserve(cloud.size());
  count.reserve(cloud.size());
  FeatureCloud out;
  out.ring.reserve(cloud.size());
  const bool timed = cloud.time.size() == cloud.size();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint64_t key = map::voxelKey(cloud.points[i], inv);
    std::size_t h = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
    while (keys[h] != kEmpty && keys[h] != key) h = (h + 1) & (capacity - 1);
    if (keys[h] == kEmpty) {
      keys[h] = key;
      slots[h] = static_cast<std::uint32_t>(sum.size());
      sum.push_back(cloud.points[i]);
      time_sum.push_back(timed ? cloud.time[i] : 0.0);
      count.push_back(1);
      out.ring.push_back(cloud.ring[i]);
    } else {
      const std::uint32_t k = slots[h];
      sum[k] += cloud.points[i];
      time_sum[k] += timed ? cloud.time[i] : 0.0;
      count[k]++;
    }
  }
  out.points.resize(sum.size());
  out.time.resize(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) {
    out.points[k] = sum[k] / static_cast<float>(count[k]);
    out.time[k] = static_cast<float>(time_sum[k] / count[k]);
  }
  return out;
}

std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points, double voxel_m) {
  FeatureCloud c;
  c.points = points;
  c.ring.assign(points.size(), 0);
  c.time.assign(points.size(), 0.f);
  return voxelDownsample(c, voxel_m).points;
}

}  // namespace brigade::odometry
