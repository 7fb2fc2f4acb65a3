#include "brigade/robot/jet_model.hpp"

#include <cmath>

namespace brigade::robot {

namespace {
constexpr double kGravity = 9.81;
constexpr double kDeg = kPi / 180.0;
}  // namespace

perception::CameraModel ThermalCameraConfig::model() const {
  const double f = 0.5 * width / std::tan(0.5 * hfov_deg * kDeg);
  return perception::CameraModel{{f, f, 0.5 * width, 0.5 * height}, width, height};
}

Eigen::Matrix3d ThermalCameraConfig::cameraFromOptical() {
  Eigen::Matrix3d m;
  m << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return m;
}

Pose3 ThermalCameraConfig::bodyFromOptical(const PanTiltConfig& unit, double pan, double tilt) const {
  Pose3 p = extrinsics.pose();
  if (mount == "pan_tilt") p = unit.headPose(pan, tilt) * p;
  p.linear() = p.linear() * cameraFromOptical();
  return p;
}

void ThermalCameraConfig::visit(ParamVisitor& v) {
  v.value("name", name, "camera name (topic <robot>/thermal/<name>/image)");
  v.choice("mount", mount, "what the behaviours call it", {"front", "nadir", "pan_tilt"});
  v.value("width", width, "image width [px]", {.min = 8, .max = 4096});
  v.value("height", height, "image height [px]", {.min = 8, .max = 4096});
  v.value("hfov_deg", hfov_deg, "horizontal field of view [deg]", {.min = 1.0, .max = 170.0});
  v.group("extrinsics", extrinsics, "body (or pan & tilt head) to camera; camera x looks forward, pitch > 0 down");
  v.group("calibration", calibration, "fire against background temperatures");
  // One camera, one size: the calibration is this camera's.
  calibration.camera = name;
  calibration.width = width;
  calibration.height = height;
}

Pose3 PanTiltConfig::headPose(double pan, double tilt) const {
  Pose3 p = Pose3::Identity();
  p.translation() = offset;
  p.linear() = (Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY())).toRotationMatrix();
  return p;
}

void PanTiltConfig::visit(ParamVisitor& v) {
  v.value("present", present, "the robot has a pan & tilt unit");
  v.value("offset", offset, "the unit's head on the body [m]");
  v.value("tilt_min_deg", tilt_min_deg, "tilt limit, up [deg]", {.min = -90.0, .max = 0.0});
  v.value("tilt_max_deg", tilt_max_deg, "tilt limit, down [deg]", {.min = 0.0, .max = 90.0});
}

std::optional<double> JetModel::heightAt(double elevation_rad, double horizontal_m) const {
  const double tau = drag_time_s;
  const double vh = exit_speed_m_s * std::cos(elevation_rad);
  const double vz = exit_speed_m_s * std::sin(elevation_rad);
  if (vh <= 0 || horizontal_m >= vh * tau) return std::nullopt;  // drag stops it before
  const double fraction = horizontal_m / (vh * tau);            // 1 - e^(-t/tau)
  const double t = -tau * std::log1p(-fraction);
  return tau * (vz + kGravity * tau) * fraction - kGravity * tau * t;
}

std::optional<Eigen::Vector3d> JetModel::flightTo(const Eigen::Vector3d& launch, const Eigen::Vector3d& wind, double ahead_m) const {
  const double tau = drag_time_s;
  const Eigen::Vector3d relaxed = wind + Eigen::Vector3d(0, 0, -kGravity * tau);  // the drop's terminal velocity
  auto at = [&](double t) -> Eigen::Vector3d { return relaxed * t + (launch - relaxed) * tau * -std::expm1(-t / tau); };
  // x(t) rises while its speed, relaxed.x + (launch.x - relaxed.x) e^(-t/tau), is positive:
  // for ever with no headwind, else until t_max; a drop that falls for 10 s is lost anyway.
  double t_max = 10.0;
  if (launch.x() <= 0 && relaxed.x() <= 0) return std::nullopt;
  if (relaxed.x() < 0) t_max = std::min(t_max, tau * std::log((launch.x() - relaxed.x()) / -relaxed.x()));
  if (at(t_max).x() < ahead_m) return std::nullopt;
  double lo = 0, hi = t_max;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (at(mid).x() < ahead_m ? lo : hi) = mid;
  }
  return at(0.5 * (lo + hi));
}

