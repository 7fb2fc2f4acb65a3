#pragma once
// The motion tasks: TakeOff, Land, GoToGoal and FollowPath on a Platform, with the global
// planner on the prior map, the local planner on the rolling map of the latest LIDAR scans
// (DESIGN.md section 3: re-planned at every scan, towards a look-ahead on the global path) and the
// trackers of the control module (the UAV tracker, or pure pursuit for the UGV).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "brigade/comm/compute_stage.hpp"
#include "brigade/control/pi_servo.hpp"
#include "brigade/control/pure_pursuit.hpp"
#include "brigade/core/params.hpp"
#include "brigade/control/uav_tracker.hpp"
#include "brigade/planning/global_planner.hpp"
#include "brigade/planning/local_planner.hpp"
#include "brigade/tasks/platform.hpp"
#include "brigade/tasks/task_server.hpp"
#include "brigade/tasks/task_types.hpp"

namespace brigade::tasks {

struct MotionTaskParams {
  double takeoff_tolerance_m = 0.3;  ///< TakeOff succeeds within this of the height
  double takeoff_timeout_s = 30;     ///< ABORTED when the height is not reached in time
  double land_timeout_s = 60;
  double stall_timeout_s = 20;       ///< GoToGoal ABORTED when no progress (0.2 m) for this long
  /// A goal inside inflated space (an attack point close to a facade) moves to the nearest free
  /// cell within this distance instead of being flown into; farther: refused.
  double goal_free_radius_m = 3.0;
  /// A goal with a heading is reached when the nose is within this of it too (turning in place
  /// at the goal for at most yaw_timeout_s, then it succeeds anyway).
  double yaw_tolerance_rad = 0.15;
  double yaw_timeout_s = 10.0;
  /// The hold at the goal while turning there: a PI servo, as a P pull of 1 1/s let a 3.6 m/s
  /// gust (0.3 x that gets through) carry an M600 1.1 m towards a facade (trial1 seed 4).
  double yaw_hold_gain_1_s = 1.5;
  double yaw_hold_integral_1_s = 0.5;  ///< integral over proportional gain [1/s]
  double yaw_hold_speed_m_s = 1.5;
  /// A straight goal (a window) holds its line with a damped PI servo across it: the tracker's P
  /// pull left gusts and a steady sag 0.3 m of a 2 m window's 0.46 m margin for an M210; an
  /// undamped gain of 2.5 behind the autopilot's 0.4 s lag swung it 0.7 m from side to side in
  /// gusts, and a 1 m/s limit let the strongest gusts through (default seeds 7 and 15). Before it
  /// advances, it holds the line's start the same way (not only the line: a gust along it carried
  /// the M210 towards the window while it waited).
  double line_gain_1_s = 4.0;
  double line_integral_1_s = 0.5;  ///< integral over proportional gain [1/s]
  double line_damping = 1.0;       ///< speed taken off per m/s of drift (when the velocity is known)
  double line_speed_m_s = 2.0;     ///< speed limit of the servo across the line
  double line_capture_m = 0.15;    ///< it advances only after holding the line within this...
  double line_calm_s = 1.0;        ///< ...for this long (gusts change over about 3 s)
  void visit(ParamVisitor& v) {
    v.value("line_gain_1_s", line_gain_1_s, "straight goals: speed across the line per metre off it [1/s]", positive<double>());
    v.value("line_integral_1_s", line_integral_1_s, "straight goals: integral over proportional gain [1/s]", {.min = 0.0, .max = 10.0});
    v.value("line_damping", line_damping, "straight goals: speed taken off per m/s of drift across the line", {.min = 0.0, .max = 10.0});
    v.value("line_speed_m_s", line_speed_m_s, "straight goals: speed limit across the line [m/s]", positive<double>());
    v.value("line_capture_m", line_capture_m, "straight goals: advance only after holding the line within this [m]", positive<double>());
    v.value("line_calm_s", line_calm_s, "straight goals: for this long [s]", {.min = 0.0, .max = 30.0});
    v.value("takeoff_tolerance_m", takeoff_tolerance_m, "TakeOff succeeds within this of the height [m]", positive<double>());
    v.value("takeoff_timeout_s", takeoff_timeout_s, "TakeOff aborts after [s]", positive<double>());
    v.value("land_timeout_s", land_timeout_s, "Land aborts after [s]", positive<double>());
    v.value("stall_timeout_s", stall_timeout_s, "GoToGoal aborts without 0.2 m of progress for [s]", positive<double>());
    v.value("goal_free_radius_m", goal_free_radius_m, "how far a goal inside inflated space may move to free space [m]", {.min = 0.0, .max = 20.0});
    v.value("yaw_tolerance_rad", yaw_tolerance_rad, "a goal's heading is reached within [rad]", {.min = 0.01, .max = 3.2});
    v.value("yaw_timeout_s", yaw_timeout_s, "longest turn in place at the goal [s]", {.min = 0.0, .max = 120.0});
    v.value("yaw_hold_gain_1_s", yaw_hold_gain_1_s, "hold at the goal while turning: speed per metre off it [1/s]", positive<double>());
    v.value("yaw_hold_integral_1_s", yaw_hold_integral_1_s, "hold at the goal while turning: integral over proportional gain [1/s]", {.min = 0.0, .max = 10.0});
    v.value("yaw_hold_speed_m_s", yaw_hold_speed_m_s, "speed limit of the hold at the goal while turning [m/s]", positive<double>());
  }
};

/// GoToGoal's local planning: how often, what it costs on the onboard computer, and the rolling
/// grid (planning::LocalPlannerParams; `planar` is set from the robot kind).
struct LocalPlanningParams {
  bool enabled = true;
  double rate_hz = 10.0;  ///< re-plans per second at most (the LIDAR's 10 Hz: one per sweep)
  /// Consecutive local failures (the window's goal or the robot boxed in) before a global re-plan.
  int failures_before_global_replan = 2;
  planning::LocalPlannerParams planner;
  comm::ComputeLatency compute{.mean_ms = 30.0, .jitter_ms = 8.0, .min_ms = 10.0};  ///< one re-plan onboard
  Eigen::Vector3d scan_offset_m{0.4, 0.0, 0.35};  ///< UGV: its planar LIDAR (SIAR's Hokuyo) on base_link [m]
  void visit(ParamVisitor& v) {
    v.value("enabled", enabled, "re-plan locally on the latest scans (else track the global path)");
    v.value("rate_hz", rate_hz, "local re-plans per second at most [Hz]", {.min = 0.1, .max = 50.0});
    v.value("failures_before_global_replan", failures_before_global_replan, "local failures in a row before a global re-plan", {.min = 1, .max = 100});
    v.group("planner", planner, "the rolling grid and its Lazy Theta*");
    v.group("compute", compute, "onboard time of one local re-plan");
    v.value("scan_offset_m", scan_offset_m, "UGV: the planar LIDAR's position on base_link [m]");
  }
};

/// What the local planning did (for the trial's statistics and the tests).
struct LocalPlanningStatistics {
  std::uint64_t plans = 0, found = 0, failed = 0, global_replans = 0, blocked_global_paths = 0;
  double wall_ms = 0;  ///< measured wall time in the local planner (not simulated)
};

class TakeOffTask final : public Task<TakeOffGoal, TakeOffFeedback, TakeOffResult> {
 public:
  TakeOffTask(Platform& platform, MotionTaskParams params = {}) : platform_(platform), params_(params) {}
  std::string check(const TakeOffGoal& goal) override;
  void start(const TakeOffGoal& goal, Time now) override;
  TaskStep step(Time now, TakeOffFeedback& feedback, TakeOffResult& result) override;
  void stop(TakeOffResult& result) override;

