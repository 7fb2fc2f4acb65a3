#include "brigade/tasks/extinguish_behaviours.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace brigade::tasks {

namespace {
double clampAbs(double v, double limit) { return std::clamp(v, -limit, limit); }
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

void UgvWaterBehaviour::start(const FireExtinguishGoal&, Time now) {
  phase_ = Phase::Scan;
  scan_index_ = 0;
  locked_ = 0;
  phase_start_ = now;
  water_start_ = ext_.waterLitres();
  ext_.pump(false);
}

TaskStep UgvWaterBehaviour::step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) {
  const auto fire = view_.fire("pan_tilt");
  const auto joints = ext_.panTiltState();
  feedback.fire_in_view = fire.has_value();
  feedback.water_used_l = result.water_used_l = water_start_ - ext_.waterLitres();
  msgs::PanTiltCommand cmd;
  cmd.header.stamp = now;
  switch (phase_) {
    case Phase::Scan: {
      if (fire) {
        phase_ = Phase::Centre;
        phase_start_ = now;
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
    case Phase::Centre:
    case Phase::Eject:
      break;
  }
  if (phase_ == Phase::Centre) {
    if (!fire) {
      locked_ = 0;
      if (toSeconds(now - phase_start_) > 5.0) {
        result.message = "ugv_water: the fire left the image while centring";
        return TaskStep::Aborted;
      }
      return TaskStep::Running;
    }
    phase_start_ = now;
    const Eigen::Vector2d e = p_.zone.center - fire->pixel;
    cmd.mode = msgs::PanTiltCommand::Mode::Velocity;
    cmd.pan = clampAbs(p_.gain_rad_s_per_px * e.x(), p_.max_rate_rad_s);    // fire to the left: pan left
    cmd.tilt = clampAbs(-p_.gain_rad_s_per_px * e.y(), p_.max_rate_rad_s);  // fire below: tilt down
    ext_.panTilt(cmd);
    locked_ = p_.zone.contains(fire->pixel) ? locked_ + 1 : 0;
    if (locked_ >= p_.lock_frames && joints) {
      phase_ = Phase::Eject;
      phase_start_ = now;
      locked_angles_ = Eigen::Vector2d(joints->pan, joints->tilt);
      ext_.pump(true);
    }
    return TaskStep::Running;
  }
  // Eject with a cross-shaped movement around the locked angles.
  const double t = toSeconds(now - phase_start_);
  if (t >= p_.eject_s || ext_.waterLitres() <= 0) {
    ext_.pump(false);
    return TaskStep::Succeeded;
  }
  static const Eigen::Vector2d cross[] = {{0, 0}, {1, 0}, {0, 0}, {-1, 0}, {0, 0}, {0, 1}, {0, 0}, {0, -1}};
  const auto k = static_cast<std::size_t>(t / p_.cross_step_s) % 8;
  cmd.mode = msgs::PanTiltCommand::Mode::Position;
  cmd.pan = locked_angles_.x() + p_.cross_amplitude_rad * cross[k].x();
  cmd.tilt = locked_angles_.y() + p_.cross_amplitude_rad * cross[k].y();
  ext_.panTilt(cmd);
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

void UavWaterBehaviour::start(const FireExtinguishGoal&, Time now) {
  phase_ = Phase::Confirm;
  phase_start_ = last_seen_ = now;
  locked_ = 0;
  water_start_ = ext_.waterLitres();
  ext_.pump(false);
}

void UavWaterBehaviour::command(Time now, const Eigen::Vector3d& v, double yaw_rate) {
  msgs::VelocityCommand c;
  c.header.stamp = now;
  c.header.frame_id = "base_link";
  c.linear = v;
  c.yaw_rate = yaw_rate;
  platform_.sendVelocity(c);
}

TaskStep UavWaterBehaviour::step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) {
  const auto fire = view_.fire("front");
  feedback.fire_in_view = fire.has_value();
  feedback.water_used_l = result.water_used_l = water_start_ - ext_.waterLitres();
  const LockOnZone& zone = is_indoor_ ? indoor_.zone : facade_.zone;
  const int lock_frames = is_indoor_ ? indoor_.lock_frames : facade_.lock_frames;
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
        command(now, Eigen::Vector3d::Zero(), rate);
        if (t > 8 * s) return result.message = "uav_indoor_water: no fire seen while turning", TaskStep::Aborted;
      } else {
        command(now, squareManoeuvre(t, facade_.confirm_speed_m_s, facade_.confirm_leg_s, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()), 0);
        if (t > 8 * facade_.confirm_leg_s) return result.message = "uav_facade_water: no fire seen during the square manoeuvre", TaskStep::Aborted;
      }
      return TaskStep::Running;
    }
  }
  if (!fire) {
    command(now, Eigen::Vector3d::Zero(), 0);
    locked_ = 0;
    if (toSeconds(now - last_seen_) > (is_indoor_ ? indoor_.lost_s : facade_.lost_s)) {
      ext_.pump(false);
      result.message = "the fire left the image";
      return TaskStep::Aborted;
    }
    return TaskStep::Running;
  }
  last_seen_ = now;
  const Eigen::Vector2d e = zone.center - fire->pixel;
  if (is_indoor_) {
    command(now, Eigen::Vector3d::Zero(), clampAbs(indoor_.gain_rad_s_per_px * e.x(), indoor_.max_yaw_rate_rad_s));
  } else {
    // Fire to the left (u < u0): move left (+y); fire above (v < v0): climb (+z).
    command(now, Eigen::Vector3d(0, clampAbs(facade_.gain_m_s_per_px * e.x(), facade_.max_speed_m_s), clampAbs(facade_.gain_m_s_per_px * e.y(), facade_.max_speed_m_s)), 0);
  }
  locked_ = zone.contains(fire->pixel) ? locked_ + 1 : 0;
  if (phase_ == Phase::Centre && locked_ >= lock_frames) {
    phase_ = Phase::Eject;
    phase_start_ = now;
    ext_.pump(true);
  }
  if (phase_ == Phase::Eject && (toSeconds(now - phase_start_) >= (is_indoor_ ? indoor_.eject_s : facade_.eject_s) || ext_.waterLitres() <= 0)) {
    ext_.pump(false);
    command(now, Eigen::Vector3d::Zero(), 0);
    return TaskStep::Succeeded;
  }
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
  phase_ = Phase::Confirm;
  phase_start_ = now;
  seen_during_pass_ = false;
}

