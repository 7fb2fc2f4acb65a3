#include "brigade/tasks/motion_tasks.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "brigade/core/angles.hpp"
#include "brigade/core/clock.hpp"
#include "brigade/core/polyline.hpp"

namespace brigade::tasks {

namespace {
msgs::VelocityCommand stopCommand(Time now) {
  msgs::VelocityCommand c;
  c.header.stamp = now;
  c.header.frame_id = "map";
  return c;
}
}  // namespace

// ---- TakeOff -------------------------------------------------------------------------------------

std::string TakeOffTask::check(const TakeOffGoal& goal) {
  if (!platform_.isUav()) return "TakeOff: this robot does not fly";
  if (!(goal.height_m > 0.5 && goal.height_m <= 30)) return fmt::format("TakeOff: height {} m is outside (0.5, 30] m", goal.height_m);
  const PlatformState s = platform_.state();
  if (!s.localized) return "TakeOff: not ready: no pose estimate yet";
  if (s.airborne) return "TakeOff: already airborne";
  return {};
}

void TakeOffTask::start(const TakeOffGoal& goal, Time now) {
  const PlatformState s = platform_.state();
  ground_z_ = s.pose.translation().z();
  target_z_ = ground_z_ + goal.height_m;
  started_ = now;
  commanded_climb_ = false;
  platform_.sendFlightMode(msgs::FlightModeCommand::Action::TakeOff);
}

TaskStep TakeOffTask::step(Time now, TakeOffFeedback& feedback, TakeOffResult& result) {
  const PlatformState s = platform_.state();
  const double z = s.pose.translation().z();
  feedback.height_m = result.height_m = z - ground_z_;
  if (toSeconds(now - started_) > params_.takeoff_timeout_s) {
    platform_.sendVelocity(stopCommand(now));
    result.message = fmt::format("TakeOff: {:.1f} m of {:.1f} m after {:.0f} s", z - ground_z_, target_z_ - ground_z_, params_.takeoff_timeout_s);
    return TaskStep::Aborted;
  }
  if (!s.airborne) return TaskStep::Running;  // the autopilot's own take-off first
  if (std::abs(target_z_ - z) < params_.takeoff_tolerance_m) {
    platform_.sendVelocity(stopCommand(now));
    return TaskStep::Succeeded;
  }
  msgs::VelocityCommand c = stopCommand(now);
  c.linear.z() = std::clamp(target_z_ - z, -1.0, 1.0);
  platform_.sendVelocity(c);
  commanded_climb_ = true;
  return TaskStep::Running;
}

void TakeOffTask::stop(TakeOffResult& result) {
  const PlatformState s = platform_.state();
  result.height_m = s.pose.translation().z() - ground_z_;
  platform_.sendVelocity(stopCommand(s.stamp));
}

// ---- Land ----------------------------------------------------------------------------------------

std::string LandTask::check(const LandGoal&) {
  if (!platform_.isUav()) return "Land: this robot does not fly";
  if (!platform_.state().airborne) return "Land: already on the ground";
  return {};
}

void LandTask::start(const LandGoal&, Time now) {
  started_ = now;
  platform_.sendVelocity(stopCommand(now));
  platform_.sendFlightMode(msgs::FlightModeCommand::Action::Land);
}

TaskStep LandTask::step(Time now, LandFeedback& feedback, LandResult& result) {
  const PlatformState s = platform_.state();
  feedback.height_m = s.pose.translation().z();
  if (!s.airborne) return TaskStep::Succeeded;
  if (toSeconds(now - started_) > params_.land_timeout_s) {
    result.message = fmt::format("Land: still airborne after {:.0f} s", params_.land_timeout_s);
    return TaskStep::Aborted;
  }
  return TaskStep::Running;
}

void LandTask::stop(LandResult& result) { result.message = "landing cannot be undone; the autopilot goes on"; }

// ---- GoToGoal ------------------------------------------------------------------------------------

GoToGoalTask::GoToGoalTask(Platform& platform, planning::GlobalPlanner& planner, control::UavTrackerParams uav, control::PurePursuitParams ugv,
                           MotionTaskParams params)
    : platform_(platform), planner_(planner), uav_(uav), ugv_(ugv), params_(params) {}

void GoToGoalTask::useLocalPlanner(planning::LocalPlanner& local, comm::ComputeStage& compute, LocalPlanningParams params) {
  local_ = &local;
  compute_ = &compute;
  local_params_ = params;
}

std::string GoToGoalTask::check(const GoToGoalGoal& goal) {
  const PlatformState s = platform_.state();
  if (!s.localized) return "GoToGoal: not ready: no pose estimate yet";
  if (platform_.isUav() && !s.airborne) return "GoToGoal: not airborne (take off first)";
  if (!goal.waypoint.allFinite()) return "GoToGoal: the waypoint is not finite";
  Eigen::Vector3d to = goal.waypoint;
  if (!platform_.isUav()) to.z() = s.pose.translation().z();
  if (goal.straight_clearance_m && !platform_.isUav()) return "GoToGoal: a straight line without planning is for UAVs";
  if (goal.straight_clearance_m) {
    checked_moved_ = false;
    checked_target_ = to;
    if (goal.straight_from && !goal.straight_from->allFinite()) return "GoToGoal: the straight line's start is not finite";
    return checkStraight(goal.straight_from.value_or(s.pose.translation()), to, *goal.straight_clearance_m);
  }
  // A goal inside inflated space (an attack point 2.5 m from a facade, for a robot whose margin
  // is wider) goes to the nearest free cell: flying to it as given means flying into the wall.
  checked_moved_ = false;
  const map::NavGrid& grid = planner_.grid();
  const auto& geo = grid.geometry();
  Eigen::Vector3d probe = to;
  if (grid.is2D()) probe.z() = geo.origin.z() + 0.5 * geo.resolution;
  if (geo.contains(probe) && grid.blocked(geo.cellOf(probe))) {
    Eigen::Vector3i cell;
    bool moved = false;
    if (!planning::nearestFreeCell(grid, to, params_.goal_free_radius_m, cell, moved))
      return fmt::format("GoToGoal: no path: the goal ({:.2f}, {:.2f}, {:.2f}) is inside an (inflated) obstacle with no free cell within {} m",
                         to.x(), to.y(), to.z(), params_.goal_free_radius_m);
    Eigen::Vector3d free = geo.centerOf(cell);
    if (grid.is2D()) free.z() = to.z();
    to = free;
    checked_moved_ = true;
  }
  checked_target_ = to;
  planned_ = planner_.plan(s.pose.translation(), to);
  if (!planned_.found) return "GoToGoal: no path: " + planned_.failure;
  return {};
}

std::string GoToGoalTask::checkStraight(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double clearance_m) {
  // Clearances are between cell centres: sampled every half cell, the line's worst is within
  // a quarter cell of the truth.
  const map::NavGrid& grid = planner_.grid();
  const auto& geo = grid.geometry();
  const double length = (to - from).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * geo.resolution))));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d q = from + (to - from) * (static_cast<double>(i) / steps);
    const Eigen::Vector3i c = geo.cellOf(q);
    if (!geo.contains(c)) return fmt::format("GoToGoal: the straight line to ({:.2f}, {:.2f}, {:.2f}) leaves the map at ({:.2f}, {:.2f}, {:.2f})", to.x(), to.y(), to.z(), q.x(), q.y(), q.z());
    if (const double free = grid.clearance(c); free < clearance_m)
      return fmt::format("GoToGoal: the straight line to ({:.2f}, {:.2f}, {:.2f}) passes {:.2f} m from an obstacle at ({:.2f}, {:.2f}, {:.2f}), less than its clearance {:.2f} m",
                         to.x(), to.y(), to.z(), free, q.x(), q.y(), q.z(), clearance_m);
  }
  planned_ = {};
  planned_.found = true;
  planned_.points = {from, to};
  planned_.length_m = length;
  planned_.start = from;
  planned_.goal = to;
  return {};
}

