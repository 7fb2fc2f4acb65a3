#pragma once
// The paper's four extinguishing behaviours (Section 5.4), each confirm -> centre -> extinguish:
//   UGV water: scan with the pan & tilt unit, centre the fire in the lock-on zone with a
//     proportional velocity servo on the joints, then pump for up to 60 s (the paper's; at most
//     the 1 L allotment) while the servo holds it there. (The paper moved the unit in a cross to
//     spread the water over a misaligned hose's error; the lock-on zone from the jet model, and
//     the aim correction robot-side, replace that.)
//   UAV facade water: a square motion parallel to the wall until the fire is seen, then a
//     proportional velocity servo in body Y and Z that keeps it in the lock-on zone while pumping.
//   UAV indoor water: yaw rotations in place, then a yaw (and height) servo while pumping.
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

#include "brigade/control/gust_estimator.hpp"
#include "brigade/control/pi_servo.hpp"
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
  /// The blob touches the image's left, right, top or bottom border: the fire may go on past it,
  /// and along that image axis the centroid is pulled inwards.
  bool cut_left = false, cut_right = false, cut_top = false, cut_bottom = false;
  bool clipped() const { return cut_left || cut_right || cut_top || cut_bottom; }
};

/// The image area where the water hits. Not hand-set: the robot computes it from its jet model,
/// its nozzle and camera mountings and the distance to the fire (ThermalFireView::lockOnZone).
struct LockOnZone {
  Eigen::Vector2d center{160, 120};
  Eigen::Vector2d half_size{12, 10};
  bool contains(const Eigen::Vector2d& p) const { return ((p - center).cwiseAbs().array() <= half_size.array()).all(); }
};

/// What a body nozzle's drops fly in besides gravity: the air's mean motion and the nozzle's
/// own velocity (the drops leave with the UAV's, which a servo in gusts makes up to 1 m/s).
struct JetFlightConditions {
  std::optional<Eigen::Vector3d> wind;                          ///< map axes, the station's mean; nothing: still air
  Eigen::Vector3d carrier_velocity_body = Eigen::Vector3d::Zero();  ///< level body axes [m/s]
};

class ThermalFireView {
 public:
  virtual ~ThermalFireView() = default;
  /// The fire seen now by the camera on mount `camera` ("front", "nadir", "pan_tilt"): the blob of
  /// the fire at `target_map` when given (another fire or a hot object may share the image), else
  /// the largest; nothing when there is none.
  virtual std::optional<FireInImage> fire(const std::string& camera, const std::optional<Eigen::Vector3d>& target_map) const = 0;
  /// Where in that camera's image the jet hits a fire at `target_map`, from where the robot is now
  /// (the attack distance); nothing when the robot cannot reach it with water from here.
  virtual std::optional<LockOnZone> lockOnZone(const std::string& camera, const Eigen::Vector3d& target_map) const = 0;

  /// The target fire's position in the map as the camera's latest frame shows it: its blob's ray,
  /// from the camera's pose and attitude at that frame, out to the target's range. A servo on this
  /// rather than on the pixel keeps the UAV's own lean (it tilts to accelerate) out of the loop.
  /// Nothing without a fresh frame showing it (and from views that cannot place a frame).
  virtual std::optional<Eigen::Vector3d> fireSeenInMap(const std::string&, const Eigen::Vector3d&) const { return std::nullopt; }
  /// Body-mounted nozzles: where the jet passes the fire at `target_map` from the latest pose,
  /// less the fire (level body frame; x is zero): the miss a servo in metres drives to zero at the
  /// pose's rate, with neither the blob's noise nor the flame above the opening in the loop, for
  /// drops flying in `conditions`. Nothing beyond the jet's reach (and from views without a jet
  /// model).
  virtual std::optional<Eigen::Vector3d> jetMiss(const std::string&, const Eigen::Vector3d&, const JetFlightConditions&) const {
    return std::nullopt;
  }

