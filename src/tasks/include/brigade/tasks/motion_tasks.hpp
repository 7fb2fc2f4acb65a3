#pragma once
// The motion tasks: TakeOff, Land, GoToGoal and FollowPath on a Platform, with the global
// planner on the prior map and the trackers of the control module (the UAV tracker, or pure
// pursuit for the UGV).

#include <memory>
#include <optional>

#include "brigade/control/pure_pursuit.hpp"
#include "brigade/core/params.hpp"
#include "brigade/control/uav_tracker.hpp"
#include "brigade/planning/global_planner.hpp"
#include "brigade/tasks/platform.hpp"
#include "brigade/tasks/task_server.hpp"
#include "brigade/tasks/task_types.hpp"

namespace brigade::tasks {

struct MotionTaskParams {
  double takeoff_tolerance_m = 0.3;  ///< TakeOff succeeds within this of the height
  double takeoff_timeout_s = 30;     ///< ABORTED when the height is not reached in time
  double land_timeout_s = 60;
  double stall_timeout_s = 20;       ///< GoToGoal ABORTED when no progress (0.2 m) for this long
  void visit(ParamVisitor& v) {
    v.value("takeoff_tolerance_m", takeoff_tolerance_m, "TakeOff succeeds within this of the height [m]", positive<double>());
    v.value("takeoff_timeout_s", takeoff_timeout_s, "TakeOff aborts after [s]", positive<double>());
    v.value("land_timeout_s", land_timeout_s, "Land aborts after [s]", positive<double>());
    v.value("stall_timeout_s", stall_timeout_s, "GoToGoal aborts without 0.2 m of progress for [s]", positive<double>());
  }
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

/// Goes to a waypoint along a global plan; CANCELED (not accepted) when there is no path.
class GoToGoalTask final : public Task<GoToGoalGoal, GoToGoalFeedback, GoToGoalResult> {
 public:
  /// `planner` plans on the prior map (3D for UAVs, the floor slice for the UGV).
  GoToGoalTask(Platform& platform, planning::GlobalPlanner& planner, control::UavTrackerParams uav = {}, control::PurePursuitParams ugv = {},
               MotionTaskParams params = {});
  std::string check(const GoToGoalGoal& goal) override;
  void start(const GoToGoalGoal& goal, Time now) override;
  TaskStep step(Time now, GoToGoalFeedback& feedback, GoToGoalResult& result) override;
  void stop(GoToGoalResult& result) override;

 private:
  Platform& platform_;
  planning::GlobalPlanner& planner_;
  control::UavTracker uav_;
  control::PurePursuit ugv_;
  MotionTaskParams params_;
  planning::PlannedPath planned_;  ///< from check(), used by start()
  GoToGoalGoal goal_;
  Time last_step_, last_progress_;
  double best_remaining_ = 0, travelled_ = 0;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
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
