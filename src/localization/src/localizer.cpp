#include "brigade/localization/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "brigade/core/angles.hpp"
#include "brigade/core/error.hpp"

namespace brigade::localization {
namespace {

bool finite(const Pose4& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.yaw);
}

bool isRobotFrame(const std::string& frame, const std::string& robot_frame) {
  if (frame.empty() || frame == robot_frame) return true;
  const std::string suffix = "/" + robot_frame;
  return frame.size() > suffix.size() && frame.compare(frame.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Particles per task of the weighting: the inner loop runs over this many particles for each
// scan point, so that one point seen from nearby particles reads neighbouring cells.
constexpr std::size_t kChunk = 64;

// Morton code of a point on a 0.4 m lattice (the brick size of a 0.05 m grid), 21 bits per axis.
std::uint64_t mortonKey(const Eigen::Vector3f& v) {
  auto spread = [](std::uint64_t a) {
    a &= 0x1fffff;
    a = (a | a << 32) & 0x1f00000000ffffull;
    a = (a | a << 16) & 0x1f0000ff0000ffull;
    a = (a | a << 8) & 0x100f00f00f00f00full;
    a = (a | a << 4) & 0x10c30c30c30c30c3ull;
    a = (a | a << 2) & 0x1249249249249249ull;
    return a;
  };
  auto cell = [](float c) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c / 0.4f)) + (1 << 20)); };
  return spread(cell(v.x())) | spread(cell(v.y())) << 1 | spread(cell(v.z())) << 2;
}

}  // namespace

PreparedScan prepareScan(const msgs::PointCloud& cloud, double roll, double pitch, const LocalizerParams& p,
                         const std::string& robot_frame) {
  PreparedScan out = prepareScanOrEmpty(cloud, roll, pitch, p, robot_frame);
  if (out.size() == 0) {
    if (cloud.empty()) throw Error("localization: the scan has no point");
    throw Error(fmt::format("localization: no scan point lies between {} m and {} m", p.min_range_m, p.max_range_m));
  }
  return out;
}

PreparedScan prepareScanOrEmpty(const msgs::PointCloud& cloud, double roll, double pitch, const LocalizerParams& p,
                                const std::string& robot_frame) {
  if (!isRobotFrame(cloud.header.frame_id, robot_frame)) {
    throw Error(fmt::format("localization: the scan is in frame '{}', not the robot frame '{}': transform it "
                            "to the robot frame (LIDAR extrinsics applied) first",
                            cloud.header.frame_id, robot_frame));
  }
  if (cloud.empty()) return {};
  if (!std::isfinite(roll) || !std::isfinite(pitch)) throw Error("localization: roll or pitch is not finite");
  const double min2 = p.min_range_m * p.min_range_m, max2 = p.max_range_m * p.max_range_m;
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(cloud.size());
  std::unordered_set<std::uint64_t> voxels;
  const double inv_voxel = p.scan_voxel_m > 0 ? 1.0 / p.scan_voxel_m : 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& q = cloud.points[i];
    if (!q.allFinite()) throw Error(fmt::format("localization: scan point {} is not finite", i));
    const double r2 = q.cast<double>().squaredNorm();
    if (r2 < min2 || r2 > max2) continue;
    if (inv_voxel > 0) {
      // 21 bits per axis: +-100 km at 0.1 m, far beyond any LIDAR's range.
      const auto key = [&](float v) {
        return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv_voxel)) + (1 << 20)) & 0x1fffff;
      };
      if (!voxels.insert(key(q.x()) | (key(q.y()) << 21) | (key(q.z()) << 42)).second) continue;
    }
    kept.push_back(q);
  }
  if (kept.empty()) return {};
  const std::size_t m = std::min<std::size_t>(kept.size(), static_cast<std::size_t>(p.max_scan_points));
  const Eigen::Matrix3f level = rotationFromRollPitchYaw(roll, pitch, 0.0).cast<float>();
  std::vector<std::pair<std::uint64_t, Eigen::Vector3f>> ordered(m);
  for (std::size_t j = 0; j < m; ++j) {
    const Eigen::Vector3f v = level * kept[j * kept.size() / m];
    ordered[j] = {mortonKey(v), v};
  }
  // Spatial (Morton) order: consecutive points then fall in the same grid bricks for every
  // particle of a chunk, so the weighting streams through the grid instead of jumping around.
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  PreparedScan out;
  out.x.resize(m);
  out.y.resize(m);
  out.z.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    out.x[j] = ordered[j].second.x();
    out.y[j] = ordered[j].second.y();
    out.z[j] = ordered[j].second.z();
  }
  return out;
}