  // Pan & tilt units (the camera rides on the unit with the hose).
  /// The joints (pan, tilt) that put the jet on the fire at `target_map`, from its blob's
  /// direction in the camera's latest frame at the joints of that frame and the range to the
  /// target, with the aim correction learned so far; nothing without a view of it.
  virtual std::optional<Eigen::Vector2d> aimJoints(const std::string&, const Eigen::Vector3d&) const { return std::nullopt; }
  /// Keeps the camera's latest frame of the target as the dry plate.
  virtual void rememberDryPlate(const std::string&, const Eigen::Vector3d&) {}
  /// Compares the latest frame with the dry plate: water that cooled the plate outside its opening
  /// shows where the jet really lands, and the aim correction moves by the miss. Returns whether
  /// a wet spot was found (none: the water went into the opening, or nowhere near).
  virtual bool learnFromWetSpot(const std::string&, const Eigen::Vector3d&) { return false; }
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

struct UgvWaterParams {
  double gain_rad_s_per_px = 0.004;
  double max_rate_rad_s = 0.5;
  std::vector<Eigen::Vector2d> scan = {{-1.0, 0.15}, {1.0, 0.15}, {1.0, 0.45}, {-1.0, 0.45}};  ///< (pan, tilt) [rad]
  double waypoint_tolerance_rad = 0.05;
  Eigen::Vector2d sight_px{160, 120};  ///< where the fire is held while sighting: the optical centre
  double sight_tolerance_px = 3.0;  ///< the fire there within this before aiming
  double aim_tolerance_rad = 0.01;  ///< the joints this close to the aim pump
  double eject_s = 60;              ///< the paper's 60 s (of pumping)
  int lock_frames = 3;              ///< consecutive frames sighted before aiming
  double max_water_l = 1.0;         ///< one fire's allotment (SIAR's 3 L tank serves three fires)
  double stop_margin_s = 0.6;       ///< stop this much flow early: the pump stops a message later
  /// Calibration shots: pump this long, look back at the plate for its wet spot, correct the aim;
  /// up to `calibration_shots` times (0: no calibration, the aim is the jet model's alone).
  double calibration_burst_s = 2.0;
  int calibration_shots = 1;
  double look_settle_s = 0.6;       ///< after sighting again, before comparing with the dry plate
  void visit(ParamVisitor& v) {
    v.value("gain_rad_s_per_px", gain_rad_s_per_px, "joint rate per pixel of error [rad/s/px]", positive<double>());
    v.value("max_rate_rad_s", max_rate_rad_s, "joint rate limit [rad/s]", positive<double>());
    v.value("waypoint_tolerance_rad", waypoint_tolerance_rad, "scan waypoint reached within [rad]", positive<double>());
    std::vector<double> sp{sight_px.x(), sight_px.y()};
    v.values("sight_px", sp, "where the fire is held while sighting (u, v) [px]", {.min = 0.0}, 2);
    sight_px = Eigen::Vector2d(sp[0], sp[1]);
    v.value("sight_tolerance_px", sight_tolerance_px, "fire there within [px]", positive<double>());
    v.value("aim_tolerance_rad", aim_tolerance_rad, "joints at the aim within [rad]", positive<double>());
    v.value("eject_s", eject_s, "how long to pump [s]", positive<double>());
    v.value("lock_frames", lock_frames, "frames sighted before aiming", {.min = 1});
    v.value("max_water_l", max_water_l, "water one attack may emit [L]", positive<double>());
    v.value("stop_margin_s", stop_margin_s, "stop this many seconds of flow before the allotment [s]", {.min = 0.0});
    v.value("calibration_burst_s", calibration_burst_s, "pumping per calibration shot [s]", positive<double>());
    v.value("calibration_shots", calibration_shots, "calibration shots before the attack proper", {.min = 0, .max = 5});
    v.value("look_settle_s", look_settle_s, "wait after sighting again before looking for the wet spot [s]", {.min = 0.0});
  }
};


/// Shared by the UAV behaviours.
struct UavServoParams {
  double gain_m_s_per_px = 0.01;
  double max_speed_m_s = 0.6;
  double confirm_speed_m_s = 0.4;
  double confirm_leg_s = 3.0;       ///< one side of the square
  /// The paper's 60 s, of pumping: the facade pumps only while the jet is on the fire, which
  /// gusts make about a third of the time, so 60 s from the first lock left half the tank.
  double eject_s = 60;
  double max_attack_s = 180;        ///< facade: from the first lock, pumping or not, at most this long
  double lost_s = 6.0;              ///< out of view (held where it was last seen) or reach this long: ABORTED
  int lock_frames = 3;
  double integral_1_s = 0.5;        ///< facade, servo in metres: integral over proportional gain (1 / integral time)
  /// Facade, with a view that gives the jet's miss (ThermalFireView::jetMiss): the servo in metres.
  double position_gain_1_s = 4.0;
  double position_max_speed_m_s = 3.0;  ///< gusts push at up to about 2.4 m/s (2.6 sigma, gusty bench seed 10): a slower servo is carried off
  double pump_tolerance_m = 0.12;   ///< pumps with the miss under this (the opening is 0.3 m)
  double standoff_gain_1_s = 1.5;   ///< facade: body x speed per metre off the attack distance
  /// facade: integral over proportional gain of the attack-distance hold (trial1 seed 4: a 3.6 m/s
  /// gust held for 4 s pushed a P-only hold into the wall) [1/s]
  double standoff_integral_1_s = 0.5;
  /// Facade: the attack distance held (or where the approach left it less max_closing_m). A
  /// drop's drift in a gust grows faster than its time of flight: from 2.0 m instead of the
  /// missions' 2.5 m the gusty bench put 0.62 L on instead of 0.42, calm 0.95 and 0.94 [m].
  double attack_distance_m = 2.0;
  /// Facade: closes in on the fire by at most this from where the approach left it. The distance
  /// is along body x, which is not the wall's normal when the UAV faces the wall obliquely: an
  /// M600 left 3.4 m off the fire, at 40 deg to the wall, met it closing to 2.0 m (default seed 13) [m].
  double max_closing_m = 0.5;
  double min_standoff_m = 1.8;      ///< facade: never held closer to the fire than this
  double max_standoff_m = 3.0;      ///< facade: nor farther (the jet's spread eats the opening)
  double standoff_max_speed_m_s = 3.0;  ///< facade: gusty bench seed 10's 2.6-sigma gust pushed at 2.1 m/s for 3 s, through a 1.5 m/s hold into the wall
  double autopilot_lag_s = 0.4;     ///< facade: the velocity loop's lag (the drops leave with the UAV's velocity)
  /// Facade: the servos (in metres, the attack distance, the square's) take this off per m/s of
  /// the UAV's measured velocity, as FlyThrough's line servo can. Off: at 0.5 and 1.0 the gusty
  /// bench's facade put 0.29 and 0.27 L on (0.30 undamped; the gust on the drops is what misses),
  /// and trial2's facades lost 0.5-0.8 points each at 1.0.
  double damping = 0.0;
  /// Facade: the gust at the UAV, estimated from its drift against what the autopilot flies of
  /// the commands (control::GustEstimator), is added to the station's mean wind for the drops. The
  /// station's mean misses the UAV's own gusts (gusty bench: 2.7 m/s, 3 s), which carry a drop
  /// 0.17 m in its 0.3 s to the wall.
  bool estimate_gust = true;
  control::GustEstimatorParams gust;
  void visit(ParamVisitor& v) {
    v.value("estimate_gust", estimate_gust, "facade: add the gust estimated from the UAV's drift to the mean wind");
    v.group("gust", gust, "facade: the gust estimator");
    v.value("damping", damping, "facade: servo speed taken off per m/s of the UAV's velocity", {.min = 0.0, .max = 10.0});
    v.value("autopilot_lag_s", autopilot_lag_s, "facade: first-order lag of the autopilot's velocity loop [s]", positive<double>());
    v.value("gain_m_s_per_px", gain_m_s_per_px, "body speed per pixel of error [m/s/px]", positive<double>());
    v.value("integral_1_s", integral_1_s, "facade: integral over proportional gain of the servo in metres [1/s]", {.min = 0.0, .max = 10.0});
    v.value("position_gain_1_s", position_gain_1_s, "facade: body speed per metre of the jet's miss [1/s]", positive<double>());
    v.value("position_max_speed_m_s", position_max_speed_m_s, "facade: speed limit of the servo in metres [m/s]", positive<double>());
    v.value("pump_tolerance_m", pump_tolerance_m, "facade: pump with the jet's miss under this [m]", positive<double>());
    v.value("max_standoff_m", max_standoff_m, "facade: farthest attack distance held [m]", positive<double>());
    v.value("standoff_max_speed_m_s", standoff_max_speed_m_s, "facade: speed limit of the attack-distance hold [m/s]", positive<double>());
    v.value("max_speed_m_s", max_speed_m_s, "servo speed limit [m/s]", positive<double>());
    v.value("standoff_gain_1_s", standoff_gain_1_s, "facade: body x speed per metre off the attack distance [1/s]", positive<double>());
    v.value("standoff_integral_1_s", standoff_integral_1_s, "facade: integral over proportional gain of the attack-distance hold [1/s]", {.min = 0.0, .max = 10.0});
    v.value("attack_distance_m", attack_distance_m, "facade: attack distance held [m]", positive<double>());
    v.value("max_closing_m", max_closing_m, "facade: farthest the attack closes in from where the approach left it [m]", {.min = 0.0, .max = 5.0});
    v.value("min_standoff_m", min_standoff_m, "facade: closest attack distance held [m]", positive<double>());
    v.value("confirm_speed_m_s", confirm_speed_m_s, "speed of the square confirmation manoeuvre [m/s]", positive<double>());
    v.value("confirm_leg_s", confirm_leg_s, "duration of one side of the square [s]", positive<double>());
    v.value("eject_s", eject_s, "how long to pump, the pump on [s]", positive<double>());
    v.value("max_attack_s", max_attack_s, "facade: longest attack from the first lock [s]", positive<double>());
    v.value("lost_s", lost_s, "fire out of view this long while pumping aborts [s]", positive<double>());
    v.value("lock_frames", lock_frames, "frames in the zone before pumping", {.min = 1});
    v.check(min_standoff_m <= attack_distance_m && attack_distance_m <= max_standoff_m, "attack_distance_m", "must lie within [min_standoff_m, max_standoff_m]");
  }
};

struct UavIndoorParams {
  double gain_rad_s_per_px = 0.006;
  double max_yaw_rate_rad_s = 0.5;
  double gain_m_s_per_px = 0.01;    ///< climb rate per pixel of vertical error
  double max_climb_m_s = 0.4;
  double sweep_rate_rad_s = 0.3;
  double sweep_s = 4.0;
  double eject_s = 40;
  double lost_s = 3.0;
  int lock_frames = 3;
  /// With a view that gives the jet's miss (ThermalFireView::jetMiss) the servo runs on it, yaw
  /// across and climb for height: at 2.3 m the plate fills the image's height and its blob is cut,
  /// and a cut centroid in the lock-on zone put the water 0.13 m low (the bench's calm indoor runs).
  double yaw_gain_1_s = 2.0;        ///< yaw rate per radian of the miss seen from the nozzle [1/s]
  double climb_gain_1_s = 2.0;      ///< climb rate per metre of the miss's height [1/s]
  double pump_tolerance_m = 0.1;    ///< pumps with the miss under this (the opening is 0.3 m)
  /// The place the attack began is held across the floor (a PI servo): with zero horizontal
  /// commands the draught under the slab carried an M210 0.6 m into the wall beside its fire.
  double hold_gain_1_s = 1.0;
  double hold_integral_1_s = 0.3;  ///< integral over proportional gain [1/s]
  double hold_speed_m_s = 0.5;
  void visit(ParamVisitor& v) {
    v.value("yaw_gain_1_s", yaw_gain_1_s, "with the jet's miss: yaw rate per radian of it [1/s]", positive<double>());
    v.value("climb_gain_1_s", climb_gain_1_s, "with the jet's miss: climb rate per metre of its height [1/s]", positive<double>());
    v.value("pump_tolerance_m", pump_tolerance_m, "with the jet's miss: pump with it under this [m]", positive<double>());
    v.value("hold_gain_1_s", hold_gain_1_s, "speed per metre off the place the attack began [1/s]", positive<double>());
    v.value("hold_integral_1_s", hold_integral_1_s, "that hold's integral over proportional gain [1/s]", {.min = 0.0, .max = 10.0});
    v.value("hold_speed_m_s", hold_speed_m_s, "that hold's speed limit [m/s]", positive<double>());
    v.value("gain_rad_s_per_px", gain_rad_s_per_px, "yaw rate per pixel of error [rad/s/px]", positive<double>());
    v.value("max_yaw_rate_rad_s", max_yaw_rate_rad_s, "yaw rate limit [rad/s]", positive<double>());
    v.value("gain_m_s_per_px", gain_m_s_per_px, "climb rate per pixel of vertical error [m/s/px]", positive<double>());
    v.value("max_climb_m_s", max_climb_m_s, "climb rate limit [m/s]", positive<double>());
    v.value("sweep_rate_rad_s", sweep_rate_rad_s, "yaw rate of the confirmation sweep [rad/s]", positive<double>());
    v.value("sweep_s", sweep_s, "duration of one sweep [s]", positive<double>());
    v.value("eject_s", eject_s, "how long to pump [s]", positive<double>());
    v.value("lost_s", lost_s, "fire out of view this long while pumping aborts [s]", positive<double>());
    v.value("lock_frames", lock_frames, "frames in the zone before pumping", {.min = 1});
  }
};

struct BlanketParams {
  double gain_m_s_per_px = 0.01;
  double max_speed_m_s = 1.0;       ///< above the 0.3 x gust the autopilot lets through