void GoToGoalTask::track(std::vector<Eigen::Vector3d> path) {
  tracked_ = path;
  if (platform_.isUav()) uav_.setPath(std::move(path), goal_.yaw, goal_.hold_yaw);
  else ugv_.setPath(std::move(path));
}

void GoToGoalTask::start(const GoToGoalGoal& goal, Time now) {
  goal_ = goal;
  target_ = checked_target_;
  target_moved_ = checked_moved_;
  global_path_ = planned_.points;
  if (platform_.isUav()) {
    uav_.setSpeedLimit(goal.max_speed_m_s);
    uav_.resetIntegral();
  }
  track(global_path_);
  last_step_ = last_progress_ = next_local_ = now;
  last_position_ = platform_.state().pose.translation();
  best_remaining_ = planned_.length_m;
  travelled_ = 0;
  local_failures_ = 0;
  arrived_.reset();
  hold_servo_ = control::PiServo{params_.yaw_hold_gain_1_s, params_.yaw_hold_gain_1_s * params_.yaw_hold_integral_1_s, params_.yaw_hold_speed_m_s};
  line_servo_ = control::PiServo{params_.line_gain_1_s, params_.line_gain_1_s * params_.line_integral_1_s, params_.line_speed_m_s, params_.line_damping};
  line_committed_ = false;
  line_calm_since_.reset();
  // Results of re-plans for the previous goal are dropped when they arrive.
  ++local_state_->generation;
  local_state_->in_flight = false;
  local_state_->ready.reset();
}

