#pragma once
// The paper's four extinguishing behaviours (Section 5.4), each confirm -> centre -> extinguish:
//   UGV water: scan with the pan & tilt unit, centre the fire in the lock-on zone with a
//     proportional velocity servo on the joints, then pump for 60 s moving the unit in a cross.
//   UAV facade water: a square motion parallel to the wall until the fire is seen, then a
//     proportional velocity servo in body Y and Z that keeps it in the lock-on zone while pumping.
//   UAV indoor water: yaw rotations in place, then a yaw servo while pumping.
//   UAV blanket: a square motion parallel to the ground, centre above the fire, descend, back off
//     until the fire leaves the image, release the rolling magnets, fly forward over it, release
//     the dropping magnets when it leaves the image again, climb.
// The fire in the image comes from perception (ThermalFireView); commands go out through the
// Platform (velocities) and the Extinguisher (pump, pan & tilt, magnets).
//
// Image conventions: u to the right, v down. The front camera looks along body +x (a fire to the
// left has u < cx, one above has v < cy); the nadir camera looks down with the image top towards
// body +x.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/params.hpp"
#include "brigade/msgs/sensors.hpp"
#include "brigade/tasks/fire_tasks.hpp"
#include "brigade/tasks/platform.hpp"

namespace brigade::tasks {

/// The centroid of the fire pixels perception segmented in one camera's latest image.
struct FireInImage {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  std::size_t pixels = 0;
  Time stamp;
};

class ThermalFireView {
 public:
  virtual ~ThermalFireView() = default;
  /// The fire seen now by `camera` ("front", "nadir", "pan_tilt"), or nothing.
  virtual std::optional<FireInImage> fire(const std::string& camera) const = 0;
};

class Extinguisher {
 public:
  virtual ~Extinguisher() = default;
  virtual void pump(bool on) = 0;
  virtual void panTilt(const msgs::PanTiltCommand& command) = 0;
  virtual void magnets(msgs::MagnetCommand::Group group, bool energized) = 0;
  /// The unit's joint angles (UGV), if it has one.
  virtual std::optional<msgs::PanTiltState> panTiltState() const = 0;
  virtual double waterLitres() const = 0;
};

/// The image area where the water hits (set empirically for the attack distance, as the paper's).
struct LockOnZone {
  Eigen::Vector2d center{160, 120};
  Eigen::Vector2d half_size{12, 10};
  bool contains(const Eigen::Vector2d& p) const { return ((p - center).cwiseAbs().array() <= half_size.array()).all(); }
  void visit(ParamVisitor& v) {
    std::vector<double> c{center.x(), center.y()}, h{half_size.x(), half_size.y()};
    v.values("center_px", c, "centre of the zone in the image (u, v) [px]", {.min = 0.0}, 2);
    v.values("half_size_px", h, "half width and half height of the zone [px]", positive<double>(), 2);
    center = Eigen::Vector2d(c[0], c[1]);
    half_size = Eigen::Vector2d(h[0], h[1]);
  }
};

struct UgvWaterParams {
  LockOnZone zone{{160, 130}, {10, 10}};
  double gain_rad_s_per_px = 0.004;
  double max_rate_rad_s = 0.5;
  std::vector<Eigen::Vector2d> scan = {{-1.0, 0.15}, {1.0, 0.15}, {1.0, 0.45}, {-1.0, 0.45}};  ///< (pan, tilt) [rad]
  double waypoint_tolerance_rad = 0.05;
  double eject_s = 60;              ///< the paper's 60 s
  double cross_amplitude_rad = 0.06;
  double cross_step_s = 1.5;
  int lock_frames = 3;              ///< consecutive frames in the zone before pumping
  void visit(ParamVisitor& v) {
    v.group("zone", zone, "lock-on zone of the pan & tilt camera");
    v.value("gain_rad_s_per_px", gain_rad_s_per_px, "joint rate per pixel of error [rad/s/px]", positive<double>());
    v.value("max_rate_rad_s", max_rate_rad_s, "joint rate limit [rad/s]", positive<double>());
    v.value("waypoint_tolerance_rad", waypoint_tolerance_rad, "scan waypoint reached within [rad]", positive<double>());
    v.value("eject_s", eject_s, "how long to pump [s]", positive<double>());
    v.value("cross_amplitude_rad", cross_amplitude_rad, "half size of the cross pattern [rad]", {.min = 0.0});
    v.value("cross_step_s", cross_step_s, "time per arm of the cross [s]", positive<double>());
    v.value("lock_frames", lock_frames, "frames in the zone before pumping", {.min = 1});
  }
};

/// Shared by the UAV behaviours.
struct UavServoParams {
  LockOnZone zone{};
  double gain_m_s_per_px = 0.01;
  double max_speed_m_s = 0.6;
  double confirm_speed_m_s = 0.4;
  double confirm_leg_s = 3.0;       ///< one side of the square
  double eject_s = 40;
  double lost_s = 3.0;              ///< the fire out of view this long while pumping: ABORTED
  int lock_frames = 3;
  void visit(ParamVisitor& v) {
    v.group("zone", zone, "lock-on zone of the front camera");
    v.value("gain_m_s_per_px", gain_m_s_per_px, "body speed per pixel of error [m/s/px]", positive<double>());
    v.value("max_speed_m_s", max_speed_m_s, "servo speed limit [m/s]", positive<double>());
    v.value("confirm_speed_m_s", confirm_speed_m_s, "speed of the square confirmation manoeuvre [m/s]", positive<double>());
    v.value("confirm_leg_s", confirm_leg_s, "duration of one side of the square [s]", positive<double>());
    v.value("eject_s", eject_s, "how long to pump [s]", positive<double>());
    v.value("lost_s", lost_s, "fire out of view this long while pumping aborts [s]", positive<double>());
    v.value("lock_frames", lock_frames, "frames in the zone before pumping", {.min = 1});
  }
};

struct UavIndoorParams {
  LockOnZone zone{{160, 120}, {10, 120}};  ///< horizontal centring only
  double gain_rad_s_per_px = 0.006;
  double max_yaw_rate_rad_s = 0.5;
  double sweep_rate_rad_s = 0.3;
  double sweep_s = 4.0;
  double eject_s = 40;
  double lost_s = 3.0;
  int lock_frames = 3;
  void visit(ParamVisitor& v) {
    v.group("zone", zone, "lock-on zone (horizontal) of the front camera");
    v.value("gain_rad_s_per_px", gain_rad_s_per_px, "yaw rate per pixel of error [rad/s/px]", positive<double>());
    v.value("max_yaw_rate_rad_s", max_yaw_rate_rad_s, "yaw rate limit [rad/s]", positive<double>());
    v.value("sweep_rate_rad_s", sweep_rate_rad_s, "yaw rate of the confirmation sweep [rad/s]", positive<double>());
    v.value("sweep_s", sweep_s, "duration of one sweep [s]", positive<double>());
    v.value("eject_s", eject_s, "how long to pump [s]", positive<double>());
    v.value("lost_s", lost_s, "fire out of view this long while pumping aborts [s]", positive<double>());
    v.value("lock_frames", lock_frames, "frames in the zone before pumping", {.min = 1});
  }
};

struct BlanketParams {
  double gain_m_s_per_px = 0.01;
  double max_speed_m_s = 0.6;
  double centre_tolerance_px = 12;
  double release_height_m = 2.0;    ///< above the fire
  double pass_speed_m_s = 0.5;
  double climb_speed_m_s = 1.5;
  double climb_s = 2.0;
  double confirm_speed_m_s = 0.4;
  double confirm_leg_s = 3.0;
  void visit(ParamVisitor& v) {
    v.value("gain_m_s_per_px", gain_m_s_per_px, "body speed per pixel of error [m/s/px]", positive<double>());
    v.value("max_speed_m_s", max_speed_m_s, "servo speed limit [m/s]", positive<double>());
    v.value("centre_tolerance_px", centre_tolerance_px, "centred over the fire within [px]", positive<double>());
    v.value("release_height_m", release_height_m, "height above the fire to release from [m]", positive<double>());
    v.value("pass_speed_m_s", pass_speed_m_s, "speed backing off and passing over the fire [m/s]", positive<double>());
    v.value("climb_speed_m_s", climb_speed_m_s, "climb speed after the drop [m/s]", positive<double>());
    v.value("climb_s", climb_s, "climb duration [s]", positive<double>());
    v.value("confirm_speed_m_s", confirm_speed_m_s, "speed of the square confirmation manoeuvre [m/s]", positive<double>());
    v.value("confirm_leg_s", confirm_leg_s, "duration of one side of the square [s]", positive<double>());
  }
};

class UgvWaterBehaviour final : public ExtinguishBehaviour {
 public:
  UgvWaterBehaviour(ThermalFireView& view, Extinguisher& ext, UgvWaterParams params = {}) : view_(view), ext_(ext), p_(params) {}
  std::string check(const FireExtinguishGoal& goal) override;
  void start(const FireExtinguishGoal& goal, Time now) override;
  TaskStep step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) override;
  void stop(FireExtinguishResult& result) override;

