#include "brigade/tasks/extinguish_behaviours.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "brigade/core/angles.hpp"

namespace brigade::tasks {

namespace {
double clampAbs(double v, double limit) { return std::clamp(v, -limit, limit); }

/// The measured velocity in the yaw-aligned body frame (zero when unknown).
Eigen::Vector3d bodyVelocity(const PlatformState& s) {
  return s.velocity ? Eigen::Vector3d(yawOnly(s.pose).linear().transpose() * *s.velocity) : Eigen::Vector3d::Zero();
}

/// Moves `target` towards where the frame placed the fire, per level body axis: u runs along
/// body -y in both cameras, v along body -x (nadir) or -z (front). Along an image axis the border
/// cuts, the fire's centre lies past the seen centroid, so the seen place only bounds it: the
/// target moves out to it, never back in. At 2.3 m a facade plate fills most of the front
/// image and is nearly always cut; keeping the goal's estimate then left grand seed 1's jet
/// 0.5 m off the fire, which sat at the border for the whole attack.
void followSeenFire(Eigen::Vector3d& target, const Eigen::Vector3d& seen, const FireInImage& fire, const Pose3& level, int v_axis) {
  const Eigen::Vector3d s = level.inverse() * seen;
  Eigen::Vector3d t = level.inverse() * target;
  // `low`: the border at the axis's low pixels (left, top), which lies towards body +axis.
  auto follow = [&](int axis, bool low, bool high) {
    if (low && high) return;  // cut at both: nothing on this axis
    if (low) t[axis] = std::max(t[axis], s[axis]);
    else if (high) t[axis] = std::min(t[axis], s[axis]);
    else t[axis] = s[axis];
  };
  follow(1, fire.cut_left, fire.cut_right);
  follow(v_axis, fire.cut_top, fire.cut_bottom);
  target = level * t;
}
}  // namespace

Eigen::Vector3d squareManoeuvre(double elapsed_s, double speed, double leg_s, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // Half a leg first so the square is centred on the starting point: +a/2, +b, -a, -b, +a/2.
  const double t = std::fmod(elapsed_s, 4 * leg_s);
  const double half = 0.5 * leg_s;
  if (t < half) return a * speed;
  if (t < half + leg_s) return b * speed;
  if (t < half + 2 * leg_s) return -a * speed;
  if (t < half + 3 * leg_s) return -b * speed;
  return a * speed;
}

// ---- UGV: pan & tilt unit and hose --------------------------------------------------------------

std::string UgvWaterBehaviour::check(const FireExtinguishGoal&) {
  if (!ext_.panTiltState()) return "FireExtinguish: ugv_water needs a pan & tilt unit";
  if (ext_.waterLitres() <= 0) return "FireExtinguish: the water tank is empty";
  return {};
}

void UgvWaterBehaviour::start(const FireExtinguishGoal& goal, Time now) {
  phase_ = Phase::Scan;
  scan_index_ = 0;
  locked_ = 0;
  phase_start_ = last_step_ = last_seen_ = now;
  water_start_ = ext_.waterLitres();
  target_ = goal.fire_position;
  pumping_s_ = shot_s_ = 0;
  shots_done_ = wet_spots_ = 0;
  dry_kept_ = pumping_ = false;
  ext_.pump(false);
}

void UgvWaterBehaviour::hold(Time now) {
  msgs::PanTiltCommand cmd;
  cmd.header.stamp = now;
  cmd.mode = msgs::PanTiltCommand::Mode::Velocity;  // zero rates: stay
  ext_.panTilt(cmd);
}

TaskStep UgvWaterBehaviour::step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) {
  const auto fire = view_.fire("pan_tilt", target_);
  const auto joints = ext_.panTiltState();
  feedback.fire_in_view = fire.has_value();
  feedback.water_used_l = result.water_used_l = water_start_ - ext_.waterLitres();
  const double dt = toSeconds(now - last_step_);
  last_step_ = now;
  if (pumping_) pumping_s_ += dt, shot_s_ += dt;
  if (fire) last_seen_ = now;
  auto pump = [&](bool on) {
    pumping_ = on;
    ext_.pump(on);
  };
  // The pump stops through the Bus and a tick later: stop early by the flow of that margin.
  const double flow_l_s = pumping_s_ > 1.0 ? feedback.water_used_l / pumping_s_ : 0.0;
  const bool allotment_spent = feedback.water_used_l + flow_l_s * p_.stop_margin_s >= p_.max_water_l;
  if (pumping_s_ > 0 && (pumping_s_ >= p_.eject_s || ext_.waterLitres() <= 0 || allotment_spent)) {
    pump(false);
    hold(now);
    return TaskStep::Succeeded;
  }
  msgs::PanTiltCommand cmd;
  cmd.header.stamp = now;
  switch (phase_) {
    case Phase::Scan: {
      if (fire) {
        phase_ = Phase::Sight;
        locked_ = 0;
        break;
      }
      const Eigen::Vector2d target = p_.scan[scan_index_];
      cmd.mode = msgs::PanTiltCommand::Mode::Position;
      cmd.pan = target.x();
      cmd.tilt = target.y();
      ext_.panTilt(cmd);
      if (joints && std::abs(joints->pan - target.x()) < p_.waypoint_tolerance_rad && std::abs(joints->tilt - target.y()) < p_.waypoint_tolerance_rad) {
        if (++scan_index_ == p_.scan.size()) {
          result.message = "ugv_water: no fire seen during the pan & tilt scan";
          return TaskStep::Aborted;
        }
      }
      return TaskStep::Running;
    }
    case Phase::Aim: {
      cmd.mode = msgs::PanTiltCommand::Mode::Position;
      cmd.pan = aim_.x();
      cmd.tilt = aim_.y();
      ext_.panTilt(cmd);
      // The fire is out of the camera's view now (the jet is thrown high): the joints say
      // whether the hose points where the jet model wants it; pump only then.
      const bool on_aim = joints && std::abs(joints->pan - aim_.x()) < p_.aim_tolerance_rad && std::abs(joints->tilt - aim_.y()) < p_.aim_tolerance_rad;
      pump(on_aim);
      if (shots_done_ < p_.calibration_shots && shot_s_ >= p_.calibration_burst_s) {
        pump(false);
        phase_ = Phase::Look;
        locked_ = 0;
        phase_start_ = last_seen_ = now;
      }
      return TaskStep::Running;
    }
    case Phase::Sight:
    case Phase::Look:
      break;
  }
  // Sight (or look back at the plate): hold the fire at the sighting pixel with the unit still.
  if (!fire) {
    locked_ = 0;
    if (phase_ == Phase::Look) {
      // Back from the aim to where the fire was sighted.
      cmd.mode = msgs::PanTiltCommand::Mode::Position;
      cmd.pan = sight_joints_.x();
      cmd.tilt = sight_joints_.y();
      ext_.panTilt(cmd);
    } else {
      hold(now);
    }
    if (toSeconds(now - last_seen_) > 5.0) {
      result.message = "ugv_water: the fire left the image while sighting";
      return TaskStep::Aborted;
    }
    return TaskStep::Running;
  }
  const Eigen::Vector2d e = p_.sight_px - fire->pixel;
  cmd.mode = msgs::PanTiltCommand::Mode::Velocity;
  cmd.pan = clampAbs(p_.gain_rad_s_per_px * e.x(), p_.max_rate_rad_s);    // fire to the left: pan left
  cmd.tilt = clampAbs(-p_.gain_rad_s_per_px * e.y(), p_.max_rate_rad_s);  // fire below: tilt down
  ext_.panTilt(cmd);
  const bool sighted = e.norm() <= p_.sight_tolerance_px;
  if (!sighted) {
    locked_ = 0;
    phase_start_ = now;
    return TaskStep::Running;
  }
  if (++locked_ < p_.lock_frames || !joints) return TaskStep::Running;
  sight_joints_ = Eigen::Vector2d(joints->pan, joints->tilt);
  if (phase_ == Phase::Look) {
    if (toSeconds(now - phase_start_) < p_.look_settle_s) return TaskStep::Running;
    wet_spots_ += view_.learnFromWetSpot("pan_tilt", target_);
    ++shots_done_;
  } else if (!dry_kept_ && p_.calibration_shots > 0) {
    view_.rememberDryPlate("pan_tilt", target_);
    dry_kept_ = true;
  }
  const auto aim = view_.aimJoints("pan_tilt", target_);
  if (!aim) {
    pump(false);
    result.message = "ugv_water: the fire is out of the jet's reach from here";
    return TaskStep::Aborted;
  }
  aim_ = *aim;
  phase_ = Phase::Aim;
  shot_s_ = 0;
  return TaskStep::Running;
}

