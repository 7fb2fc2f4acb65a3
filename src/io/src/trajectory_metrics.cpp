#include "brigade/io/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>
#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade::io {
namespace {

using Matrix4 = Eigen::Matrix4d;

// evo's se3_inverse: the transpose stands in for the inverse of the rotation block, exactly, even
// when a file's rotation is not perfectly orthonormal.
Matrix4 se3Inverse(const Matrix4& p) {
  Matrix4 inv = Matrix4::Identity();
  inv.topLeftCorner<3, 3>() = p.topLeftCorner<3, 3>().transpose();
  inv.topRightCorner<3, 1>() = -inv.topLeftCorner<3, 3>() * p.topRightCorner<3, 1>();
  return inv;
}

Matrix4 relative(const Matrix4& a, const Matrix4& b) { return se3Inverse(a) * b; }

std::vector<std::pair<std::size_t, std::size_t>> pairsByPath(const Trajectory& t, double delta) {
  // evo's filter_pairs_by_path, consecutive pairs: an index is taken each time the accumulated
  // path reaches delta, and the path restarts from there.
  std::vector<std::size_t> ids;
  double path = 0;
  Eigen::Vector3d previous = t.poses.front().translation();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector3d current = t.poses[i].translation();
    path += (current - previous).norm();
    previous = current;
    if (path >= delta) {
      ids.push_back(i);
      path = 0;
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

Trajectory subset(const Trajectory& t, const std::vector<std::size_t>& ids) {
  Trajectory out;
  for (auto i : ids) {
    if (t.hasStamps()) out.stamps.push_back(t.stamps[i]);
    out.poses.push_back(t.poses[i]);
  }
  return out;
}

}  // namespace

ErrorStatistics errorStatistics(std::vector<double> e) {
  ErrorStatistics s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum = 0, sq = 0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  for (double v : e) {
    sum += v;
    sq += v * v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  const double n = static_cast<double>(e.size());
  s.mean = sum / n;
  s.sse = sq;
  s.rmse = std::sqrt(sq / n);
  double var = 0;
  for (double v : e) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);
  const std::size_t mid = e.size() / 2;
  std::nth_element(e.begin(), e.begin() + mid, e.end());
  const double upper = e[mid];
  if (e.size() % 2 == 1) {
    s.median = upper;
  } else {
    const double lower = *std::max_element(e.begin(), e.begin() + mid);
    s.median = (lower + upper) / 2;
  }
  return s;
}

Alignment umeyamaAlignment(const std::vector<Eigen::Vector3d>& from,
                           const std::vector<Eigen::Vector3d>& to, bool with_scale) {
  if (from.size() != to.size()) {
    throw Error(fmt::format("alignment needs as many points on both sides ({} vs {})", from.size(), to.size()));
  }
  if (from.size() < 2) throw Error("alignment needs at least two poses");
  const double n = static_cast<double>(from.size());
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_y = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mean_x += from[i];
    mean_y += to[i];
  }
  mean_x /= n;
  mean_y /= n;
  double sigma_x = 0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d dx = from[i] - mean_x;
    sigma_x += dx.squaredNorm();
    cov += (to[i] - mean_y) * dx.transpose();
  }
  sigma_x /= n;
  cov /= n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < 3; ++i) rank += d[i] > std::numeric_limits<double>::epsilon() ? 1 : 0;
  if (rank < 2) throw Error("degenerate trajectory: Umeyama alignment is not possible (the positions lie on a line or a point)");
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2, 2) = -1;
  Alignment a;
  a.rotation = svd.matrixU() * s * svd.matrixV().transpose();
  a.scale = with_scale ? (d.asDiagonal() * s).trace() / sigma_x : 1.0;
  a.translation = mean_y - a.scale * a.rotation * mean_x;
  return a;
}