 private:
  enum class Phase { Scan, Centre, Eject };
  ThermalFireView& view_;
  Extinguisher& ext_;
  UgvWaterParams p_;
  Phase phase_ = Phase::Scan;
  std::size_t scan_index_ = 0;
  int locked_ = 0;
  Time phase_start_;
  Eigen::Vector2d locked_angles_ = Eigen::Vector2d::Zero();
  double water_start_ = 0;
};

/// Facade (front camera, servo in body Y and Z) and indoor (yaw only) water from a UAV.
class UavWaterBehaviour final : public ExtinguishBehaviour {
 public:
  UavWaterBehaviour(Platform& platform, ThermalFireView& view, Extinguisher& ext, UavServoParams params = {})
      : platform_(platform), view_(view), ext_(ext), facade_(params) {}
  UavWaterBehaviour(Platform& platform, ThermalFireView& view, Extinguisher& ext, UavIndoorParams params)
      : platform_(platform), view_(view), ext_(ext), indoor_(params), is_indoor_(true) {}
  std::string check(const FireExtinguishGoal& goal) override;
  void start(const FireExtinguishGoal& goal, Time now) override;
  TaskStep step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) override;
  void stop(FireExtinguishResult& result) override;

 private:
  enum class Phase { Confirm, Centre, Eject };
  void command(Time now, const Eigen::Vector3d& body_velocity, double yaw_rate);
  Platform& platform_;
  ThermalFireView& view_;
  Extinguisher& ext_;
  UavServoParams facade_;
  UavIndoorParams indoor_;
  bool is_indoor_ = false;
  Phase phase_ = Phase::Confirm;
  Time phase_start_, last_seen_;
  int locked_ = 0;
  double water_start_ = 0;
};