  double centre_tolerance_px = 12;
  /// With a view that places the fire in the map (ThermalFireView::fireSeenInMap) the servo runs
  /// on the horizontal offset in metres: the pixel moves as the UAV leans, and a pixel servo
  /// chases its own tilt.
  double position_gain_1_s = 1.5;
  double integral_1_s = 0.5;        ///< integral over proportional gain of the position servo [1/s]
  /// The position servo's limit and damping: at 1 m/s and undamped, a 4 m/s gust (1.2 m/s of it
  /// through the velocity loop) carried the M600's sheet 0.4-0.7 m off the pass line on each of
  /// its three passes, and the last dropped it there (trial1 seed 1, full mode: 0.38 covered).
  double position_max_speed_m_s = 2.0;
  double damping = 1.0;             ///< speed taken off per m/s of drift off the pass (velocity known)
  double centre_tolerance_m = 0.25;
  double lost_centring_s = 10.0;    ///< out of view this long while centring (over the estimate): ABORTED
  double lost_descending_s = 3.0;   ///< out of view this long while descending on the pixel servo: ABORTED
  double release_height_m = 2.0;    ///< above the fire
  /// Where the sheet hangs from, in the body frame (the M600's gripper sits 0.3 m aft): the back
  /// off, the pass line and the drop point are measured from it, not from the body's centre.
  Eigen::Vector3d gripper_offset = Eigen::Vector3d::Zero();
  /// How far the falling sheet drifts per m/s of the station's mean wind, as drop tests measure
  /// it [s] (0: no correction): released upwind by this times the wind. A sheet takes up most of
  /// the wind in its half-second fall; the M600's, released 2 m up, lands about 0.2 s x wind
  /// downwind (trial1's 2.2 m/s mean wind: 0.45 m, half the 1 m disc's tolerance gone).
  double wind_drift_s = 0.0;
  double pass_speed_m_s = 0.5;
  double back_off_m = 1.0;          ///< backs off until the fire is this far ahead (or out of view)
  /// Released with the fire this far ahead: the sheet keeps about the pass speed for its ~0.6 s fall.
  double drop_ahead_m = 0.15;
  double drop_tolerance_m = 0.25;   ///< released only this close across the pass line ...
  int max_passes = 3;               ///< ... else it backs off and passes again, this many passes in all
  double climb_speed_m_s = 1.5;
  double climb_s = 2.0;
  double confirm_speed_m_s = 0.4;
  double confirm_leg_s = 3.0;
  void visit(ParamVisitor& v) {
    v.value("gain_m_s_per_px", gain_m_s_per_px, "body speed per pixel of error [m/s/px]", positive<double>());
    v.value("max_speed_m_s", max_speed_m_s, "servo speed limit [m/s]", positive<double>());
    v.value("centre_tolerance_px", centre_tolerance_px, "centred over the fire within [px]", positive<double>());
    v.value("position_gain_1_s", position_gain_1_s, "body speed per metre of horizontal offset, with the fire placed in the map [1/s]", positive<double>());
    v.value("integral_1_s", integral_1_s, "integral over proportional gain of the position servo [1/s]", {.min = 0.0, .max = 10.0});
    v.value("position_max_speed_m_s", position_max_speed_m_s, "position servo speed limit, with the fire placed in the map [m/s]", positive<double>());
    v.value("damping", damping, "position servo: speed taken off per m/s of drift", {.min = 0.0, .max = 10.0});
    v.value("centre_tolerance_m", centre_tolerance_m, "centred over the fire within, with the fire placed in the map [m]", positive<double>());
    v.value("lost_centring_s", lost_centring_s, "fire out of view this long while centring aborts [s]", positive<double>());
    v.value("lost_descending_s", lost_descending_s, "fire out of view this long while descending aborts [s]", positive<double>());
    v.value("release_height_m", release_height_m, "height above the fire to release from [m]", positive<double>());
    v.value("gripper_offset", gripper_offset, "where the blanket hangs from in the body frame, x forward [m]");
    v.value("wind_drift_s", wind_drift_s, "sheet drift per m/s of mean wind while it falls (0: none) [s]", {.min = 0.0, .max = 2.0});
    v.value("pass_speed_m_s", pass_speed_m_s, "speed backing off and passing over the fire [m/s]", positive<double>());
    v.value("back_off_m", back_off_m, "back off until the fire is this far ahead, with the fire placed in the map [m]", positive<double>());
    v.value("drop_ahead_m", drop_ahead_m, "release with the fire this far ahead, with the fire placed in the map [m]", {.min = -2.0, .max = 2.0});
    v.value("drop_tolerance_m", drop_tolerance_m, "released only this close across the pass line, with the fire placed in the map [m]", positive<double>());
    v.value("max_passes", max_passes, "passes over the fire before it is released whatever the lateral offset", {.min = 1, .max = 10});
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
  /// Wet spots found by the calibration shots of the latest attack.
  int wetSpotsFound() const { return wet_spots_; }

 private:
  /// Scan for the fire; sight it (servo it onto the optical axis); aim (the joints from the jet
  /// model, out of the camera's view: the hose throws high); pump; for a calibration shot, look
  /// back (sight again) and learn from the wet spot, then aim again.
  enum class Phase { Scan, Sight, Aim, Look };
  void hold(Time now);
  ThermalFireView& view_;
  Extinguisher& ext_;
  UgvWaterParams p_;
  Phase phase_ = Phase::Scan;
  std::size_t scan_index_ = 0;
  int locked_ = 0;
  Time phase_start_, last_step_, last_seen_;
  Eigen::Vector2d aim_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d sight_joints_ = Eigen::Vector2d::Zero();  ///< where the fire was sighted
  double water_start_ = 0;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double pumping_s_ = 0;      ///< time with the pump on in this attack
  double shot_s_ = 0;         ///< of it, in the current calibration shot
  int shots_done_ = 0;
  int wet_spots_ = 0;
  bool dry_kept_ = false;
  bool pumping_ = false;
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
  double standoff_m_ = 2.5;
  control::PiServo standoff_servo_;
  double pumped_s_ = 0;  ///< facade: time the pump has run in this attack
  /// Facade confirmation: the square is flown as a moving reference (map frame) the servo holds,
  /// not as open-loop velocities a gust adds to (grand seed 1 drifted 6 m along the wall).
  control::PiServo confirm_servo_;
  std::optional<Eigen::Vector3d> confirm_ref_;
  /// Body x speed that holds the attack distance (the servo steps once per call: call it once a step).
  double standoffHold(double dt);
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  control::PiServo metric_servo_;
  Time last_step_, last_in_reach_, last_command_;
  Eigen::Vector3d commanded_ = Eigen::Vector3d::Zero();          ///< the last velocity command (level body)
  Eigen::Vector3d velocity_estimate_ = Eigen::Vector3d::Zero();  ///< what the autopilot flies of it now
  control::GustEstimator gust_;                                  ///< UavServoParams::estimate_gust
  Time gust_pose_stamp_{};
  bool gust_paused_ = false;  ///< held: the guard flies other commands than these, so no updates
  std::optional<Eigen::Vector3d> seen_from_;  ///< where the UAV was when it last saw the fire (map)
  Eigen::Vector3d indoor_hold_at_ = Eigen::Vector3d::Zero();  ///< indoors: where the attack began (map)
  control::PiServo indoor_hold_;
  /// Indoors: the body-frame velocity across the floor that holds indoor_hold_at_ (z is zero).
  Eigen::Vector3d indoorHold(const Eigen::Isometry3d& level, double dt);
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
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();  ///< the goal's fire, moved to where it is seen
  Phase phase_ = Phase::Confirm;
  Time phase_start_, last_seen_;
  bool seen_during_pass_ = false;
  int passes_ = 1;
  bool placing_ = false;  ///< the view has placed the fire in the map in this attack
  /// Backing off and passing with the fire placed: where the fire should be ahead of the sheet
  /// now, a reference moving at the pass speed, so the servo holds the schedule against gusts
  /// (0.3 x a 2.5 m/s gust outruns a 0.5 m/s open-loop pass: trial1 seed 6 went backwards).
  std::optional<double> along_ref_;
  control::PiServo servo_;
  Time last_step_;
  Eigen::Vector2d image_centre_{160, 120};
};

/// The square confirmation manoeuvre: four legs of `leg_s` at `speed` along two body axes
/// (`a` then `b`, then back), repeated; the velocity for the time since it started.
Eigen::Vector3d squareManoeuvre(double elapsed_s, double speed, double leg_s, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace brigade::tasks