void GoToGoalTask::applyLocal(const planning::LocalPlan& plan, const Eigen::Vector3d& p) {
  if (plan.global_path_blocked) ++local_stats_.blocked_global_paths;
  if (plan.found && plan.path.size() >= 2) {
    ++local_stats_.found;
    local_failures_ = 0;
    // The local path to the look-ahead point, then the rest of the global path: the tracker
    // still slows down for the goal only, and keeps going if the next re-plan is late.
    std::vector<Eigen::Vector3d> path = plan.path;
    if (!plan.goal_is_final) {
      const PathPosition joint = closestOnPath(global_path_, plan.local_goal, 0, !platform_.isUav());
      for (std::size_t i = joint.segment + 1; i < global_path_.size(); ++i) path.push_back(global_path_[i]);
    }
    if (!platform_.isUav())
      for (auto& q : path) q.z() = p.z();
    track(std::move(path));
    return;
  }
  ++local_stats_.failed;
  if (!plan.replan_global || ++local_failures_ < local_params_.failures_before_global_replan) return;
  // The local planner asks for a global re-plan: from here, on the prior map.
  local_failures_ = 0;
  ++local_stats_.global_replans;
  Eigen::Vector3d to = target_;
  if (!platform_.isUav()) to.z() = p.z();
  const planning::PlannedPath again = planner_.plan(p, to);
  if (!again.found) return;  // keep the path it has (free on the prior map)
  global_path_ = again.points;
  track(global_path_);
}

void GoToGoalTask::stepLocal(Time now, const Eigen::Vector3d& p) {
  auto& state = *local_state_;
  if (state.ready) {
    const planning::LocalPlan plan = std::move(*state.ready);
    state.ready.reset();
    applyLocal(plan, p);
  }
  if (state.in_flight || now < next_local_) return;
  next_local_ = now + std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / local_params_.rate_hz));
  // The plan is computed now, on the scans received so far, and used when the onboard computer
  // would have finished it (the ComputeStage's latency; jobs queue behind each other).
  Stopwatch clock;
  planning::LocalPlan plan = local_->plan(p, global_path_);
  local_stats_.wall_ms += clock.seconds() * 1e3;
  ++local_stats_.plans;
  state.in_flight = true;
  compute_->runWhenDone([weak = std::weak_ptr<LocalState>(local_state_), generation = state.generation, plan = std::move(plan)]() mutable {
    const auto shared = weak.lock();
    if (!shared || shared->generation != generation) return;
    shared->in_flight = false;
    shared->ready = std::move(plan);
  });
}