void UgvWaterBehaviour::stop(FireExtinguishResult& result) {
  ext_.pump(false);
  result.water_used_l = water_start_ - ext_.waterLitres();
}

// ---- UAV water: facade (body Y/Z servo) and indoor (yaw servo) ----------------------------------

std::string UavWaterBehaviour::check(const FireExtinguishGoal&) {
  if (!platform_.isUav()) return "FireExtinguish: this robot does not fly";
  if (!platform_.state().airborne) return "FireExtinguish: not airborne";
  if (ext_.waterLitres() <= 0) return "FireExtinguish: the water tank is empty";
  return {};
}

void UavWaterBehaviour::start(const FireExtinguishGoal& goal, Time now) {
  phase_ = Phase::Confirm;
  phase_start_ = last_seen_ = now;
  locked_ = 0;
  water_start_ = ext_.waterLitres();
  target_ = goal.fire_position;
  ext_.pump(false);
  // The attack distance, held while the servo works across the wall.
  const double ahead = (yawOnly(platform_.state().pose).inverse() * target_).x();
  standoff_m_ = std::clamp(std::max(facade_.attack_distance_m, ahead - facade_.max_closing_m), facade_.min_standoff_m,
                           std::max(facade_.min_standoff_m, facade_.max_standoff_m));
  metric_servo_ = control::PiServo{facade_.position_gain_1_s, facade_.position_gain_1_s * facade_.integral_1_s, facade_.position_max_speed_m_s, facade_.damping};
  standoff_servo_ = control::PiServo{facade_.standoff_gain_1_s, facade_.standoff_gain_1_s * facade_.standoff_integral_1_s, facade_.standoff_max_speed_m_s, facade_.damping};
  confirm_servo_ = control::PiServo{facade_.standoff_gain_1_s, facade_.standoff_gain_1_s * facade_.standoff_integral_1_s, facade_.position_max_speed_m_s, facade_.damping};
  confirm_ref_.reset();
  pumped_s_ = 0;
  last_step_ = last_in_reach_ = last_command_ = now;
  commanded_.setZero();
  velocity_estimate_.setZero();
  gust_ = control::GustEstimator(facade_.gust);
  gust_pose_stamp_ = platform_.state().stamp;
  gust_paused_ = false;
  seen_from_.reset();
  indoor_hold_at_ = platform_.state().pose.translation();
  indoor_hold_ = control::PiServo{indoor_.hold_gain_1_s, indoor_.hold_gain_1_s * indoor_.hold_integral_1_s, indoor_.hold_speed_m_s};
}

