#include "brigade/sim/hot_objects.hpp"

#include <algorithm>
#include <cmath>

#include "brigade/core/angles.hpp"

namespace brigade::sim {

Eigen::Vector3d SunSpec::direction() const {
  const double az = azimuth_deg * kPi / 180.0, el = elevation_deg * kPi / 180.0;
  return {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
}

HotObject::HotObject(const HotObjectSpec& spec, double ambient_celsius) : spec_(spec), ambient_celsius_(ambient_celsius) {
  // The face frame of fires.cpp: u horizontal along the face, v = n x u.
  normal_ = spec_.normal.normalized();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  u_ = std::abs(normal_.dot(up)) > 0.9 ? Eigen::Vector3d::UnitX() : up.cross(normal_).normalized();
  u_ = (u_ - u_.dot(normal_) * normal_).normalized();
  v_ = normal_.cross(u_);
}

Eigen::Vector3d HotObject::positionAt(Time t) const {
  if (spec_.kind != "exhaust" || spec_.speed_m_s <= 0) return spec_.position;
  const Eigen::Vector3d path = spec_.path_to - spec_.position;
  const double length = path.norm();
  if (length < 1e-9) return spec_.position;
  const double s = std::fmod(spec_.speed_m_s * std::max(0.0, t.seconds()), 2 * length);
  return spec_.position + (s <= length ? s : 2 * length - s) / length * path;
}

std::optional<HotSpot> HotObject::seenFrom(const Eigen::Vector3d& camera, Time t, const SunSpec& sun) const {
  HotSpot h;
  h.celsius = spec_.celsius;
  if (spec_.kind == "exhaust") {
    h.shape = HotSpot::Shape::Sphere;
    h.centre = positionAt(t);
    h.radius = spec_.radius_m;
    return h;
  }
  h.centre = spec_.position;
  h.normal = normal_;
  h.u_axis = u_;
  h.v_axis = v_;
  h.half_u = spec_.width_m / 2;
  h.half_v = spec_.height_m / 2;
  const Eigen::Vector3d to_camera = camera - h.centre;
  if (to_camera.dot(normal_) <= 0) return std::nullopt;
  if (spec_.kind == "glint" && spec_.curvature_radius_m > 0) {
    const Eigen::Vector3d s = sun.direction();
    if (s.dot(normal_) <= 0) return std::nullopt;  // the sun is behind the face
    // The specular point of a bulge of radius R: where its normal is the half vector; drawn on the
    // face at the tangential displacement R (h - (h.n) n).
    const Eigen::Vector3d half = (s + to_camera.normalized()).normalized();
    const Eigen::Vector3d along = spec_.curvature_radius_m * (half - half.dot(normal_) * normal_);
    if (half.dot(normal_) <= 0 || std::abs(along.dot(u_)) > h.half_u || std::abs(along.dot(v_)) > h.half_v) return std::nullopt;
    HotSpot spot;
    spot.shape = HotSpot::Shape::Sphere;
    spot.centre = spec_.position + along + spec_.radius_m * normal_;
    spot.radius = spec_.radius_m;
    spot.celsius = spec_.celsius;
    return spot;
  }
  if (spec_.kind == "glint") {
    const Eigen::Vector3d s = sun.direction();
    if (s.dot(normal_) <= 0) return std::nullopt;  // the sun is behind the face
    const Eigen::Vector3d mirror = 2 * s.dot(normal_) * normal_ - s;
    const double angle = std::acos(std::clamp(mirror.dot(to_camera.normalized()), -1.0, 1.0));
    const double half = spec_.glint_half_angle_deg * kPi / 180.0;
    if (angle >= half) return std::nullopt;
    const double a = angle / half;
    h.celsius = ambient_celsius_ + (spec_.celsius - ambient_celsius_) * (1 - a * a);
  }
  return h;
}

}  // namespace brigade::sim