msgs::VelocityCommand GoToGoalTask::straightCommand(const PlatformState& s, double dt, Time now) {
  const Eigen::Vector3d p = s.pose.translation();
  const Eigen::Vector3d from = global_path_.front(), to = global_path_.back();
  const Eigen::Vector3d axis = (to - from).normalized();
  const double remaining = std::max(0.0, axis.dot(to - p));
  // Along: the speed limit, slowing to the goal as the tracker's profile would; across: PI.
  const control::UavTrackerParams& tp = uav_.params();
  const double limit = goal_.max_speed_m_s.value_or(tp.max_horizontal_m_s);
  const Eigen::Vector3d on_line = from + axis * std::max(0.0, axis.dot(p - from));
  // On the line first: it advances once it has held the line within line_capture_m for
  // line_calm_s (a lull: gusts change over seconds), and then does not stop half-way (in a
  // window) because a gust came. Until then it holds the line's start.
  const bool calm = (on_line - p).norm() < params_.line_capture_m;
  // Held by the station on the way (the guard lets a UAV in a window go on): back out the way it
  // came, to the line's start, and start over once released (default seed 11: an M210 held in
  // the window for the M600 attacking a facade below it met the jamb).
  if (s.held) {
    line_committed_ = false;
    line_calm_since_.reset();
  }
  if (s.overridden) line_servo_.reset();  // what it integrates meanwhile is the hold's offset (see step())
  if (!line_committed_ && !s.held) {
    if (!calm) line_calm_since_.reset();
    else if (!line_calm_since_) line_calm_since_ = now;
    line_committed_ = line_calm_since_ && toSeconds(now - *line_calm_since_) >= params_.line_calm_s;
    // What the hold integrated along the line would push it on or back: only the part across stays.
    if (line_committed_) line_servo_.integral -= axis * axis.dot(line_servo_.integral);
  }
  const Eigen::Vector3d velocity = s.velocity.value_or(Eigen::Vector3d::Zero());
  Eigen::Vector3d across = line_committed_ ? line_servo_(on_line - p, dt, velocity - axis * axis.dot(velocity))
                                           : line_servo_(from - p, dt, velocity);
  // Back to the start no faster than along the line.
  if (!line_committed_) {
    const double along_servo = axis.dot(across);
    across += axis * (std::clamp(along_servo, -limit, limit) - along_servo);
  }
  const double along = line_committed_ ? std::min({limit, tp.gain_1_s * remaining, std::sqrt(2.0 * tp.max_acceleration_m_s2 * remaining)}) : 0.0;
  msgs::VelocityCommand c = stopCommand(now);
  c.linear = along * axis + across;
  const double yaw = goal_.yaw.value_or(std::atan2(axis.y(), axis.x()));
  c.yaw_rate = std::clamp(tp.yaw_gain * angleDifference(yaw, yawOf(s.pose)), -tp.max_yaw_rate_rad_s, tp.max_yaw_rate_rad_s);
  return c;
}

TaskStep GoToGoalTask::step(Time now, GoToGoalFeedback& feedback, GoToGoalResult& result) {
  const PlatformState s = platform_.state();
  const Eigen::Vector3d p = s.pose.translation();
  travelled_ += (p - last_position_).norm();
  last_position_ = p;
  const double dt = std::max(1e-3, toSeconds(now - last_step_));
  last_step_ = now;
  if (local_ && compute_ && local_params_.enabled && !goal_.straight_clearance_m) stepLocal(now, p);
  // Held, the guard flies other commands: the offset from the path (or from a window's line) is
  // the hold's, not a gust's. Integrated over a hold, it threw M210s released beside the tower's
  // windows into the wall (default seeds 12 and 18: the line servo asked for 2 m/s down).
  if (s.overridden && platform_.isUav()) {
    uav_.resetIntegral();
    hold_servo_.reset();
  }
  const control::TrackerOutput out = platform_.isUav() ? uav_.compute(s.pose, dt, now) : ugv_.compute(s.pose, now);
  Eigen::Vector3d to_goal = target_ - p;
  if (!platform_.isUav()) to_goal.z() = 0;
  const double remaining = to_goal.norm();
  feedback.position = result.position = p;
  feedback.remaining_m = remaining;
  feedback.goal = target_;
  feedback.goal_moved = target_moved_;
  result.travelled_m = travelled_;
  if (out.status == control::TrackingStatus::GoalReached || remaining < goal_.tolerance_m || arrived_) {
    // A requested heading is part of the goal: the task after it (a facade attack's square
    // manoeuvre, in body axes) assumes the nose points at the wall. Once there, it turns in place
    // holding the goal, even when a gust pushes it back out of the tolerance (the tracker would
    // face the way back instead).
    if (goal_.yaw && std::abs(angleDifference(*goal_.yaw, yawOf(s.pose))) > params_.yaw_tolerance_rad) {
      if (!arrived_) arrived_ = now;
      if (!platform_.isUav() && toSeconds(now - *arrived_) < params_.yaw_timeout_s) {
        // A skid-steered UGV turns in place (its camera and hose face the way it points).
        const control::PurePursuitParams& pp = ugv_.params();
        msgs::VelocityCommand c = stopCommand(now);
        c.yaw_rate = std::clamp(pp.heading_gain * angleDifference(*goal_.yaw, yawOf(s.pose)), -pp.max_yaw_rate_rad_s, pp.max_yaw_rate_rad_s);
        platform_.sendVelocity(c);
        return TaskStep::Running;
      }
      if (platform_.isUav() && toSeconds(now - *arrived_) < params_.yaw_timeout_s) {
        // Hold the goal (not the tracker's pull along the path, which faces the travel) and turn.
        const control::UavTrackerParams& tp = uav_.params();
        msgs::VelocityCommand c = stopCommand(now);
        c.linear = hold_servo_(target_ - p, dt);
        c.yaw_rate = std::clamp(tp.yaw_gain * angleDifference(*goal_.yaw, yawOf(s.pose)), -tp.max_yaw_rate_rad_s, tp.max_yaw_rate_rad_s);
        platform_.sendVelocity(c);
        return TaskStep::Running;
      }
    }
    platform_.sendVelocity(stopCommand(now));
    if (target_moved_)
      result.message = fmt::format("GoToGoal: the waypoint ({:.2f}, {:.2f}, {:.2f}) was inside inflated space; went to the nearest free point ({:.2f}, {:.2f}, {:.2f})",
                                   goal_.waypoint.x(), goal_.waypoint.y(), goal_.waypoint.z(), target_.x(), target_.y(), target_.z());
    return TaskStep::Succeeded;
  }
  if (s.held) last_progress_ = now;  // the station holds it: waiting is not a stall
  if (remaining < best_remaining_ - 0.2) {
    best_remaining_ = remaining;
    last_progress_ = now;
  } else if (toSeconds(now - last_progress_) > params_.stall_timeout_s) {
    platform_.sendVelocity(stopCommand(now));
    result.message = fmt::format("GoToGoal: no progress for {:.0f} s, {:.1f} m from the goal", params_.stall_timeout_s, remaining);
    return TaskStep::Aborted;
  }
  platform_.sendVelocity(goal_.straight_clearance_m && platform_.isUav() ? straightCommand(s, dt, now) : out.command);
  return TaskStep::Running;
}