Eigen::Vector3d UavWaterBehaviour::indoorHold(const Pose3& level, double dt) {
  Eigen::Vector3d off = level.linear().transpose() * (indoor_hold_at_ - level.translation());
  off.z() = 0;
  Eigen::Vector3d v = indoor_hold_(off, dt);
  v.z() = 0;
  return v;
}

double UavWaterBehaviour::standoffHold(double dt) {
  // Gusts push the UAV towards the wall too: the body x servo keeps the attack distance.
  const PlatformState s = platform_.state();
  const double ahead = (yawOnly(s.pose).inverse() * target_).x();
  return standoff_servo_(Eigen::Vector3d(ahead - standoff_m_, 0, 0), dt, bodyVelocity(s)).x();
}

void UavWaterBehaviour::command(Time now, const Eigen::Vector3d& v, double yaw_rate) {
  // The autopilot follows the command behind a first-order lag: the drops leave with that.
  const double dt = std::clamp(toSeconds(now - last_command_), 0.0, 1.0);
  last_command_ = now;
  velocity_estimate_ += (commanded_ - velocity_estimate_) * -std::expm1(-dt / facade_.autopilot_lag_s);
  commanded_ = v;
  msgs::VelocityCommand c;
  c.header.stamp = now;
  c.header.frame_id = "base_link";
  c.linear = v;
  c.yaw_rate = yaw_rate;
  platform_.sendVelocity(c);
}