 private:
  Platform& platform_;
  MotionTaskParams params_;
  double target_z_ = 0, ground_z_ = 0;
  Time started_;
  bool commanded_climb_ = false;
};

class LandTask final : public Task<LandGoal, LandFeedback, LandResult> {
 public:
  LandTask(Platform& platform, MotionTaskParams params = {}) : platform_(platform), params_(params) {}
  std::string check(const LandGoal& goal) override;
  void start(const LandGoal& goal, Time now) override;
  TaskStep step(Time now, LandFeedback& feedback, LandResult& result) override;
  void stop(LandResult& result) override;

 private:
  Platform& platform_;
  MotionTaskParams params_;
  Time started_;
};

/// Goes to a waypoint along a global plan; CANCELED (not accepted) when there is no path. A UAV
/// goal with a yaw ends once the nose points that way too (turning in place at the goal; the UGV
/// too). A UAV
/// goal with a straight clearance flies the line instead, neither planned nor re-planned.
class GoToGoalTask final : public Task<GoToGoalGoal, GoToGoalFeedback, GoToGoalResult> {
 public:
  /// `planner` plans on the prior map (3D for UAVs, the floor slice for the UGV).
  GoToGoalTask(Platform& platform, planning::GlobalPlanner& planner, control::UavTrackerParams uav = {}, control::PurePursuitParams ugv = {},
               MotionTaskParams params = {});
  /// Re-plan on `local`'s rolling grid (fed with the scans by the robot) at `params.rate_hz`
  /// while a goal runs; each re-plan is charged through `compute` and its path tracked when the
  /// onboard computer would have finished it. Both must outlive the task. Without this: the
  /// global path alone.
  void useLocalPlanner(planning::LocalPlanner& local, comm::ComputeStage& compute, LocalPlanningParams params);
  std::string check(const GoToGoalGoal& goal) override;
  void start(const GoToGoalGoal& goal, Time now) override;
  TaskStep step(Time now, GoToGoalFeedback& feedback, GoToGoalResult& result) override;
  void stop(GoToGoalResult& result) override;
  const LocalPlanningStatistics& localStatistics() const { return local_stats_; }
  /// The goal the task goes to: the request's, or the free point it was moved to.
  const Eigen::Vector3d& goal() const { return target_; }
  /// The path the tracker follows now (local path, then the rest of the global one).
  const std::vector<Eigen::Vector3d>& trackedPath() const { return tracked_; }