Localizer::Localizer(const map::VoxelGrid& map, const map::LikelihoodGrid& grid, LocalizerParams params,
                     RandomStream stream)
    : map_(map), grid_(grid), params_(std::move(params)), stream_(stream) {
  if (map.geometry().cellCount() == 0 || map.count(map::CellState::Occupied) == 0) {
    throw Error("localization: the map is empty (no occupied cell to localize against)");
  }
  if (grid.empty()) throw Error("localization: the likelihood grid is empty");
  if (grid.mapHash() != map::occupancyHash(map)) {
    throw Error("localization: the likelihood grid was built from another map");
  }
  if (params_.sigma_m < 0.5 * map.geometry().resolution || grid.sigma() != params_.sigma_m) {
    throw Error(fmt::format("localization: sigma {} m must be at least half a map cell ({} m) and match the "
                            "likelihood grid's ({} m)",
                            params_.sigma_m, 0.5 * map.geometry().resolution, grid.sigma()));
  }
  const bool mcl3d = params_.baseline == "mcl3d";
  if (mcl3d != (grid.model() == map::LikelihoodModel::Mcl3dSquaredTwice)) {
    throw Error("localization: the mcl3d baseline needs the mcl3d likelihood grid, and this filter the Gaussian one");
  }
  if (params_.particles < 1) throw Error("localization: at least one particle is needed");
}

void Localizer::assertInitialized() const {
  if (!initialized_) throw Error("localization: the filter is not initialised (give a pose or ask for a global start)");
}

void Localizer::setParticles(const std::vector<Pose4>& particles) {
  if (particles.empty()) throw Error("localization: no particle given");
  const std::size_t n = particles.size();
  x_.resize(n), y_.resize(n), z_.resize(n), yaw_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(particles[i])) throw Error(fmt::format("localization: particle {} is not finite", i));
    x_[i] = particles[i].x, y_[i] = particles[i].y, z_[i] = particles[i].z, yaw_[i] = wrapAngle(particles[i].yaw);
  }
  w_.assign(n, 1.0 / static_cast<double>(n));
  score_.assign(n, 0.0);
  initialized_ = true;
  last_surface_.reset();
}

void Localizer::setWeights(const std::vector<double>& weights) {
  assertInitialized();
  if (weights.size() != x_.size()) throw Error("localization: one weight per particle is needed");
  double total = 0;
  for (double w : weights) {
    if (!(w >= 0) || !std::isfinite(w)) throw Error("localization: weights must be finite and >= 0");
    total += w;
  }
  if (!(total > 0)) throw Error("localization: the weights sum to zero");
  for (std::size_t i = 0; i < weights.size(); ++i) w_[i] = weights[i] / total;
}

void Localizer::initialize(const Pose4& pose, const Pose4& sigma) {
  if (!finite(pose) || !finite(sigma)) {
    throw Error(fmt::format("localization: initial pose ({}, {}, {}, {}) or its deviations is not finite", pose.x,
                            pose.y, pose.z, pose.yaw));
  }
  const auto s = stream_.child("initialize").child(draw_++);
  std::vector<Pose4> particles(static_cast<std::size_t>(params_.particles));
  for (std::size_t i = 0; i < particles.size(); ++i) {
    auto rng = s.at(i);
    particles[i] = {rng.normal(pose.x, sigma.x), rng.normal(pose.y, sigma.y), rng.normal(pose.z, sigma.z),
                    rng.normal(pose.yaw, sigma.yaw)};
  }
  if (!particles.empty()) particles[0] = pose;  // the given pose itself is a hypothesis
  setParticles(particles);
  health_ = msgs::LocalizationHealth::Uncertain;
  low_score_updates_ = 0;
  converged_score_ = 0;
}