void JetModel::visit(ParamVisitor& v) {
  v.value("exit_speed_m_s", exit_speed_m_s, "speed of the water leaving the nozzle [m/s]", positive<double>());
  v.value("drag_time_s", drag_time_s, "drag time constant of a drop (the stream's drop with distance) [s]", positive<double>());
  v.value("spread_deg", spread_deg, "standard deviation of a drop's direction [deg]", {.min = 0.0, .max = 30.0});
  v.value("target_opening_m", target_opening_m, "side of the fire's water opening [m]", positive<double>());
}

void NozzleConfig::visit(ParamVisitor& v) {
  v.choice("mount", mount, "what carries the nozzle", {"body", "pan_tilt"});
  v.group("pose", pose, "the nozzle on its mount; the jet leaves along its x axis");
  v.group("jet", jet, "the robot's model of its water jet");
}

const ThermalCameraConfig* FireOnboardConfig::byMount(const std::string& mount) const {
  for (const auto& c : cameras)
    if (c.mount == mount) return &c;
  return nullptr;
}

void FireOnboardConfig::visit(ParamVisitor& v) {
  v.list("cameras", cameras, "the thermal cameras");
  v.group("pan_tilt", pan_tilt, "the pan & tilt unit (UGV)");
  v.group("nozzle", nozzle, "the water nozzle and jet model");
  v.group("compute", compute, "onboard time of one thermal frame");
  v.group("perception", perception, "segmentation, ranging and fire tracks");
  v.group("blanket", blanket, "the blanket manoeuvre and the gripper's mounting (UAVs)");
  for (std::size_t i = 0; i < cameras.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      v.check(cameras[i].name != cameras[j].name, "cameras", "two cameras are named '" + cameras[i].name + "'");
      v.check(cameras[i].mount != cameras[j].mount, "cameras", "two cameras sit on mount '" + cameras[i].mount + "'");
    }
  for (const auto& c : cameras)
    v.check(c.mount != "pan_tilt" || pan_tilt.present, "cameras", "camera '" + c.name + "' is on a pan & tilt unit the robot does not have");
  v.check(nozzle.mount != "pan_tilt" || pan_tilt.present, "nozzle", "the nozzle is on a pan & tilt unit the robot does not have");
}

namespace {

// The zone where `fire_body` shows in the camera, sized by the opening at its depth.
std::optional<JetAim> zoneAt(const FireOnboardConfig& config, const ThermalCameraConfig& camera, const Pose3& body_from_optical,
                             const Eigen::Vector3d& hit_body, double distance_m, double min_half_px, bool require_in_image) {
  const auto model = camera.model();
  const Eigen::Vector3d p = body_from_optical.inverse() * hit_body;
  auto px = model.project(p);
  if (require_in_image && (!px || !model.inImage(*px))) return std::nullopt;
  if (!px) px = Eigen::Vector2d(-1e6, -1e6);  // behind the camera: no zone, only the joints
  const auto& jet = config.nozzle.jet;
  const double half_m = 0.5 * jet.target_opening_m;
  const double spread_m = 2.0 * jet.spread_deg * kDeg * distance_m;
  const double usable_m = std::max(half_m - spread_m, 0.25 * half_m);
  JetAim aim;
  aim.distance_m = distance_m;
  aim.zone.center = *px;
  const double half_px = std::max(min_half_px, model.intrinsics.fx * usable_m / std::max(p.z(), 0.1));
  aim.zone.half_size = Eigen::Vector2d(half_px, half_px);
  return aim;
}

}  // namespace

