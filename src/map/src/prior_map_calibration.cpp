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

GpsFrameFit fitGpsFrame(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to, double floor_m) {
  GpsFrameFit fit;
  const std::size_t n = std::min(from.size(), to.size());
  if (n < 2) return fit;
  // A start a block of faulty fixes cannot capture: of transforms through two pairs a third of
  // the flight apart (deterministic candidates), the one most pairs agree with within 3 m.
  std::vector<char> use(n, 1);
  {
    std::size_t best_count = 0;
    const std::size_t step = std::max<std::size_t>(1, n / 60);
    for (std::size_t i = 0; i < n; i += step) {
      const std::size_t j = (i + n / 3) % n;
      const Eigen::Vector2d df = from[j] - from[i], dt = to[j] - to[i];
      if (df.norm() < 1.0 || dt.norm() < 1.0) continue;
      const Eigen::Rotation2Dd R(std::atan2(dt.y(), dt.x()) - std::atan2(df.y(), df.x()));
      const Eigen::Vector2d t = to[i] - R * from[i];
      std::size_t count = 0;
      for (std::size_t k = 0; k < n; ++k) count += (R * from[k] + t - to[k]).norm() < 3.0;
      if (count > best_count) {
        best_count = count;
        for (std::size_t k = 0; k < n; ++k) use[k] = (R * from[k] + t - to[k]).norm() < 3.0;
      }
    }
  }
  for (int iter = 0; iter < 20; ++iter) {
    Eigen::Vector2d ca = Eigen::Vector2d::Zero(), cb = Eigen::Vector2d::Zero();
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (use[i]) ca += from[i], cb += to[i], ++m;
    if (m < 2) break;
    ca /= static_cast<double>(m);
    cb /= static_cast<double>(m);
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!use[i]) continue;
      const Eigen::Vector2d a = from[i] - ca, b = to[i] - cb;
      sxx += a.dot(b);
      sxy += a.x() * b.y() - a.y() * b.x();
    }
    fit.yaw = std::atan2(sxy, sxx);
    const Eigen::Rotation2Dd R(fit.yaw);
    fit.translation = cb - R * ca;
    std::vector<double> res(n);
    for (std::size_t i = 0; i < n; ++i) res[i] = (R * from[i] + fit.translation - to[i]).norm();
    std::vector<double> used;
    for (std::size_t i = 0; i < n; ++i)
      if (use[i]) used.push_back(res[i]);
    std::nth_element(used.begin(), used.begin() + static_cast<std::ptrdiff_t>(used.size() / 2), used.end());
    const double med = used[used.size() / 2];
    std::vector<double> dev;
    for (double r : used) dev.push_back(std::abs(r - med));
    std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2), dev.end());
    const double gate = std::max(floor_m, med + 3.0 * 1.4826 * dev[dev.size() / 2]);
    bool changed = false;
    double sq = 0;
    fit.inliers = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const char keep = res[i] <= gate;
      changed |= keep != use[i];
      use[i] = keep;
      if (keep) sq += res[i] * res[i], ++fit.inliers;
    }
    fit.outliers = n - fit.inliers;
    fit.rms_m = fit.inliers ? std::sqrt(sq / static_cast<double>(fit.inliers)) : 0;
    if (!changed) break;
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < n; ++i)
    if (use[i]) lo = lo.cwiseMin(to[i]), hi = hi.cwiseMax(to[i]);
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