void Localizer::initializeGlobal(std::optional<Eigen::AlignedBox3d> box, std::optional<double> compass_yaw,
                                 int count) {
  const auto& g = map_.geometry();
  Eigen::AlignedBox3d b(g.origin, g.maxCorner());
  if (box) {
    if (!box->min().allFinite() || !box->max().allFinite() || box->isEmpty()) {
      throw Error("localization: the global search box is empty or not finite");
    }
    b = b.intersection(*box);
    if (b.isEmpty()) throw Error("localization: the global search box does not overlap the map");
  }
  if (compass_yaw && !std::isfinite(*compass_yaw)) throw Error("localization: compass yaw is not finite");
  const bool have_free = map_.count(map::CellState::Free) > 0;
  const auto admissible = [&](const Eigen::Vector3d& p) {
    const auto s = map_.atWorld(p);
    return have_free ? s == map::CellState::Free : s != map::CellState::Occupied;
  };
  const std::size_t n = static_cast<std::size_t>(count > 0 ? count : params_.global_particles);
  const auto s = stream_.child("global").child(draw_++);
  std::vector<Pose4> particles(n);
  constexpr int kTries = 20000;
  for (std::size_t i = 0; i < n; ++i) {
    auto rng = s.at(i);
    bool found = false;
    for (int t = 0; t < kTries && !found; ++t) {
      const Eigen::Vector3d p(rng.uniform(b.min().x(), b.max().x()), rng.uniform(b.min().y(), b.max().y()),
                              rng.uniform(b.min().z(), b.max().z()));
      if (!admissible(p)) continue;
      const double yaw = compass_yaw ? rng.normal(*compass_yaw, params_.compass_sigma_rad) : rng.uniform(-kPi, kPi);
      particles[i] = {p.x(), p.y(), p.z(), yaw};
      found = true;
    }
    if (!found) {
      throw Error(fmt::format("localization: no free space in the global search box [{:.2f} {:.2f} {:.2f}] - "
                              "[{:.2f} {:.2f} {:.2f}]",
                              b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()));
    }
  }
  setParticles(particles);
  health_ = msgs::LocalizationHealth::Uncertain;
  low_score_updates_ = 0;
  converged_score_ = 0;
}

void Localizer::predict(double dx, double dy, double dz, double dyaw, double noise_scale) {
  assertInitialized();
  if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(dz) || !std::isfinite(dyaw)) {
    throw Error("localization: odometry increment is not finite");
  }
  const auto& m = params_.motion;
  const bool mcl3d = params_.baseline == "mcl3d";
  // mcl3d has no fixed-deviation terms: only noise proportional to the increments.
  const double k = noise_scale;
  const double nx = mcl3d ? 0 : k * m.n_x_m, ny = mcl3d ? 0 : k * m.n_y_m, nyaw = mcl3d ? 0 : k * m.n_yaw_rad;
  const double nz = mcl3d ? 0 : (params_.ugv ? params_.ugv_n_z_m : k * m.n_z_m);
  const double sdx = k * std::abs(dx) * m.translation_ratio, sdy = k * std::abs(dy) * m.translation_ratio;
  const double sdz = params_.ugv ? 0.0 : k * std::abs(dz) * m.z_ratio, sdyaw = k * std::abs(dyaw) * m.yaw_ratio;
  const auto s = stream_.child("predict").child(draw_++);
  for (std::size_t i = 0; i < x_.size(); ++i) {
    auto rng = s.at(i);
    const double ddx = dx + sdx * rng.normal(), ddy = dy + sdy * rng.normal();
    const double ddz = dz + sdz * rng.normal(), ddyaw = dyaw + sdyaw * rng.normal();
    const double c = std::cos(yaw_[i]), sn = std::sin(yaw_[i]);
    x_[i] += nx * rng.normal() + ddx * c - ddy * sn;
    y_[i] += ny * rng.normal() + ddx * sn + ddy * c;
    z_[i] += nz * rng.normal() + ddz;
    yaw_[i] = wrapAngle(yaw_[i] + nyaw * rng.normal() + ddyaw);
  }
}

void Localizer::jitter(double scale) {
  assertInitialized();
  const auto& m = params_.motion;
  const double nz = params_.ugv ? params_.ugv_n_z_m : m.n_z_m;
  const auto s = stream_.child("jitter").child(draw_++);
  for (std::size_t i = 0; i < x_.size(); ++i) {
    auto rng = s.at(i);
    x_[i] += scale * m.n_x_m * rng.normal();
    y_[i] += scale * m.n_y_m * rng.normal();
    z_[i] += scale * nz * rng.normal();
    yaw_[i] = wrapAngle(yaw_[i] + scale * m.n_yaw_rad * rng.normal());
  }
}

