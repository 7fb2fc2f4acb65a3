#pragma once
// FireDetection3D and FireExtinguish. Detection reads the fire tracks of the perception module
// (its information filter) through FireTrackSource; extinguishing runs the behaviour registered
// for the goal's variant (the UGV's hose, the UAVs' facade and indoor water, the blanket), each
// a Task of its own that the extinguishing code provides.

#include <map>
#include <vector>

#include "brigade/core/params.hpp"
#include "brigade/tasks/task_server.hpp"
#include "brigade/tasks/task_types.hpp"

namespace brigade::tasks {

/// The fires a robot's perception holds.
class FireTrackSource {
 public:
  virtual ~FireTrackSource() = default;
  /// Every fire track, with its covariance and number of observations.
  virtual std::vector<msgs::FireDetection> tracks() const = 0;
  /// Detection on (while the task runs) or off; sources may ignore it.
  virtual void setActive(bool) {}
};

struct FireDetectionParams {
  /// A track is confirmed when sqrt(max eigenvalue) is below this. Perception floors a track's
  /// deviation at 0.02 rad x the nearest range it was seen from, so this also waits for a fire
  /// seen within 15 m (grand seed 9: a facade fire taken from 20 m, 0.76 m off, was not found
  /// again from the attack point).
  double max_position_std_m = 0.3;
  std::uint32_t min_observations = 5;
  void visit(ParamVisitor& v) {
    v.value("max_position_std_m", max_position_std_m, "a track is confirmed below this position standard deviation [m]", positive<double>());
    v.value("min_observations", min_observations, "and with at least this many observations", {.min = 1u});
  }
};

class FireDetection3DTask final : public Task<FireDetection3DGoal, FireDetection3DFeedback, FireDetection3DResult> {
 public:
  explicit FireDetection3DTask(FireTrackSource& source, FireDetectionParams params = {}) : source_(source), params_(params) {}
  std::string check(const FireDetection3DGoal& goal) override;
  void start(const FireDetection3DGoal& goal, Time now) override;
  TaskStep step(Time now, FireDetection3DFeedback& feedback, FireDetection3DResult& result) override;
  void stop(FireDetection3DResult& result) override;
  /// Whether `fire` is confirmed by the parameters.
  bool confirmed(const msgs::FireDetection& fire) const;

 private:
  FireTrackSource& source_;
  FireDetectionParams params_;
  FireDetection3DGoal goal_;
  Time until_;
};

using ExtinguishBehaviour = Task<FireExtinguishGoal, FireExtinguishFeedback, FireExtinguishResult>;

/// Dispatches a goal to the behaviour of its variant; a variant the robot has no behaviour for is
/// not accepted.
class FireExtinguishTask final : public Task<FireExtinguishGoal, FireExtinguishFeedback, FireExtinguishResult> {
 public:
  /// `behaviour` must outlive the task.
  void add(ExtinguishVariant variant, ExtinguishBehaviour& behaviour) { behaviours_[variant] = &behaviour; }
  std::string check(const FireExtinguishGoal& goal) override;
  void start(const FireExtinguishGoal& goal, Time now) override;
  TaskStep step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) override;
  void stop(FireExtinguishResult& result) override;

 private:
  std::map<ExtinguishVariant, ExtinguishBehaviour*> behaviours_;
  ExtinguishBehaviour* active_ = nullptr;
};

}  // namespace brigade::tasks
