#include "brigade/sim/water_jet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace brigade::sim {

namespace {

constexpr double kGravity = 9.81;

/// Still-air drop with linear drag: horizontal speed decays as exp(-t/tau), vertical speed relaxes
/// to the terminal -g tau. Closed forms, so aiming and calibration need no integration.
struct StillAirFlight {
  double vx0, vz0, tau;
  double x(double t) const { return vx0 * tau * (1 - std::exp(-t / tau)); }
  double z(double t) const {
    const double terminal = -kGravity * tau;
    return terminal * t + (vz0 - terminal) * tau * (1 - std::exp(-t / tau));
  }
  /// Time at which the drop has travelled `distance` horizontally, NaN if never.
  double timeAt(double distance) const {
    const double reach = vx0 * tau;
    if (vx0 <= 0 || distance >= reach) return std::numeric_limits<double>::quiet_NaN();
    return -tau * std::log(1 - distance / reach);
  }
  /// Horizontal distance at which it comes back to its launch height.
  double range() const {
    double lo = 1e-6, hi = 1.0;
    while (z(hi) > 0 && hi < 1e3) hi *= 2;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (z(mid) > 0 ? lo : hi) = mid;
    }
    return x(0.5 * (lo + hi));
  }
};

}  // namespace

WaterJet::WaterJet(PumpParams params) : params_(std::move(params)) {
  double lo = 0.01, hi = 200.0;
  const double c = std::sqrt(0.5);
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StillAirFlight{mid * c, mid * c, params_.drag_time_s}.range() < params_.range_m ? lo : hi) = mid;
  }
  speed_ = 0.5 * (lo + hi);
}

Pose3 WaterJet::nozzleMountPose() const {
  const Eigen::Vector3d rpy = params_.nozzle_roll_pitch_yaw_deg * kPi / 180.0;
  Pose3 p = Pose3::Identity();
  p.linear() = rotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
  p.translation() = params_.nozzle_offset;
  return p;
}

double WaterJet::heightAt(double elevation_rad, double distance_m) const {
  const StillAirFlight f{speed_ * std::cos(elevation_rad), speed_ * std::sin(elevation_rad), params_.drag_time_s};
  const double t = f.timeAt(distance_m);
  return std::isnan(t) ? t : f.z(t);
}

double WaterJet::aimElevation(double distance_m, double rise_m) const {
  const double step = kPi / 360.0;
  double previous = -kPi / 2 + step;
  for (double e = previous; e < kPi / 2; e += step) {
    const double h = heightAt(e, distance_m);
    if (!std::isnan(h) && h >= rise_m) {
      double lo = previous, hi = e;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double hm = heightAt(mid, distance_m);
        (!std::isnan(hm) && hm >= rise_m ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi);
    }
    previous = e;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void WaterJet::emit(const Pose3& nozzle, const Eigen::Vector3d& carrier_velocity, double ml, CounterRng& rng) {
  const auto n = std::max<long>(1, std::lround(params_.drops_per_second * ml / params_.flow_ml_s));
  const double spread = params_.spread_deg * kPi / 180.0;
  for (long k = 0; k < n; ++k) {
    const double a = rng.normal(0.0, spread), b = rng.normal(0.0, spread);
    const Eigen::Vector3d local(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
    const double speed = speed_ * (1 + params_.speed_jitter * rng.normal());
    drops_.push_back({nozzle.translation(), nozzle.linear() * local * speed + carrier_velocity, ml / static_cast<double>(n), 0.0});
  }
}

double WaterJet::advance(double dt, const Eigen::Vector3d& wind, const RayCaster& caster, std::span<const Fire> fires,
                         std::span<double> ml_per_fire, std::vector<FaceHit>* face_hits) {
  const double tau = params_.drag_time_s;
  const double decay = std::exp(-dt / tau);
  const Eigen::Vector3d terminal = wind + Eigen::Vector3d(0, 0, -kGravity * tau);
  double lost = 0;
  std::size_t kept = 0;
  for (auto& d : drops_) {
    const Eigen::Vector3d p0 = d.position;
    const Eigen::Vector3d p1 = p0 + terminal * dt + (d.velocity - terminal) * tau * (1 - decay);
    d.velocity = terminal + (d.velocity - terminal) * decay;
    d.age_s += dt;
    const Eigen::Vector3d seg = p1 - p0;
    // The first fire opening the segment passes through from the front.
    double best = 2.0;
    std::size_t target = fires.size();
    for (std::size_t i = 0; i < fires.size(); ++i) {
      const Fire& f = fires[i];
      if (!f.takesWater()) continue;
      const double s0 = (p0 - f.position).dot(f.normal), s1 = (p1 - f.position).dot(f.normal);
      if (!(s0 > 0 && s1 <= 0)) continue;
      const double a = s0 / (s0 - s1);
      if (a < best && f.inOpening(f.faceCoordinates(p0 + a * seg))) best = a, target = i;
    }
    const RayHit hit = caster.cast(Ray{p0.cast<float>(), seg.cast<float>(), 0.0f, 1.0f});
    // The opening sits on its wall: water reaching the wall there counts (2 cm of slack).
    const double slack = 0.02 / std::max(seg.norm(), 1e-9);
    if (target < fires.size() && (!hit.hit() || hit.t + slack >= best)) {
      ml_per_fire[target] += d.ml;
      continue;
    }
    if (hit.hit() || d.age_s > 10.0) {
      lost += d.ml;
      if (face_hits && hit.hit()) {
        const Eigen::Vector3d at = p0 + static_cast<double>(hit.t) * seg;
        for (std::size_t i = 0; i < fires.size(); ++i) {
          const Fire& f = fires[i];
          if (std::abs((at - f.position).dot(f.normal)) > 0.05) continue;  // not on this face's plane
          const Eigen::Vector2d uv = f.faceCoordinates(at);
          if (f.onHotFace(uv)) {
            face_hits->push_back({i, uv, d.ml});
            break;
          }
        }
      }
      continue;
    }
    d.position = p1;
    drops_[kept++] = d;
  }
  drops_.resize(kept);
  return lost;
}

}  // namespace brigade::sim
