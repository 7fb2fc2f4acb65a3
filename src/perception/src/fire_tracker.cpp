#include "brigade/perception/fire_tracker.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <tuple>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace brigade::perception {

Eigen::Vector3d FireTrack::position() const { return information.ldlt().solve(information_vector); }
Eigen::Matrix3d FireTrack::covariance() const {
  // Every measurement of a fire shares the robot's pose error, which averaging does not remove:
  // no axis is reported (or gated) tighter than min_std_m.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(information.inverse());
  const double floor = std::isfinite(best_shared_sigma_m) ? std::max(min_std_m, best_shared_sigma_m) : min_std_m;
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(floor * floor);
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}
double FireTrack::residualChi2() const {
  Eigen::Matrix3d Y = Eigen::Matrix3d::Zero();
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (const auto& m : recent_measurements) Y += m.information, y += m.information * m.position;
  if (recent_measurements.empty()) return 0;
  const Eigen::Vector3d x = Y.ldlt().solve(y);
  double sum = 0;
  for (const auto& m : recent_measurements) sum += (m.position - x).dot(m.information * (m.position - x));
  return sum;
}

double FireTrack::velocityChi2() const {
  if (recent_measurements.empty()) return 0;
  // [x, v], v in m/s since the window's first measurement; the prior: v within about 1000 m/s.
  Eigen::Matrix<double, 6, 6> Y = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> y = Eigen::Matrix<double, 6, 1>::Zero();
  Y.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * 1e-6;
  const Time t0 = recent_measurements.front().stamp;
  for (const auto& m : recent_measurements) {
    Eigen::Matrix<double, 3, 6> H;
    H << Eigen::Matrix3d::Identity(), toSeconds(m.stamp - t0) * Eigen::Matrix3d::Identity();
    Y += H.transpose() * m.information * H;
    y += H.transpose() * (m.information * m.position);
  }
  const Eigen::Matrix<double, 6, 6> cov = Y.inverse();
  const Eigen::Vector3d v = (cov * y).tail<3>();
  return v.dot(cov.bottomRightCorner<3, 3>().ldlt().solve(v));
}

double FireTrack::recentBaseline() const {
  double b = 0;
  for (const auto& m : recent_measurements) b = std::max(b, (m.camera_position - recent_measurements.front().camera_position).norm());
  return b;
}

double FireTrack::recentSeconds() const {
  return recent_measurements.empty() ? 0.0 : toSeconds(recent_measurements.back().stamp - recent_measurements.front().stamp);
}

namespace {

void remember(FireTrack& t, const FireMeasurement& m, const Eigen::Matrix3d& Rinv, Time stamp, double window_s) {
  t.recent_measurements.push_back({stamp, m.position, Rinv, m.camera_position});
  while (toSeconds(stamp - t.recent_measurements.front().stamp) > window_s) t.recent_measurements.pop_front();
}

}  // namespace

double FireTracker::chi2Quantile99(double dof) {
  if (dof <= 0) return 0;
  const double z = 2.326348, a = 2.0 / (9.0 * dof);
  const double c = 1.0 - a + z * std::sqrt(a);
  return dof * c * c * c;
}

FireTracker::FireTracker(FireTrackerParams params, const map::VoxelGrid* prior_map)
    : params_(params), map_(prior_map) {}

bool FireTracker::visiblePast(const Eigen::Vector3d& camera, const Eigen::Vector3d& fire) const {
  if (!map_) return false;
  // The fire's centre and eight points round it, its rim (an arena fire is 0.6 m across) and
  // one and a half cells more: the map closes an opening by a cell along its frame (default seed
  // 8: a window's jamb and lintel cells took the rays 0.15 m inside the real frame). One clear
  // ray to within half a metre of the fire is a way to see it.
  const Eigen::Matrix<double, 3, 2> across = acrossRay((fire - camera).normalized());
  const double rim = 0.3 + 1.5 * map_->geometry().resolution;
  for (int k = -1; k < 8; ++k) {
    const double a = k * std::numbers::pi / 4;
    const Eigen::Vector3d offset = k < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(rim * (std::cos(a) * across.col(0) + std::sin(a) * across.col(1)));
    const Eigen::Vector3d to = fire + offset - camera;
    const double length = to.norm() - 0.5;
    if (length <= 0 || !castRay(*map_, camera, to / to.norm(), length)) return true;
  }
  return false;
}

