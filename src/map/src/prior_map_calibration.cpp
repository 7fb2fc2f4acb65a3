#include "brigade/map/prior_map_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "brigade/io/files.hpp"

namespace brigade::map {

Eigen::Vector2d PriorMapCalibration::gpsToMap(const Eigen::Vector2d& enu_xy) const {
  const double c = std::cos(gps_to_map_yaw_rad), s = std::sin(gps_to_map_yaw_rad);
  return Eigen::Vector2d(c * enu_xy.x() - s * enu_xy.y(), s * enu_xy.x() + c * enu_xy.y()) + gps_to_map_xy;
}

void PriorMapCalibration::visit(ParamVisitor& v) {
  std::vector<double> xy{gps_to_map_xy.x(), gps_to_map_xy.y()};
  v.values("gps_to_map_xy", xy, "translation of the GPS ENU frame in the map frame [m]", {}, 2);
  gps_to_map_xy = Eigen::Vector2d(xy[0], xy[1]);
  v.value("gps_to_map_yaw_rad", gps_to_map_yaw_rad, "rotation of the GPS ENU frame in the map frame [rad]",
          {.min = -std::numbers::pi, .max = std::numbers::pi});
  v.value("gps_sigma_m", gps_sigma_m, "GPS horizontal standard deviation against the map [m]", positive<double>());
  v.value("compass_offset_rad", compass_offset_rad, "map yaw minus compass yaw [rad]",
          {.min = -std::numbers::pi, .max = std::numbers::pi});
  v.value("compass_sigma_rad", compass_sigma_rad, "compass residual standard deviation [rad]", positive<double>());
  v.choice("source", source, "where these numbers come from", {"estimated", "truth"});
}

namespace {

/// The mean of `r` over a window of `w` samples centred on each (clipped at the ends).
std::vector<Eigen::Vector2d> movingMean(const std::vector<Eigen::Vector2d>& r, std::size_t w) {
  const std::size_t n = r.size();
  std::vector<Eigen::Vector2d> prefix(n + 1, Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + r[i];
  std::vector<Eigen::Vector2d> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= w / 2 ? i - w / 2 : 0, hi = std::min(n, i + w / 2 + 1);
    out[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

struct Rigid2 {
  Eigen::Rotation2Dd R{0.0};
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
};

/// Least squares over the pairs in `use` (Procrustes in 2D).
Rigid2 fitRigid(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to, const std::vector<char>& use) {
  Eigen::Vector2d ca = Eigen::Vector2d::Zero(), cb = Eigen::Vector2d::Zero();
  std::size_t m = 0;
  for (std::size_t i = 0; i < use.size(); ++i)
    if (use[i]) ca += from[i], cb += to[i], ++m;
  Rigid2 out;
  if (m < 2) return out;
  ca /= static_cast<double>(m);
  cb /= static_cast<double>(m);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < use.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Vector2d a = from[i] - ca, b = to[i] - cb;
    sxx += a.dot(b);
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  out.R = Eigen::Rotation2Dd(std::atan2(sxy, sxx));
  out.t = cb - out.R * ca;
  return out;
}

}  // namespace

GpsFrameFit fitGpsFrame(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to, double floor_m) {
  GpsFrameFit fit;
  const std::size_t n = std::min(from.size(), to.size());
  if (n < 2) return fit;
  // Faults are slow (a drift) or sudden and lasting (a jump); noise is neither. So fixes are
  // judged by their residual averaged over a window of neighbours in time, where noise averages
  // out and a fault does not.
  const std::size_t w = std::clamp<std::size_t>(n / 40, 1, 50);
  auto smoothedResiduals = [&](const Rigid2& T) {
    std::vector<Eigen::Vector2d> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = T.R * from[i] + T.t - to[i];
    return movingMean(r, w);
  };
  // A start a block of faulty fixes cannot capture: of transforms through two windows' means a
  // third of the flight apart (deterministic candidates), the one under which most fixes'
  // smoothed residuals stay within 1 m.
  std::vector<char> use(n, 1);
  {
    const auto mf = movingMean(from, w), mt = movingMean(to, w);
    std::size_t best_count = 0;
    const std::size_t step = std::max<std::size_t>(1, n / 60);
    for (std::size_t i = 0; i < n; i += step) {
      const std::size_t j = (i + n / 3) % n;
      const Eigen::Vector2d df = mf[j] - mf[i], dt = mt[j] - mt[i];
      if (df.norm() < 1.0 || dt.norm() < 1.0) continue;
      Rigid2 T;
      T.R = Eigen::Rotation2Dd(std::atan2(dt.y(), dt.x()) - std::atan2(df.y(), df.x()));
      T.t = mt[i] - T.R * mf[i];
      const auto sr = smoothedResiduals(T);
      std::size_t count = 0;
      for (const auto& v : sr) count += v.norm() < 1.0;
      if (count > best_count) {
        best_count = count;
        for (std::size_t k = 0; k < n; ++k) use[k] = sr[k].norm() < 1.0;
      }
    }
    if (best_count < 2) std::fill(use.begin(), use.end(), 1);
  }
  Rigid2 T;
  for (int iter = 0; iter < 20; ++iter) {
    T = fitRigid(from, to, use);
    const auto sr = smoothedResiduals(T);
    std::vector<double> used;
    for (std::size_t i = 0; i < n; ++i)
      if (use[i]) used.push_back(sr[i].norm());
    if (used.empty()) break;
    std::nth_element(used.begin(), used.begin() + static_cast<std::ptrdiff_t>(used.size() / 2), used.end());
    const double med = used[used.size() / 2];
    std::vector<double> dev;
    for (double r : used) dev.push_back(std::abs(r - med));
    std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2), dev.end());
    const double gate = std::max(floor_m, med + 3.0 * 1.4826 * dev[dev.size() / 2]);
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      const char keep = sr[i].norm() <= gate;
      changed |= keep != use[i];
      use[i] = keep;
    }
    if (!changed) break;
  }
  fit.yaw = T.R.angle();
  fit.translation = T.t;
  double sq = 0;
  fit.inliers = 0;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    sq += (T.R * from[i] + T.t - to[i]).squaredNorm();
    ++fit.inliers;
    lo = lo.cwiseMin(to[i]);
    hi = hi.cwiseMax(to[i]);
  }
  fit.outliers = n - fit.inliers;
  fit.rms_m = fit.inliers ? std::sqrt(sq / static_cast<double>(fit.inliers)) : 0;
  fit.span_m = fit.inliers ? (hi - lo).norm() : 0.0;
  return fit;
}

PriorMapCalibration loadPriorMapCalibration(const std::filesystem::path& file) {
  return loadParams<PriorMapCalibration>(file);
}

void savePriorMapCalibration(const std::filesystem::path& file, const PriorMapCalibration& c) {
  PriorMapCalibration copy = c;
  YamlParamWriter writer;
  copy.visit(writer);
  std::string text = "# Brigade prior-map calibration (brigade map build / map truth)\n" + writer.str();
  if (text.back() != '\n') text += '\n';
  io::writeFileAtomically(file, text);
}

}  // namespace brigade::map