 private:
  /// Results of local re-plans, shared with the compute stage's callbacks (which may outlive a
  /// goal: a result for an older goal is dropped).
  struct LocalState {
    std::uint64_t generation = 0;
    bool in_flight = false;
    std::optional<planning::LocalPlan> ready;
  };
  void track(std::vector<Eigen::Vector3d> path);
  /// A straight goal: the line's clearance on the prior map, and the line as the plan.
  std::string checkStraight(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double clearance_m);
  void stepLocal(Time now, const Eigen::Vector3d& p);
  void applyLocal(const planning::LocalPlan& plan, const Eigen::Vector3d& p);

  Platform& platform_;
  planning::GlobalPlanner& planner_;
  control::UavTracker uav_;
  control::PurePursuit ugv_;
  MotionTaskParams params_;
  planning::PlannedPath planned_;  ///< from check(), used by start()
  Eigen::Vector3d checked_target_ = Eigen::Vector3d::Zero();  ///< check()'s goal after moving it to free space
  bool checked_moved_ = false;
  GoToGoalGoal goal_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  bool target_moved_ = false;
  std::vector<Eigen::Vector3d> global_path_, tracked_;
  Time last_step_, last_progress_, next_local_;
  std::optional<Time> arrived_;  ///< when the position was reached (turning to the heading since)
  control::PiServo hold_servo_;  ///< holds the goal while turning there
  control::PiServo line_servo_;  ///< holds a straight goal's line
  std::optional<Time> line_calm_since_;  ///< on the line and calm since
  bool line_committed_ = false;          ///< advancing along the line (it does not stop in the window)
  /// A straight goal's command: along the line towards the goal, the servo across it.
  msgs::VelocityCommand straightCommand(const PlatformState& s, double dt, Time now);
  double best_remaining_ = 0, travelled_ = 0;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
  planning::LocalPlanner* local_ = nullptr;
  comm::ComputeStage* compute_ = nullptr;
  LocalPlanningParams local_params_;
  std::shared_ptr<LocalState> local_state_ = std::make_shared<LocalState>();
  int local_failures_ = 0;
  LocalPlanningStatistics local_stats_;
};

/// An exploration path: each waypoint in turn with GoToGoal's planning and tracking; ABORTED
/// when a waypoint cannot be reached.
class FollowPathTask final : public Task<FollowPathGoal, FollowPathFeedback, FollowPathResult> {
 public:
  explicit FollowPathTask(GoToGoalTask& go_to) : go_to_(go_to) {}
  std::string check(const FollowPathGoal& goal) override;
  void start(const FollowPathGoal& goal, Time now) override;
  TaskStep step(Time now, FollowPathFeedback& feedback, FollowPathResult& result) override;
  void stop(FollowPathResult& result) override;

 private:
  bool startLeg(Time now, std::string& why);
  GoToGoalTask& go_to_;
  FollowPathGoal goal_;
  std::size_t next_ = 0;
};

}  // namespace brigade::tasks