TaskStep UavWaterBehaviour::step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) {
  const auto fire = view_.fire("front", target_);
  feedback.fire_in_view = fire.has_value();
  const PlatformState state = platform_.state();
  const Pose3 level = yawOnly(state.pose);
  // The target follows the fire as it is seen (along the image axes the border does not cut), so
  // its blob is still the one asked for when the goal's estimate was off by more than the gate.
  if (fire)
    if (const auto seen = view_.fireSeenInMap("front", target_)) followSeenFire(target_, *seen, *fire, level, 2);
  feedback.water_used_l = result.water_used_l = water_start_ - ext_.waterLitres();
  const double dt = toSeconds(now - last_step_);
  last_step_ = now;
  // Held, the guard flies its own commands: what the servos integrate meanwhile is the hold's
  // offset, not a gust's (wound up over a station's brake to 3 m/s, they threw default seed 18's
  // M600 into the wall when the brake lapsed), so they start over when released.
  if (state.overridden) {
    metric_servo_.reset();
    standoff_servo_.reset();
    confirm_servo_.reset();
    indoor_hold_.reset();
  }
  // The gust estimate follows every new pose, from the attack's start. Held, the drift against
  // these commands is not a gust either: it starts over from the measured velocity when released.
  if (!is_indoor_ && facade_.estimate_gust && state.stamp > gust_pose_stamp_) {
    const double since = toSeconds(state.stamp - gust_pose_stamp_);
    if (state.overridden) {
      gust_paused_ = true;
    } else if (gust_paused_) {
      gust_paused_ = false;
      gust_.restartAt(since, state.pose.translation());
      velocity_estimate_ = bodyVelocity(state);
    } else {
      gust_.update(since, level.linear() * velocity_estimate_, state.pose.translation());
    }
    gust_pose_stamp_ = state.stamp;
  }
  const int lock_frames = is_indoor_ ? indoor_.lock_frames : facade_.lock_frames;
  const char* name = is_indoor_ ? "uav_indoor_water" : "uav_facade_water";
  if (phase_ == Phase::Confirm) {
    if (fire) {
      phase_ = Phase::Centre;
      last_seen_ = now;
    } else {
      const double t = toSeconds(now - phase_start_);
      if (is_indoor_) {
        // Yaw rotations in place: left, right twice as long, back.
        const double s = indoor_.sweep_s;
        const double phase = std::fmod(t, 4 * s);
        const double rate = phase < s || phase >= 3 * s ? indoor_.sweep_rate_rad_s : -indoor_.sweep_rate_rad_s;
        command(now, indoorHold(level, dt), rate);
        if (t > 8 * s) return result.message = "uav_indoor_water: no fire seen while turning", TaskStep::Aborted;
      } else {
        // Across the wall (body y, z) the square's reference advances with its velocity and the
        // servo holds it; the attack distance (body x) has its own hold.
        const Eigen::Vector3d feed = squareManoeuvre(t, facade_.confirm_speed_m_s, facade_.confirm_leg_s, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
        confirm_ref_ = confirm_ref_ ? Eigen::Vector3d(*confirm_ref_ + level.linear() * feed * dt) : level.translation();
        const Eigen::Vector3d hold = confirm_servo_(level.linear().transpose() * (*confirm_ref_ - level.translation()), dt, bodyVelocity(state) - feed);
        command(now, Eigen::Vector3d(standoffHold(dt), feed.y() + hold.y(), feed.z() + hold.z()), 0);
        if (t > 8 * facade_.confirm_leg_s) return result.message = "uav_facade_water: no fire seen during the square manoeuvre", TaskStep::Aborted;
      }
      return TaskStep::Running;
    }
  }
  const bool done = is_indoor_ ? toSeconds(now - phase_start_) >= indoor_.eject_s
                               : pumped_s_ >= facade_.eject_s || toSeconds(now - phase_start_) >= facade_.max_attack_s;
  if (phase_ == Phase::Eject && (done || ext_.waterLitres() <= 0)) {
    ext_.pump(false);
    command(now, Eigen::Vector3d::Zero(), 0);
    return TaskStep::Succeeded;
  }
  // With the jet's miss from the view the servo runs in metres on it, at the pose's rate, and
  // holds on the target while a gust takes the fire out of view; the pump runs with the miss
  // under the tolerance and the fire in view. Facade: across and up in body y and z, the attack
  // distance held in x. Indoors (the drops fly sheltered under the slab): yaw across, climb in
  // height.
  JetFlightConditions flight{is_indoor_ ? std::nullopt : state.wind, velocity_estimate_};
  if (!is_indoor_ && facade_.estimate_gust) flight.wind = flight.wind.value_or(Eigen::Vector3d::Zero()) + gust_.gust();
  if (const auto miss = view_.jetMiss("front", target_, flight)) {
    if (fire) last_seen_ = now;
    last_in_reach_ = now;
    if (is_indoor_) {
      const double ahead = std::max(0.5, (level.inverse() * target_).x());
      command(now, indoorHold(level, dt) + Eigen::Vector3d(0, 0, clampAbs(-indoor_.climb_gain_1_s * miss->z(), indoor_.max_climb_m_s)),
              clampAbs(-indoor_.yaw_gain_1_s * miss->y() / ahead, indoor_.max_yaw_rate_rad_s));
    } else {
      const Eigen::Vector3d v = metric_servo_(-*miss, dt, bodyVelocity(state));
      command(now, Eigen::Vector3d(standoffHold(dt), v.y(), v.z()), 0);
    }
    const bool on = fire && miss->norm() < (is_indoor_ ? indoor_.pump_tolerance_m : facade_.pump_tolerance_m);
    locked_ = on ? locked_ + 1 : 0;
    if (phase_ == Phase::Centre && locked_ >= lock_frames) {
      phase_ = Phase::Eject;
      phase_start_ = now;
    }
    ext_.pump(phase_ == Phase::Eject && on);
    if (phase_ == Phase::Eject && on) pumped_s_ += dt;
    if (!fire && toSeconds(now - last_seen_) > (is_indoor_ ? indoor_.lost_s : facade_.lost_s)) {
      ext_.pump(false);
      result.message = std::string(name) + ": the fire left the image";
      return TaskStep::Aborted;
    }
    return TaskStep::Running;
  }
  if (!fire) {
    // Out of view (a gust): back to where the UAV last saw it; a zero velocity would let the gust
    // carry it on.
    Eigen::Vector3d back = Eigen::Vector3d::Zero();
    if (seen_from_) {
      const double k = facade_.standoff_gain_1_s, limit = is_indoor_ ? indoor_.max_climb_m_s : facade_.max_speed_m_s;
      const Eigen::Vector3d off = level.linear().transpose() * (*seen_from_ - level.translation());
      back = Eigen::Vector3d(is_indoor_ ? clampAbs(k * off.x(), limit) : standoffHold(dt), clampAbs(k * off.y(), limit), clampAbs(k * off.z(), limit));
    }
    command(now, back, 0);
    ext_.pump(false);
    locked_ = 0;
    if (toSeconds(now - last_seen_) > (is_indoor_ ? indoor_.lost_s : facade_.lost_s)) {
      result.message = std::string(name) + ": the fire left the image";
      return TaskStep::Aborted;
    }
    return TaskStep::Running;
  }
  last_seen_ = now;
  seen_from_ = level.translation();
  const auto zone = view_.lockOnZone("front", target_);
  if (!zone) {
    // Pushed out of the jet's reach (a gust): the attack-distance hold brings it back for a while.
    ext_.pump(false);
    locked_ = 0;
    command(now, is_indoor_ ? indoorHold(level, dt) : Eigen::Vector3d(standoffHold(dt), 0, 0), 0);
    if (toSeconds(now - last_in_reach_) <= (is_indoor_ ? indoor_.lost_s : facade_.lost_s)) return TaskStep::Running;
    result.message = std::string(name) + ": the fire is out of the jet's reach from here";
    return TaskStep::Aborted;
  }
  last_in_reach_ = now;
  const Eigen::Vector2d e = zone->center - fire->pixel;
  if (is_indoor_) {
    // Yaw centres it across; the height (z) puts it where the jet drops to at this distance.
    command(now, indoorHold(level, dt) + Eigen::Vector3d(0, 0, clampAbs(indoor_.gain_m_s_per_px * e.y(), indoor_.max_climb_m_s)),
            clampAbs(indoor_.gain_rad_s_per_px * e.x(), indoor_.max_yaw_rate_rad_s));
  } else {
    // Fire to the left (u < u0): move left (+y); fire above (v < v0): climb (+z).
    command(now, Eigen::Vector3d(standoffHold(dt), clampAbs(facade_.gain_m_s_per_px * e.x(), facade_.max_speed_m_s), clampAbs(facade_.gain_m_s_per_px * e.y(), facade_.max_speed_m_s)), 0);
  }
  locked_ = zone->contains(fire->pixel) ? locked_ + 1 : 0;
  if (phase_ == Phase::Centre && locked_ >= lock_frames) {
    phase_ = Phase::Eject;
    phase_start_ = now;
  }
  // While ejecting the pump runs whenever the fire is in the zone: gusts rarely leave it there
  // for lock_frames frames in a row again.
  ext_.pump(phase_ == Phase::Eject && locked_ >= 1);
  if (phase_ == Phase::Eject && locked_ >= 1) pumped_s_ += dt;
  return TaskStep::Running;
}

void UavWaterBehaviour::stop(FireExtinguishResult& result) {
  ext_.pump(false);
  command(platform_.state().stamp, Eigen::Vector3d::Zero(), 0);
  result.water_used_l = water_start_ - ext_.waterLitres();
}

// ---- UAV blanket ---------------------------------------------------------------------------------

std::string UavBlanketBehaviour::check(const FireExtinguishGoal&) {
  if (!platform_.isUav()) return "FireExtinguish: this robot does not fly";
  if (!platform_.state().airborne) return "FireExtinguish: not airborne";
  return {};
}

void UavBlanketBehaviour::start(const FireExtinguishGoal& goal, Time now) {
  goal_ = goal;
  target_ = goal.fire_position;
  phase_ = Phase::Confirm;
  phase_start_ = last_seen_ = now;
  seen_during_pass_ = false;
  passes_ = 1;
  placing_ = false;
  servo_ = control::PiServo{p_.position_gain_1_s, p_.position_gain_1_s * p_.integral_1_s, p_.position_max_speed_m_s, p_.damping};
  last_step_ = now;
}

void UavBlanketBehaviour::command(Time now, const Eigen::Vector3d& v) {
  msgs::VelocityCommand c;
  c.header.stamp = now;
  c.header.frame_id = "base_link";
  c.linear = v;
  platform_.sendVelocity(c);
}

TaskStep UavBlanketBehaviour::step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) {
  const auto fire = view_.fire("nadir", target_);
  feedback.fire_in_view = fire.has_value();
  const double t = toSeconds(now - phase_start_);
  auto next = [&](Phase p) {
    phase_ = p;
    phase_start_ = now;
    along_ref_.reset();
  };
  // Nadir image: the top (v < cy) is ahead (+x), the left (u < cx) is +y.
  // The target starts at the goal's estimate and follows the fire as the frames place it in the
  // map: the estimate can be a metre off, and from the release height a metre is out of the nadir
  // camera's view, where the target's blob is lost. Out of view (a gust) the servo holds the UAV
  // over the target; along an image axis the border cuts (the centroid pulled towards the UAV)
  // the target stays where it is.
  const PlatformState state = platform_.state();
  if (state.overridden) servo_.reset();  // the hold's offset is not the gust's (UavWaterBehaviour::step)
  const Pose3 level = yawOnly(state.pose);
  const auto seen = fire ? view_.fireSeenInMap("nadir", target_) : std::nullopt;
  if (seen) {
    followSeenFire(target_, Eigen::Vector3d(seen->x(), seen->y(), target_.z()), *fire, level, 0);
    placing_ = true;
  }
  const Eigen::Vector3d offset = level.linear().transpose() * (target_ - level.translation());
  // The fire from where the sheet hangs: what the pass and the drop are about. With the station's
  // wind the sheet is aimed upwind of the fire by the drift its fall will add.
  Eigen::Vector3d from_sheet = offset - p_.gripper_offset;
  if (state.wind && p_.wind_drift_s > 0)
    from_sheet -= level.linear().transpose() * Eigen::Vector3d(p_.wind_drift_s * state.wind->x(), p_.wind_drift_s * state.wind->y(), 0);
  const bool placed = seen.has_value() || !fire;  // a view that cannot place frames: the pixel servo
  const double dt = toSeconds(now - last_step_);
  last_step_ = now;
  const bool along_pass = phase_ == Phase::BackOff || phase_ == Phase::Unrolled || phase_ == Phase::Pass;
  double along_error = 0;  // how far the sheet is behind the pass's schedule
  // The servo damps the drift from the pass's own speed along body x (horizontal only).
  Eigen::Vector3d drift = bodyVelocity(state);
  drift.z() = 0;
  if (along_pass && placed) {
    const double rate = phase_ == Phase::BackOff ? p_.pass_speed_m_s : phase_ == Phase::Pass ? -p_.pass_speed_m_s : 0.0;
    drift.x() += rate;
    along_ref_ = along_ref_ ? *along_ref_ + rate * dt : from_sheet.x();
    along_error = from_sheet.x() - *along_ref_;
  }
  // Over the fire (confirm to descend) the servo centres the body; backing off and passing it
  // keeps the sheet on the pass line and on schedule.
  const Eigen::Vector3d pi = !placed || phase_ == Phase::Climb ? Eigen::Vector3d::Zero()
                             : along_pass ? servo_(Eigen::Vector3d(along_error, from_sheet.y(), 0), dt, drift)
                                          : servo_(Eigen::Vector3d(offset.x(), offset.y(), 0), dt, drift);
  const double dz = goal_.fire_position.z() + p_.release_height_m - state.pose.translation().z();
  // The velocity that centres the UAV over the fire, and whether it is centred.
  auto centring = [&]() -> std::pair<Eigen::Vector3d, bool> {
    if (placed) return {Eigen::Vector3d(pi.x(), pi.y(), 0), fire && offset.head<2>().norm() < p_.centre_tolerance_m};
    const Eigen::Vector2d e = image_centre_ - fire->pixel;
    return {Eigen::Vector3d(clampAbs(p_.gain_m_s_per_px * e.y(), p_.max_speed_m_s), clampAbs(p_.gain_m_s_per_px * e.x(), p_.max_speed_m_s), 0),
            e.norm() < p_.centre_tolerance_px};
  };
  switch (phase_) {
    case Phase::Confirm:
      if (fire) {
        next(Phase::Centre);
        return TaskStep::Running;
      }
      command(now, squareManoeuvre(t, p_.confirm_speed_m_s, p_.confirm_leg_s, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
      if (t > 8 * p_.confirm_leg_s) return result.message = "uav_blanket: no fire seen during the confirmation manoeuvre", TaskStep::Aborted;
      return TaskStep::Running;
    case Phase::Centre: {
      if (fire) last_seen_ = now;
      if (toSeconds(now - last_seen_) > p_.lost_centring_s) {
        command(now, Eigen::Vector3d::Zero());
        return result.message = "uav_blanket: the fire left the image while centring", TaskStep::Aborted;
      }
      const auto [v, centred] = centring();
      command(now, fire || placed ? v : Eigen::Vector3d::Zero());
      if (centred) next(Phase::Descend);
      return TaskStep::Running;
    }
    case Phase::Descend: {
      if (fire) last_seen_ = now;
      // Placed in the map, the servo holds over the estimate while the fire is out of view.
      if (toSeconds(now - last_seen_) > (placing_ ? p_.lost_centring_s : p_.lost_descending_s)) {
        command(now, Eigen::Vector3d::Zero());
        return result.message = "uav_blanket: the fire left the image while descending", TaskStep::Aborted;
      }
      Eigen::Vector3d v = fire || placed ? centring().first : Eigen::Vector3d::Zero();
      v.z() = clampAbs(dz, p_.max_speed_m_s);
      command(now, v);
      if (std::abs(dz) < 0.15) next(Phase::BackOff);
      return TaskStep::Running;
    }
    case Phase::BackOff:
      // Backwards until the fire is back_off_m ahead (a pixel servo: until it leaves the image
      // over the top edge), then unroll; across and in height the servo holds the line over it.
      if (placed ? from_sheet.x() < p_.back_off_m : fire.has_value()) {
        command(now, Eigen::Vector3d(-p_.pass_speed_m_s + pi.x(), pi.y(), clampAbs(dz, p_.max_speed_m_s)));
        return TaskStep::Running;
      }
      command(now, Eigen::Vector3d::Zero());
      ext_.magnets(msgs::MagnetCommand::Group::Rolling, false);
      next(Phase::Unrolled);
      return TaskStep::Running;
    case Phase::Unrolled:
      // A moment for the blanket to hang, then forward over the fire.
      command(now, Eigen::Vector3d(pi.x(), pi.y(), clampAbs(dz, p_.max_speed_m_s)));
      if (t > 1.0) next(Phase::Pass);
      return TaskStep::Running;
    case Phase::Pass:
      command(now, Eigen::Vector3d(p_.pass_speed_m_s + pi.x(), pi.y(), clampAbs(dz, p_.max_speed_m_s)));
      if (fire) seen_during_pass_ = true;
      // Placed in the map, the release waits for the fire to be drop_ahead_m ahead (the sheet keeps
      // the pass speed as it falls); a pixel servo releases once the fire has passed out of view.
      // Off to the side at the release point (a gust): back off and pass again, a few times.
      if (placed && from_sheet.x() <= p_.drop_ahead_m && std::abs(from_sheet.y()) > p_.drop_tolerance_m && passes_ < p_.max_passes) {
        ++passes_;
        next(Phase::BackOff);
        return TaskStep::Running;
      }
      if (placed ? from_sheet.x() <= p_.drop_ahead_m : seen_during_pass_ && !fire) {
        ext_.magnets(msgs::MagnetCommand::Group::Dropping, false);
        next(Phase::Climb);
      } else if (t > 20) {
        ext_.magnets(msgs::MagnetCommand::Group::Dropping, false);
        result.message = "uav_blanket: the fire was not seen again while passing over it; dropped anyway";
        next(Phase::Climb);
      }
      return TaskStep::Running;
    case Phase::Climb:
      command(now, Eigen::Vector3d(0, 0, p_.climb_speed_m_s));
      if (t >= p_.climb_s) {
        command(now, Eigen::Vector3d::Zero());
        return TaskStep::Succeeded;
      }
      return TaskStep::Running;
  }
  return TaskStep::Running;
}

void UavBlanketBehaviour::stop(FireExtinguishResult& result) {
  command(platform_.state().stamp, Eigen::Vector3d::Zero());
  result.message = "blanket manoeuvre stopped";
}

}  // namespace brigade::tasks