void UavBlanketBehaviour::command(Time now, const Eigen::Vector3d& v) {
  msgs::VelocityCommand c;
  c.header.stamp = now;
  c.header.frame_id = "base_link";
  c.linear = v;
  platform_.sendVelocity(c);
}

TaskStep UavBlanketBehaviour::step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) {
  const auto fire = view_.fire("nadir");
  feedback.fire_in_view = fire.has_value();
  const double t = toSeconds(now - phase_start_);
  auto next = [&](Phase p) {
    phase_ = p;
    phase_start_ = now;
  };
  // Nadir image: the top (v < cy) is ahead (+x), the left (u < cx) is +y.
  auto centring = [&](const FireInImage& f) {
    const Eigen::Vector2d e = image_centre_ - f.pixel;
    return Eigen::Vector3d(clampAbs(p_.gain_m_s_per_px * e.y(), p_.max_speed_m_s), clampAbs(p_.gain_m_s_per_px * e.x(), p_.max_speed_m_s), 0);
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
    case Phase::Centre:
      if (!fire) {
        command(now, Eigen::Vector3d::Zero());
        if (t > 5) return result.message = "uav_blanket: the fire left the image while centring", TaskStep::Aborted;
        return TaskStep::Running;
      }
      phase_start_ = now;
      command(now, centring(*fire));
      if ((fire->pixel - image_centre_).norm() < p_.centre_tolerance_px) next(Phase::Descend);
      return TaskStep::Running;
    case Phase::Descend: {
      const double dz = goal_.fire_position.z() + p_.release_height_m - platform_.state().pose.translation().z();
      Eigen::Vector3d v = fire ? centring(*fire) : Eigen::Vector3d::Zero();
      v.z() = clampAbs(dz, p_.max_speed_m_s);
      command(now, v);
      if (std::abs(dz) < 0.15) next(Phase::BackOff);
      return TaskStep::Running;
    }
    case Phase::BackOff:
      // Backwards until the fire leaves the image (over the top edge), then unroll.
      if (fire) {
        command(now, Eigen::Vector3d(-p_.pass_speed_m_s, 0, 0));
        return TaskStep::Running;
      }
      command(now, Eigen::Vector3d::Zero());
      ext_.magnets(msgs::MagnetCommand::Group::Rolling, false);
      next(Phase::Unrolled);
      return TaskStep::Running;
    case Phase::Unrolled:
      // A moment for the blanket to hang, then forward over the fire.
      command(now, Eigen::Vector3d::Zero());
      if (t > 1.0) next(Phase::Pass);
      return TaskStep::Running;
    case Phase::Pass:
      command(now, Eigen::Vector3d(p_.pass_speed_m_s, 0, 0));
      if (fire) seen_during_pass_ = true;
      if (seen_during_pass_ && !fire) {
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