const std::vector<double>& Localizer::weigh(const PreparedScan& scan) {
  assertInitialized();
  if (scan.size() == 0) throw Error("localization: the prepared scan has no point");
  const std::size_t n = x_.size(), m = scan.size();
  score_.assign(n, 0.0);
  const bool mcl3d = params_.baseline == "mcl3d";
  const double body_check_dz = params_.body_check_height_m;
  const double norm = 1.0 / (static_cast<double>(m) * map::LikelihoodGrid::kScale);
  const float* px = scan.x.data();
  const float* py = scan.y.data();
  const float* pz = scan.z.data();
  auto body = [&](const tbb::blocked_range<std::size_t>& r) {
    float c[kChunk], s[kChunk], tx[kChunk], ty[kChunk], tz[kChunk];
    // Integer sums: exact, so the score does not depend on the summation order at all.
    std::uint32_t sum[kChunk];
    for (std::size_t b = r.begin(); b < r.end(); b += kChunk) {
      const std::size_t k_end = std::min(kChunk, r.end() - b);
      for (std::size_t k = 0; k < k_end; ++k) {
        c[k] = static_cast<float>(std::cos(yaw_[b + k]));
        s[k] = static_cast<float>(std::sin(yaw_[b + k]));
        tx[k] = static_cast<float>(x_[b + k]);
        ty[k] = static_cast<float>(y_[b + k]);
        tz[k] = static_cast<float>(z_[b + k]);
        sum[k] = 0;
      }
      // Lanes past the end are scored too (copies of the last particle) and ignored, so that the
      // kernel always runs full vectors.
      const std::size_t lanes = (k_end + 7) / 8 * 8;
      for (std::size_t k = k_end; k < lanes; ++k) {
        c[k] = c[k_end - 1], s[k] = s[k_end - 1], tx[k] = tx[k_end - 1], ty[k] = ty[k_end - 1], tz[k] = tz[k_end - 1];
        sum[k] = 0;
      }
      grid_.accumulate(px, py, pz, m, c, s, tx, ty, tz, lanes, sum);
      for (std::size_t k = 0; k < k_end; ++k) {
        const std::size_t i = b + k;
        const Eigen::Vector3d at(x_[i], y_[i], z_[i] + body_check_dz);
        // The robot is not inside a wall (ours); amcl3d zeroes particles outside the map.
        const bool impossible = mcl3d ? !map_.geometry().contains(at) : map_.atWorld(at) == map::CellState::Occupied;
        score_[i] = impossible ? 0.0 : sum[k] * norm;
      }
    }
  };
  const tbb::blocked_range<std::size_t> all(0, n, kChunk);
  if (params_.threads == 1) {
    body(all);
  } else if (params_.threads > 1) {
    tbb::task_arena arena(params_.threads);
    arena.execute([&] { tbb::parallel_for(all, body, tbb::simple_partitioner()); });
  } else {
    tbb::parallel_for(all, body, tbb::simple_partitioner());
  }
  best_score_ = n ? *std::max_element(score_.begin(), score_.end()) : 0.0;
  // Until combineWeights runs, the weights are the normalised scores.
  double total = 0;
  for (double v : score_) total += v;
  for (std::size_t i = 0; i < n; ++i) w_[i] = total > 0 ? score_[i] / total : 1.0 / static_cast<double>(n);
  updateHealth();
  return score_;
}