std::pair<Trajectory, Trajectory> associateByTime(const Trajectory& ref, const Trajectory& est,
                                                  double max_diff, double est_offset) {
  if (!ref.hasStamps() || !est.hasStamps()) {
    throw Error("timestamp association needs stamped trajectories (TUM format)");
  }
  // evo iterates over the shorter trajectory and searches the longer one (the first one when the
  // lengths are equal).
  const bool est_longer = est.size() > ref.size();
  const Trajectory& shorter = est_longer ? ref : est;
  const Trajectory& longer = est_longer ? est : ref;
  const double offset = est_longer ? est_offset : -est_offset;
  std::vector<std::size_t> ids_short, ids_long;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const double t = shorter.stamps[i];
    // Stamps are sorted: the nearest is next to the insertion point.
    const auto it = std::lower_bound(longer.stamps.begin(), longer.stamps.end(), t - offset);
    std::size_t best = static_cast<std::size_t>(it - longer.stamps.begin());
    double best_diff = std::numeric_limits<double>::infinity();
    for (std::size_t c : {best == 0 ? 0 : best - 1, best}) {
      if (c >= longer.size()) continue;
      const double diff = std::abs(longer.stamps[c] + offset - t);
      if (diff < best_diff) {  // strict: the earlier index wins ties, as numpy's argmin
        best_diff = diff;
        best = c;
      }
    }
    // Equal stamps earlier in the longer list win too (argmin returns the first minimum).
    while (best > 0 && std::abs(longer.stamps[best - 1] + offset - t) == best_diff) --best;
    if (best_diff <= max_diff) {
      ids_short.push_back(i);
      ids_long.push_back(best);
    }
  }
  if (ids_short.empty()) {
    throw Error(fmt::format("found no matching timestamps between the reference and the estimate with max. time diff {} s and offset {} s", max_diff, est_offset));
  }
  Trajectory a = subset(shorter, ids_short), b = subset(longer, ids_long);
  return est_longer ? std::pair{std::move(a), std::move(b)} : std::pair{std::move(b), std::move(a)};
}

ApeResult absolutePoseError(const Trajectory& ref, const Trajectory& est, AlignMode align) {
  if (ref.size() != est.size()) {
    throw Error(fmt::format("APE needs trajectories of equal length (reference {}, estimate {}); use TUM files to associate by time", ref.size(), est.size()));
  }
  std::vector<Eigen::Vector3d> x, y;
  for (std::size_t i = 0; i < est.size(); ++i) {
    x.push_back(est.poses[i].translation());
    y.push_back(ref.poses[i].translation());
  }
  ApeResult r;
  if (align != AlignMode::None) r.alignment = umeyamaAlignment(x, y, align == AlignMode::Sim3);
  r.errors.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d aligned = r.alignment.rotation * (r.alignment.scale * x[i]) + r.alignment.translation;
    r.errors.push_back((aligned - y[i]).norm());
  }
  r.stats = errorStatistics(r.errors);
  return r;
}

RpeResult relativePoseError(const Trajectory& ref, const Trajectory& est, double delta_m,
                            bool pairs_from_reference) {
  if (ref.size() != est.size()) {
    throw Error(fmt::format("RPE needs trajectories of equal length (reference {}, estimate {})", ref.size(), est.size()));
  }
  if (!(delta_m > 0)) throw Error(fmt::format("RPE delta must be positive, got {}", delta_m));
  if (ref.size() == 0) throw Error("RPE needs non-empty trajectories");
  RpeResult r;
  r.pairs = pairsByPath(pairs_from_reference ? ref : est, delta_m);
  if (r.pairs.empty()) {
    throw Error(fmt::format("no pose pairs {} m of path apart: the trajectory is shorter than that", delta_m));
  }
  for (const auto& [i, j] : r.pairs) {
    const Matrix4 ref_rel = relative(ref.poses[i].matrix(), ref.poses[j].matrix());
    const Matrix4 est_rel = relative(est.poses[i].matrix(), est.poses[j].matrix());
    const Matrix4 e = relative(ref_rel, est_rel);
    r.errors.push_back(e.topRightCorner<3, 1>().norm());
  }
  r.stats = errorStatistics(r.errors);
  return r;
}

}  // namespace brigade::io
