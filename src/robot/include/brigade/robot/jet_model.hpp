#pragma once
// What the robot knows about its thermal cameras and its water jet, and where the jet hits in a
// camera's image (the lock-on zone). The robot's own model, from its onboard configuration:
// never the simulator's (sim::WaterJet); the truth may differ (a misaligned hose).
//
// The jet: drops leave the nozzle along its x axis at `exit_speed_m_s` and relax to still air
// with time constant `drag_time_s` (linear drag), so the stream drops faster than a vacuum
// parabola and its reach is short: x(t) = v_h tau (1 - e^(-t/tau)),
// z(t) = tau (v_z + g tau)(1 - e^(-t/tau)) - g tau t. In wind w the drops relax to the moving
// air instead: p(t) = u t + (v0 - u) tau (1 - e^(-t/tau)), u = w - g tau z.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/perception/range_association.hpp"
#include "brigade/perception/thermal_segmentation.hpp"
#include "brigade/comm/compute_stage.hpp"
#include "brigade/perception/fire_perception.hpp"
#include "brigade/robot/mounting.hpp"
#include "brigade/tasks/extinguish_behaviours.hpp"

namespace brigade::robot {

/// The UGV's pan & tilt unit: its head on the body is translation, then pan about z, then tilt
/// about y (tilt > 0 looks down).
struct PanTiltConfig {
  bool present = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double tilt_min_deg = -30.0, tilt_max_deg = 60.0;
  Pose3 headPose(double pan, double tilt) const;
  void visit(ParamVisitor& v);
};

/// One thermal camera: its topic name, the mount the behaviours know it by, the pinhole model,
/// where it sits (body to camera, camera x forward, y left, z up; on the pan & tilt head for
/// mount pan_tilt) and its fire calibration.
struct ThermalCameraConfig {
  std::string name = "front";   ///< <robot>/thermal/<name>/image
  std::string mount = "front";  ///< front, nadir or pan_tilt
  int width = 320;
  int height = 240;
  double hfov_deg = 32.0;  ///< gives fx = fy = (width / 2) / tan(hfov / 2), centre at the middle
  Mounting extrinsics;
  perception::ThermalCalibration calibration;
  perception::CameraModel model() const;
  /// The optical frame (z forward, x right, y down) in the camera's (x forward, y left, z up).
  static Eigen::Matrix3d cameraFromOptical();
  /// The optical frame on the body; for a pan_tilt mount at the given joints.
  Pose3 bodyFromOptical(const PanTiltConfig& unit, double pan = 0, double tilt = 0) const;
  void visit(ParamVisitor& v);
};

struct JetModel {
  double exit_speed_m_s = 8.7;   ///< solved so a 45-degree throw in still air lands at the told range
  double drag_time_s = 0.6;      ///< drops relax to the air with this time constant
  double spread_deg = 1.5;       ///< standard deviation of a drop's direction
  double target_opening_m = 0.3; ///< side of the square opening that takes the water
  /// Height gained after `horizontal_m` for a launch at `elevation_rad`; nothing beyond reach.
  std::optional<double> heightAt(double elevation_rad, double horizontal_m) const;
  /// Where a drop launched at `launch` [m/s] in air moving at `wind` [m/s] (both in one level
  /// frame, z up) is, from its launch point, once it has gone `ahead_m` along x; nothing if it
  /// never gets that far (a headwind turns it back).
  std::optional<Eigen::Vector3d> flightTo(const Eigen::Vector3d& launch, const Eigen::Vector3d& wind, double ahead_m) const;
  void visit(ParamVisitor& v);
};

struct NozzleConfig {
  std::string mount = "body";  ///< body or pan_tilt
  Mounting pose;               ///< the jet leaves along its x axis
  JetModel jet;
  void visit(ParamVisitor& v);
};

/// Everything fire-related of a robot's onboard file (its `fire:` group).
struct FireOnboardConfig {
  std::vector<ThermalCameraConfig> cameras;
  PanTiltConfig pan_tilt;
  NozzleConfig nozzle;
  /// What one thermal frame's segmentation and ranging cost on the robot's computer.
  comm::ComputeLatency compute{.mean_ms = 4.0, .jitter_ms = 1.0, .min_ms = 1.5};
  perception::FirePerceptionParams perception;
  tasks::BlanketParams blanket;  ///< the blanket manoeuvre and where the gripper holds the sheet (UAVs)
  const ThermalCameraConfig* byMount(const std::string& mount) const;
  void visit(ParamVisitor& v);
};

/// Where the jet hits a fire, as the robot's camera sees it when aimed.
struct JetAim {
  tasks::LockOnZone zone;
  double distance_m = 0;           ///< nozzle to fire, horizontally
  double pan = 0, tilt = 0;        ///< the unit's joints that put the jet on the fire (pan & tilt)
};

/// For a body-mounted nozzle: where the jet crosses the distance of `fire_body` ahead (level body
/// frame, x forward, z up), in still air or in the mean wind `wind_body`, the drops leaving with
/// the body's velocity `carrier_body` (same frame), the body tilted by `tilt` (its roll and pitch:
/// a UAV leans to accelerate, and 1 deg of pitch moves the hit 3 cm at 1.8 m); nothing for a
/// nozzle on the pan & tilt unit or beyond the jet's reach.
std::optional<Eigen::Vector3d> bodyJetHit(const FireOnboardConfig& config, const Eigen::Vector3d& fire_body,
                                          const Eigen::Vector3d& wind_body = Eigen::Vector3d::Zero(),
                                          const Eigen::Vector3d& carrier_body = Eigen::Vector3d::Zero(),
                                          const Eigen::Matrix3d& tilt = Eigen::Matrix3d::Identity());

/// The lock-on zone for a fire at `fire_body` (in the level body frame: x forward, z up): for a
/// body-mounted nozzle, where the jet crosses the fire's distance ahead (the servo moves the
/// robot across and up); for a nozzle on the pan & tilt unit, the joints that put the jet
/// through the fire and where the fire then shows. The zone's half size is the opening's half
/// less two standard deviations of the jet's spread, at the fire's depth (at least min_half_px).
/// Nothing when the jet cannot reach, or (with `require_in_image`) the fire would then be out of
/// the image: SIAR's hose throws high above its camera's axis, so its aim is in joint space.
std::optional<JetAim> lockOnZoneFor(const FireOnboardConfig& config, const ThermalCameraConfig& camera,
                                    const Eigen::Vector3d& fire_body, double min_half_px = 2.0, bool require_in_image = true);

}  // namespace brigade::robot