void FireTracker::update(const std::vector<FireMeasurement>& measurements, Time stamp,
                         const std::function<bool(const Eigen::Vector3d&)>& in_view) {
  // Every (track, measurement) pair inside the gate, nearest first; then greedy assignment, one
  // measurement per track and one track per measurement. Ties break on the indices, so the
  // result does not depend on anything but the inputs.
  struct Pair {
    double d2;
    std::size_t track, meas;
  };
  std::vector<Pair> pairs;
  std::vector<bool> usable(measurements.size());
  for (std::size_t j = 0; j < measurements.size(); ++j) {
    const bool too_small = measurements[j].source != RangeSource::None && measurements[j].area_m2 < params_.min_area_m2;
    usable[j] = !too_small && measurements[j].peak_celsius >= params_.min_temperature_celsius &&
                measurements[j].position.allFinite() && measurements[j].covariance.allFinite();
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Eigen::Vector3d x = tracks_[i].position();
    const Eigen::Matrix3d P = tracks_[i].covariance();
    for (std::size_t j = 0; j < measurements.size(); ++j) {
      if (!usable[j]) continue;
      const Eigen::Vector3d e = measurements[j].position - x;
      const double d2 = e.dot((P + measurements[j].covariance).ldlt().solve(e));
      // The distance cap only means something for a measurement with a range: one without lies
      // at an arbitrary point of its ray, and only the Mahalanobis gate can judge it.
      const bool ranged = measurements[j].source != RangeSource::None;
      if (d2 <= params_.gate_chi2 && (!ranged || e.norm() <= params_.max_gate_m)) pairs.push_back({d2, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::tie(a.d2, a.track, a.meas) < std::tie(b.d2, b.track, b.meas);
  });
  // A blob whose ranged point lies in front of a confirmed fire, on the ray to it, where the prior
  // map leaves a way to the fire (an opening), is that fire seen past the opening's edge (a
  // window's jamb: the LIDAR and the map range the frame, and the centroid, clipped by the corner,
  // stays on it as the viewer moves, so it passes every still-fire test). It counts as a sighting
  // of the fire, its range is not fused, and it neither feeds a tentative track nor starts one.
  // Behind a solid wall the far fire cannot show: the blob is a fire of its own.
  std::vector<int> seen_past_occluder(measurements.size(), -1);
  for (std::size_t j = 0; j < measurements.size(); ++j) {
    const auto& m = measurements[j];
    if (!usable[j] || m.source == RangeSource::None) continue;
    const Eigen::Vector3d ray = m.position - m.camera_position;
    const double r = ray.norm();
    if (!(r > 1e-6)) continue;
    const Eigen::Matrix<double, 3, 2> across = acrossRay(ray / r);
    double best = params_.bearing_gate_chi2;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      const auto& tr = tracks_[i];
      if (!tr.confirmed) continue;
      const Eigen::Vector3d x = tr.position();
      const double R = (x - m.camera_position).norm();
      if (R < r + params_.occluder_min_gap_m || !visiblePast(m.camera_position, x)) continue;
      // The measurement's bearing error, carried out to the fire's range, against the fire's own.
      const double s = R / r;
      const Eigen::Matrix2d S = across.transpose() * (s * s * m.covariance + tr.covariance()) * across;
      const Eigen::Vector2d e = across.transpose() * (x - m.camera_position);
      const double d2 = e.dot(S.ldlt().solve(e));
      if (d2 <= best) {
        best = d2;
        seen_past_occluder[j] = static_cast<int>(i);
      }
    }
  }
  std::vector<int> track_meas(tracks_.size(), -1);
  std::vector<bool> taken(measurements.size(), false);
  for (const auto& p : pairs) {
    if (track_meas[p.track] >= 0 || taken[p.meas]) continue;
    if (seen_past_occluder[p.meas] >= 0 && !tracks_[p.track].confirmed) continue;
    track_meas[p.track] = static_cast<int>(p.meas);
    taken[p.meas] = true;
    auto& tr = tracks_[p.track];
    const auto& m = measurements[p.meas];
    const Eigen::Matrix3d Rinv = m.covariance.inverse();
    tr.information += Rinv;
    tr.information_vector += Rinv * m.position;
    remember(tr, m, Rinv, stamp, params_.consistency_window_s);
    tr.best_shared_sigma_m = std::min(tr.best_shared_sigma_m, m.shared_sigma_m);
  }
  for (std::size_t j = 0; j < measurements.size(); ++j) {
    if (taken[j] || seen_past_occluder[j] < 0) continue;
    taken[j] = true;  // a sighting only; a fire already measured this frame takes nothing more
    if (auto& slot = track_meas[static_cast<std::size_t>(seen_past_occluder[j])]; slot < 0) slot = static_cast<int>(j);
  }
  // Age every track that was in view: shift its recent-frames history, count misses.
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    auto& tr = tracks_[i];
    const bool hit = track_meas[i] >= 0;
    if (!hit && in_view && !in_view(tr.position())) continue;
    tr.recent = (tr.recent << 1) | (hit ? 1u : 0u);
    if (hit) {
      const auto& m = measurements[static_cast<std::size_t>(track_meas[i])];
      ++tr.observations;
      tr.misses = 0;
      tr.peak_celsius = std::max(tr.peak_celsius, m.peak_celsius);
      tr.last_camera_position = m.camera_position;
      tr.last_seen = stamp;
    } else {
      ++tr.misses;
    }
    const std::uint32_t window_mask =
        params_.confirm_window >= 32 ? ~0u : ((1u << params_.confirm_window) - 1u);
    if (!tr.confirmed && std::popcount(tr.recent & window_mask) >= params_.confirm_frames &&
        static_cast<int>(tr.recent_measurements.size()) >= params_.confirm_frames &&
        tr.recentBaseline() >= params_.min_baseline_m && tr.recentSeconds() >= params_.min_track_seconds - 1e-9 &&
        tr.residualChi2() <= chi2Quantile99(3.0 * (static_cast<double>(tr.recent_measurements.size()) - 1)) &&
        tr.velocityChi2() <= chi2Quantile99(3.0)) {
      tr.confirmed = true;
    }
  }
  // Tentative tracks that stopped being seen go; confirmed fires stay (they do not move).
  std::erase_if(tracks_, [&](const FireTrack& t) { return !t.confirmed && t.misses >= params_.drop_after_misses; });
  for (std::size_t j = 0; j < measurements.size(); ++j) {
    if (!usable[j] || taken[j]) continue;
    const auto& m = measurements[j];
    FireTrack tr;
    tr.id = next_id_++;
    tr.information = m.covariance.inverse();
    tr.information_vector = tr.information * m.position;
    tr.min_std_m = params_.min_position_std_m;
    tr.best_shared_sigma_m = m.shared_sigma_m;
    remember(tr, m, tr.information, stamp, params_.consistency_window_s);
    tr.observations = 1;
    tr.recent = 1;
    tr.peak_celsius = m.peak_celsius;
    tr.last_camera_position = m.camera_position;
    tr.last_seen = stamp;
    tr.confirmed = params_.confirm_frames <= 1 && params_.min_baseline_m <= 0 && params_.min_track_seconds <= 0;
    tracks_.push_back(tr);
  }
}