std::optional<Eigen::Vector3d> bodyJetHit(const FireOnboardConfig& config, const Eigen::Vector3d& fire_body, const Eigen::Vector3d& wind_body,
                                          const Eigen::Vector3d& carrier_body, const Eigen::Matrix3d& tilt) {
  const auto& nozzle = config.nozzle;
  if (nozzle.mount != "body") return std::nullopt;
  Pose3 tilted = Pose3::Identity();
  tilted.linear() = tilt;
  const Pose3 n = tilted * nozzle.pose.pose();
  const Eigen::Vector3d dir = n.linear().col(0);
  if (dir.x() <= 1e-6) return std::nullopt;
  // Until it is as far ahead as the fire.
  const double ahead = fire_body.x() - n.translation().x();
  if (ahead <= 0) return std::nullopt;
  const auto flown = nozzle.jet.flightTo(nozzle.jet.exit_speed_m_s * dir + carrier_body, wind_body, ahead);
  if (!flown) return std::nullopt;
  return n.translation() + *flown;
}

std::optional<JetAim> lockOnZoneFor(const FireOnboardConfig& config, const ThermalCameraConfig& camera,
                                    const Eigen::Vector3d& fire_body, double min_half_px, bool require_in_image) {
  const auto& nozzle = config.nozzle;
  if (nozzle.mount == "body") {
    const auto hit = bodyJetHit(config, fire_body);
    if (!hit) return std::nullopt;
    const double s = (hit->head<2>() - nozzle.pose.pose().translation().head<2>()).norm();
    return zoneAt(config, camera, camera.bodyFromOptical(config.pan_tilt), *hit, s, min_half_px, require_in_image);
  }
  // On the pan & tilt unit: pan towards the fire, then the flattest tilt whose jet passes it.
  const auto& unit = config.pan_tilt;
  const Eigen::Vector3d rel = fire_body - unit.offset;
  const double pan = std::atan2(rel.y(), rel.x());
  auto residual = [&](double tilt) -> std::optional<double> {
    const Pose3 n = unit.headPose(pan, tilt) * nozzle.pose.pose();
    const Eigen::Vector3d dir = n.linear().col(0);
    const double elevation = std::asin(std::clamp(dir.z(), -1.0, 1.0));
    const double d = (fire_body - n.translation()).head<2>().norm();
    const auto h = nozzle.jet.heightAt(elevation, d);
    if (!h) return std::nullopt;
    return n.translation().z() + *h - fire_body.z();
  };
  const double step = 0.25 * kDeg;
  const double lo_limit = unit.tilt_min_deg * kDeg, hi_limit = unit.tilt_max_deg * kDeg;
  std::optional<double> previous = residual(hi_limit);
  double previous_tilt = hi_limit;
  for (double t = hi_limit - step; t >= lo_limit - 1e-12; t -= step) {
    const auto r = residual(t);
    if (r && previous && *previous < 0 && *r >= 0) {
      double a = t, b = previous_tilt;  // residual(a) >= 0 > residual(b)
      for (int i = 0; i < 50; ++i) {
        const double m = 0.5 * (a + b);
        const auto rm = residual(m);
        (rm && *rm >= 0 ? a : b) = m;
      }
      const double tilt = 0.5 * (a + b);
      const Pose3 n = unit.headPose(pan, tilt) * nozzle.pose.pose();
      auto aim = zoneAt(config, camera, camera.bodyFromOptical(unit, pan, tilt), fire_body,
                        (fire_body - n.translation()).head<2>().norm(), min_half_px, require_in_image);
      if (aim) {
        aim->pan = pan;
        aim->tilt = tilt;
      }
      return aim;
    }
    previous = r;
    previous_tilt = t;
  }
  return std::nullopt;
}

}  // namespace brigade::robot