void GoToGoalTask::stop(GoToGoalResult& result) {
  const PlatformState s = platform_.state();
  result.position = s.pose.translation();
  result.travelled_m = travelled_;
  ++local_state_->generation;  // a re-plan still computing is for a goal that is over
  local_state_->in_flight = false;
  local_state_->ready.reset();
  platform_.sendVelocity(stopCommand(s.stamp));
}

// ---- FollowPath ----------------------------------------------------------------------------------

std::string FollowPathTask::check(const FollowPathGoal& goal) {
  if (goal.waypoints.empty()) return "FollowPath: no waypoints";
  GoToGoalGoal first;
  first.waypoint = goal.waypoints.front();
  first.tolerance_m = goal.tolerance_m;
  return go_to_.check(first);
}

bool FollowPathTask::startLeg(Time now, std::string& why) {
  GoToGoalGoal g;
  g.waypoint = goal_.waypoints[next_];
  g.tolerance_m = goal_.tolerance_m;
  g.yaw = goal_.yaw;
  g.hold_yaw = goal_.yaw.has_value() && next_ > 0;  // the way to the first waypoint is an approach
  if (next_ > 0) g.max_speed_m_s = goal_.max_speed_m_s;
  why = go_to_.check(g);
  if (!why.empty()) return false;
  go_to_.start(g, now);
  return true;
}

void FollowPathTask::start(const FollowPathGoal& goal, Time now) {
  goal_ = goal;
  next_ = 0;
  GoToGoalGoal g;
  g.waypoint = goal_.waypoints.front();
  g.tolerance_m = goal_.tolerance_m;
  g.yaw = goal_.yaw;  // reached at the first waypoint; held and slow from there on
  go_to_.start(g, now);  // check() planned the first leg
}

TaskStep FollowPathTask::step(Time now, FollowPathFeedback& feedback, FollowPathResult& result) {
  GoToGoalFeedback f;
  GoToGoalResult r;
  const TaskStep s = go_to_.step(now, f, r);
  feedback.next_waypoint = next_;
  feedback.position = f.position;
  result.reached = next_;
  if (s == TaskStep::Aborted) {
    result.message = fmt::format("FollowPath: waypoint {}: {}", next_, r.message);
    return s;
  }
  if (s == TaskStep::Running) return s;
  result.reached = ++next_;
  if (next_ == goal_.waypoints.size()) return TaskStep::Succeeded;
  std::string why;
  if (!startLeg(now, why)) {
    result.message = fmt::format("FollowPath: waypoint {}: {}", next_, why);
    return TaskStep::Aborted;
  }
  return TaskStep::Running;
}

void FollowPathTask::stop(FollowPathResult& result) {
  GoToGoalResult r;
  go_to_.stop(r);
  result.reached = next_;
}

}  // namespace brigade::tasks