namespace {
constexpr double kMaxProbeStepM = 1.5;  ///< how far towards the camera kindAt looks for free space
}  // namespace

msgs::FireKind FireTracker::kindAt(const Eigen::Vector3d& p, const Eigen::Vector3d& seen_from) const {
  const double height = p.z() - params_.ground_z;
  if (!map_ || map_->geometry().cellCount() == 0) {
    return height < params_.ground_fire_max_height_m ? msgs::FireKind::Outdoor : msgs::FireKind::Unknown;
  }
  // Step off the surface towards where it was seen from: that space is free (the camera saw
  // through it), so rays from there are not stuck in the fire's own wall, or in the ground: seen
  // at a shallow angle, two cells towards the camera left a ground fire inside the ground's
  // cells, whose rays all hit at once (trial2's outdoor fire was taken for an indoor one).
  const double res = map_->geometry().resolution;
  Eigen::Vector3d towards = seen_from - p;
  const double dist = towards.norm();
  Eigen::Vector3d q = p;
  if (dist > 1e-6) {
    const Eigen::Vector3d unit = towards / dist;
    double step = std::min(dist, 2.0 * res);
    q = p + unit * step;
    for (; step < std::min(dist, kMaxProbeStepM) && map_->atWorld(q) == map::CellState::Occupied; step += 0.5 * res)
      q = p + unit * step;
  }
  // Indoors: a ceiling above and walls on most sides, seen from free space. A probe that found
  // none (a plate seen along its wall, 80 degrees off its normal) sits in the wall's own cells,
  // where every ray hits: default.yaml seed 4's east-facade fire was taken for an indoor one and
  // offered to the UGV.
  const bool probe_free = map_->atWorld(q) != map::CellState::Occupied;
  if (probe_free && castRay(*map_, q, Eigen::Vector3d::UnitZ(), params_.roof_search_m)) {
    int walls = 0;
    for (int k = 0; k < 8; ++k) {
      const double a = k * std::numbers::pi / 4;
      if (castRay(*map_, q, Eigen::Vector3d(std::cos(a), std::sin(a), 0), params_.roof_search_m)) ++walls;
    }
    if (walls >= 6) return msgs::FireKind::Indoor;
  }
  if (height < params_.ground_fire_max_height_m) return msgs::FireKind::Outdoor;
  // A facade: an occupied voxel close by (searched in a cube around the fire).
  const auto& g = map_->geometry();
  const int r = static_cast<int>(std::ceil(params_.facade_max_distance_m / res));
  const Eigen::Vector3i c = g.cellOf(p);
  for (int dz = -r; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
        if (!g.contains(n) || !map_->occupied(n)) continue;
        if ((g.centerOf(n) - p).norm() <= params_.facade_max_distance_m) return msgs::FireKind::Facade;
      }
  return msgs::FireKind::Unknown;
}

double FireTracker::confidence(const FireTrack& t) {
  // Saturates after a handful of observations; a track known only to within metres (a single
  // viewpoint without range) scores low whatever its count.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(t.covariance());
  const double sigma = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
  const double count = 1.0 - std::exp(-static_cast<double>(t.observations) / 4.0);
  return count / (1.0 + sigma / 0.5);
}

std::vector<msgs::FireDetection> FireTracker::detections(const std::string& robot) const {
  std::vector<msgs::FireDetection> out;
  for (const auto& t : tracks_) {
    if (!t.confirmed) continue;
    msgs::FireDetection d;
    d.header.stamp = t.last_seen;
    d.header.frame_id = "map";
    d.robot = robot;
    d.fire_id = t.id;
    d.position = t.position();
    d.covariance = t.covariance();
    d.kind = kindAt(d.position, t.last_camera_position);
    d.peak_celsius = t.peak_celsius;
    d.observations = t.observations;
    d.confidence = confidence(t);
    out.push_back(d);
  }
  return out;
}

}  // namespace brigade::perception