bool Localizer::combineWeights(const std::optional<Eigen::Vector2d>& gps_xy, double gps_sigma_m, double time_s,
                               bool* rejected) {
  assertInitialized();
  if (rejected) *rejected = false;
  const std::size_t n = x_.size();
  // w_ holds the normalised map weights (weigh()).
  if (!gps_xy || params_.baseline == "mcl3d") return false;
  if (!gps_xy->allFinite() || !(gps_sigma_m > 0)) throw Error("localization: GPS fix or its sigma is not finite");
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += w_[i] * Eigen::Vector2d(x_[i], y_[i]);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = Eigen::Vector2d(x_[i], y_[i]) - mean;
    cov += w_[i] * d * d.transpose();
  }
  const Eigen::Vector2d innovation = *gps_xy - mean;
  const auto& gp = params_.gps;
  // The innovation's running mean reveals a slow drift that each single fix hides in its noise.
  double a = 1.0;
  if (!gps_bias_valid_) {
    gps_bias_ = innovation;
    gps_variance_ = gps_sigma_m * gps_sigma_m;
    gps_bias_valid_ = true;
  } else {
    a = 1.0 - std::exp(-std::max(0.0, time_s - gps_bias_time_) / gp.bias_window_s);
    gps_bias_ += a * (innovation - gps_bias_);
    gps_variance_ += a * (gps_sigma_m * gps_sigma_m - gps_variance_);
  }
  gps_bias_time_ = time_s;
  // What the mean innovation of unbiased fixes may reach: the limit plus 3 standard deviations
  // of an exponential mean of white noise (sigma^2 a / (2 - a) per axis, 2 axes).
  const double bias_limit = gp.bias_limit_m + 3.0 * std::sqrt(2.0 * gps_variance_ * a / (2.0 - a));
  if (gp.gating) {
    const Eigen::Matrix2d s = cov + gps_sigma_m * gps_sigma_m * Eigen::Matrix2d::Identity();
    const double d2 = innovation.dot(s.ldlt().solve(innovation));
    // The bias test only while converged: a filter that does not know where it is cannot tell a
    // biased GPS from its own error, and the single-fix gate (with the cloud's spread) suffices.
    const bool biased = health_ == msgs::LocalizationHealth::Converged && gps_bias_.norm() > bias_limit;
    if (d2 > gp.gate_chi2 || biased) {
      if (rejected) *rejected = true;
      return false;
    }
  }
  std::vector<double> wg(n);
  double total = 0;
  const double k = -0.5 / (gps_sigma_m * gps_sigma_m);
  for (std::size_t i = 0; i < n; ++i) {
    wg[i] = std::exp(k * (Eigen::Vector2d(x_[i], y_[i]) - *gps_xy).squaredNorm());
    total += wg[i];
  }
  if (!(total > 0)) return false;  // every particle beyond the Gaussian's reach: nothing to mix
  for (std::size_t i = 0; i < n; ++i) w_[i] = gp.alpha * w_[i] + (1.0 - gp.alpha) * wg[i] / total;
  return true;
}

std::optional<double> Localizer::surfaceBelow(double x, double y, double z) const {
  const auto& g = map_.geometry();
  Eigen::Vector3i c = g.cellOf({x, y, z});
  if (c.x() < 0 || c.y() < 0 || c.x() >= g.size.x() || c.y() >= g.size.y()) return std::nullopt;
  const int lowest = std::max(0, g.cellOf({x, y, z - params_.altimeter_max_range_m}).z());
  for (int k = std::min(c.z(), g.size.z() - 1); k >= lowest; --k) {
    c.z() = k;
    if (!map_.occupied(c)) continue;
    // A face on a cell boundary fills both cells around it (mapped by a LIDAR, or exported by
    // `map truth`): then the surface is between them, one cell below the top.
    const bool two_layers = k > 0 && map_.occupied({c.x(), c.y(), k - 1});
    return g.origin.z() + (two_layers ? k : k + 0.5) * g.resolution;
  }
  return std::nullopt;
}