class UavBlanketBehaviour final : public ExtinguishBehaviour {
 public:
  UavBlanketBehaviour(Platform& platform, ThermalFireView& view, Extinguisher& ext, BlanketParams params = {})
      : platform_(platform), view_(view), ext_(ext), p_(params) {}
  std::string check(const FireExtinguishGoal& goal) override;
  void start(const FireExtinguishGoal& goal, Time now) override;
  TaskStep step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) override;
  void stop(FireExtinguishResult& result) override;

 private:
  enum class Phase { Confirm, Centre, Descend, BackOff, Unrolled, Pass, Climb };
  void command(Time now, const Eigen::Vector3d& body_velocity);
  Platform& platform_;
  ThermalFireView& view_;
  Extinguisher& ext_;
  BlanketParams p_;
  FireExtinguishGoal goal_;
  Phase phase_ = Phase::Confirm;
  Time phase_start_;
  bool seen_during_pass_ = false;
  Eigen::Vector2d image_centre_{160, 120};
};

/// The square confirmation manoeuvre: four legs of `leg_s` at `speed` along two body axes
/// (`a` then `b`, then back), repeated; the velocity for the time since it started.
Eigen::Vector3d squareManoeuvre(double elapsed_s, double speed, double leg_s, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace brigade::tasks