void Localizer::resample(int count, std::optional<double> altitude_m, std::optional<double> compass_yaw) {
  assertInitialized();
  const std::size_t n = x_.size();
  const std::size_t out = count > 0 ? static_cast<std::size_t>(count) : n;
  const auto s = stream_.child("resample").child(draw_++);
  auto rng = s.at(0);
  // Low-variance (systematic) resampling: one random offset, N evenly spaced pointers.
  const double step = 1.0 / static_cast<double>(out);
  const double r = rng.uniform() * step;
  std::vector<double> nx(out), ny(out), nz(out), nyaw(out), nscore(out);
  double c = w_[0];
  std::size_t i = 0;
  for (std::size_t m = 0; m < out; ++m) {
    const double u = r + step * static_cast<double>(m);
    while (u > c && i + 1 < n) c += w_[++i];
    nx[m] = x_[i], ny[m] = y_[i], nz[m] = z_[i], nyaw[m] = yaw_[i], nscore[m] = score_[i];
  }
  x_ = std::move(nx), y_ = std::move(ny), z_ = std::move(nz), yaw_ = std::move(nyaw), score_ = std::move(nscore);
  w_.assign(out, step);
  if (params_.baseline == "mcl3d") return;  // no extra sensors in the baseline
  if (altitude_m && !params_.ugv) {
    if (!std::isfinite(*altitude_m) || *altitude_m < 0) throw Error("localization: altimeter range is not finite");
    // The altimeter sees whatever is below (ground, slab, roof): z = that surface + the range.
    const auto sa = stream_.child("altimeter").child(draw_++);
    // A fraction keeps the LIDAR's finer z; all follow the altimeter when a converged cloud is
    // far off it (a cloud re-localizing over the map has no one height to compare).
    double fraction = params_.altimeter_redraw_fraction;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t m = 0; m < out; ++m) mean += Eigen::Vector3d(x_[m], y_[m], z_[m]);
    mean /= static_cast<double>(out);
    const double under_sensor = mean.z() - *altitude_m;
    const bool edge = last_surface_ && std::abs(under_sensor - *last_surface_) > params_.altimeter_step_m;
    last_surface_ = under_sensor;
    const bool converged = health_ == msgs::LocalizationHealth::Converged;
    if (fraction < 1.0 && !converged) altimeter_disagreements_ = 0;
    if (edge && converged) fraction = 0.0;
    if (fraction > 0.0 && fraction < 1.0 && converged) {
      const auto surface = surfaceBelow(mean.x(), mean.y(), mean.z() + params_.altimeter_sigma_m);
      const bool off = surface && std::abs(mean.z() - (*surface + *altitude_m)) > params_.altimeter_disagreement_m;
      altimeter_disagreements_ = off ? altimeter_disagreements_ + 1 : 0;
      if (altimeter_disagreements_ >= params_.altimeter_disagreement_updates) fraction = 1.0;
    }
    for (std::size_t m = 0; m < out; ++m) {
      auto ra = sa.at(m);
      if (fraction < 1.0 && !ra.bernoulli(fraction)) continue;
      if (const auto surface = surfaceBelow(x_[m], y_[m], z_[m] + params_.altimeter_sigma_m)) {
        const double z = *surface + *altitude_m;
        if (converged && std::abs(z - z_[m]) > params_.altimeter_gate_m) continue;
        z_[m] = z + params_.altimeter_sigma_m * ra.normal();
      }
    }
  }
  if (compass_yaw) {
    if (!std::isfinite(*compass_yaw)) throw Error("localization: compass yaw is not finite");
    const auto sc = stream_.child("compass").child(draw_++);
    for (std::size_t m = 0; m < out; ++m) {
      auto rc = sc.at(m);
      if (rc.bernoulli(params_.compass_redraw_fraction)) {
        yaw_[m] = wrapAngle(rc.normal(*compass_yaw, params_.compass_sigma_rad));
      }
    }
  }
}

double Localizer::score(const Pose4& pose, const PreparedScan& scan) const {
  if (scan.size() == 0) return 0.0;
  const float c = static_cast<float>(std::cos(pose.yaw)), s = static_cast<float>(std::sin(pose.yaw));
  const float tx = static_cast<float>(pose.x), ty = static_cast<float>(pose.y), tz = static_cast<float>(pose.z);
  std::uint64_t sum = 0;
  for (std::size_t j = 0; j < scan.size(); ++j) {
    sum += grid_.lookup(c * scan.x[j] - s * scan.y[j] + tx, s * scan.x[j] + c * scan.y[j] + ty, scan.z[j] + tz);
  }
  return static_cast<double>(sum) / (static_cast<double>(scan.size()) * map::LikelihoodGrid::kScale);
}

Estimate Localizer::estimate() const {
  assertInitialized();
  Estimate e;
  const std::size_t n = x_.size();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double sc = 0, ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mean += w_[i] * Eigen::Vector3d(x_[i], y_[i], z_[i]);
    sc += w_[i] * std::cos(yaw_[i]);
    ss += w_[i] * std::sin(yaw_[i]);
  }
  const double yaw = (sc == 0 && ss == 0) ? 0.0 : std::atan2(ss, sc);  // circular mean: wraps at +-pi
  Eigen::Matrix<double, 4, 4> cov = Eigen::Matrix<double, 4, 4>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector4d d(x_[i] - mean.x(), y_[i] - mean.y(), z_[i] - mean.z(), angleDifference(yaw_[i], yaw));
    cov += w_[i] * d * d.transpose();
  }
  e.pose = {mean.x(), mean.y(), mean.z(), yaw};
  const int idx[4] = {0, 1, 2, 5};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) e.covariance(idx[a], idx[b]) = cov(a, b);
  e.spread_m = std::sqrt(std::max(0.0, cov(0, 0) + cov(1, 1) + cov(2, 2)));
  e.yaw_spread_rad = std::sqrt(std::max(0.0, cov(3, 3)));
  e.best_score = best_score_;
  e.health = health_;
  return e;
}

msgs::Pose Localizer::poseMessage(Time stamp) const {
  const Estimate e = estimate();
  msgs::Pose m;
  m.header.stamp = stamp;
  m.header.frame_id = "map";
  m.pose = makePose(e.pose.x, e.pose.y, e.pose.z, 0.0, 0.0, e.pose.yaw);
  m.covariance = e.covariance;
  m.health = e.health;
  return m;
}

void Localizer::updateHealth() {
  const bool low = best_score_ < params_.lost_score ||
                   (converged_score_ > 0 && best_score_ < params_.lost_ratio * converged_score_);
  low_score_updates_ = low ? low_score_updates_ + 1 : 0;
  if (low_score_updates_ >= params_.lost_updates) {
    health_ = msgs::LocalizationHealth::Lost;
    converged_score_ = 0;  // what the scans looked like there says nothing about where we are
    return;
  }
  const Estimate e = estimate();
  const bool tight = e.spread_m <= params_.converged_spread_m && e.yaw_spread_rad <= params_.converged_yaw_spread_rad;
  health_ = tight && best_score_ >= params_.uncertain_score ? msgs::LocalizationHealth::Converged
                                                           : msgs::LocalizationHealth::Uncertain;
  if (health_ == msgs::LocalizationHealth::Converged && !low) {
    converged_score_ = converged_score_ > 0 ? 0.9 * converged_score_ + 0.1 * best_score_ : best_score_;
  }
}

StepReport Localizer::step(const StepInput& in) {
  assertInitialized();
  StepReport report;
  if (!in.odom.matrix().allFinite()) throw Error("localization: odometry pose is not finite");
  const bool mcl3d = params_.baseline == "mcl3d";
  if (have_odom_) {
    // The increment in the levelled robot frame of the last update (roll/pitch compensated).
    const double yaw0 = yawOf(last_odom_), yaw1 = yawOf(in.odom);
    const Eigen::Vector3d dp = in.odom.translation() - last_odom_.translation();
    const double c = std::cos(yaw0), s = std::sin(yaw0);
    const double dx = c * dp.x() + s * dp.y(), dy = -s * dp.x() + c * dp.y(), dz = dp.z();
    const double dyaw = angleDifference(yaw1, yaw0);
    const bool moved = std::hypot(dx, dy, dz) >= params_.update_translation_m ||
                       std::abs(dyaw) >= params_.update_rotation_rad;
    // Past the thresholds, as the paper does; a filter that is not converged updates at every
    // scan, so that a hovering robot still re-localizes.
    const bool eager = !mcl3d && health_ != msgs::LocalizationHealth::Converged;
    if (!moved && !eager) return report;
    predict(dx, dy, dz, dyaw, in.odom_reliable ? 1.0 : params_.unreliable_odometry_noise_scale);
  }
  last_odom_ = in.odom;
  have_odom_ = true;
  if (!in.scan) return report;
  const PreparedScan scan = prepareScanOrEmpty(*in.scan, in.roll, in.pitch, params_);
  if (scan.size() == 0) {
    // Nothing in range (the LIDAR on the ground or facing open sky): this step only predicts.
    report.scan_empty = true;
    return report;
  }
  weigh(scan);
  if (health_ == msgs::LocalizationHealth::Lost && params_.relocalize_when_lost && !mcl3d) {
    initializeGlobal(std::nullopt, in.compass_yaw);
    report.relocalized = true;
    weigh(scan);
  }
  const double gps_sigma = in.gps_sigma_m.value_or(params_.gps.sigma_m);
  report.gps_used = combineWeights(in.gps_xy, gps_sigma, in.time_s, &report.gps_rejected);
  report.updated = true;
  // Shrink a global cloud back to the working size by halves, keeping its diversity meanwhile.
  const int target = std::max(params_.particles, static_cast<int>(x_.size() / 2));
  resample(target, in.altitude_m, in.compass_yaw);
  return report;
}

}  // namespace brigade::localization
