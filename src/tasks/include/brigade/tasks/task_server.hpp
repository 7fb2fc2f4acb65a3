#pragma once
// An atomic task served as an action with actionlib SimpleActionServer semantics: one goal at a
// time, and a new goal preempts the running one. A goal the task cannot start now is not
// accepted (the paper's CANCELED: a take-off when not ready, a goal with no path); one that
// fails while running is ABORTED; one the client cancels is PREEMPTED.
//
// The task makes progress in step(), called at the task's rate on the Bus's clock (simulated
// time in a trial), so a task's timing is the same on every run.

#include <functional>
#include <memory>
#include <string>

#include "brigade/comm/action.hpp"
#include "brigade/msgs/mission.hpp"

namespace brigade::tasks {

enum class TaskStep { Running, Succeeded, Aborted };

template <class Goal, class Feedback, class Result>
class Task {
 public:
  virtual ~Task() = default;
  /// Empty to accept the goal, else why it cannot start now.
  virtual std::string check(const Goal& goal) = 0;
  virtual void start(const Goal& goal, Time now) = 0;
  /// One step; fill `feedback` while running and `result` when done.
  virtual TaskStep step(Time now, Feedback& feedback, Result& result) = 0;
  /// The goal is preempted: leave the robot safe (stop, pump off) and say where it stopped.
  virtual void stop(Result& result) = 0;
};

template <class Goal, class Feedback, class Result>
class TaskServer {
 public:
  using TaskType = Task<Goal, Feedback, Result>;
  using Server = comm::ActionServer<Goal, Feedback, Result>;

  /// Serves `task` as action `name`, stepping it at `rate_hz`. Both must outlive the server.
  TaskServer(comm::Bus& bus, std::string name, TaskType& task, double rate_hz)
      : bus_(&bus), task_(&task), period_(secondsToDuration(1.0 / rate_hz)), alive_(std::make_shared<bool>(true)) {
    if (!(rate_hz > 0)) throw Error("task '" + name + "': the rate must be positive");
    server_ = std::make_unique<Server>(
        bus, std::move(name), [this](typename Server::HandlePtr h) { return onGoal(std::move(h)); },
        [this](typename Server::HandlePtr h) { onCancel(std::move(h)); });
  }
  ~TaskServer() { *alive_ = false; }
  TaskServer(const TaskServer&) = delete;
  TaskServer& operator=(const TaskServer&) = delete;

  bool busy() const { return current_ != nullptr; }
  /// Called at each goal's start, end and rejection (the robot publishes them: the timeline).
  using Observer = std::function<void(msgs::TaskEvent::Kind, const std::string& message)>;
  void setObserver(Observer observer) { observer_ = std::move(observer); }
  /// Why the last goal was not accepted.
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  bool onGoal(typename Server::HandlePtr h) {
    const std::string why = task_->check(h->goal());
    if (!why.empty()) {
      last_rejection_ = why;
      notify(msgs::TaskEvent::Kind::Rejected, why);
      return false;
    }
    if (current_) {
      Result r;
      task_->stop(r);
      r.message = "preempted by a new goal";
      current_->preempted(r);
      notify(msgs::TaskEvent::Kind::Preempted, r.message);
    }
    current_ = std::move(h);
    ++generation_;
    task_->start(current_->goal(), bus_->now());
    notify(msgs::TaskEvent::Kind::Started, {});
    schedule(generation_);
    return true;
  }
  void onCancel(typename Server::HandlePtr h) {
    if (h != current_) return;
    Result r;
    task_->stop(r);
    if (r.message.empty()) r.message = "cancelled by the client";
    current_->preempted(r);
    current_.reset();
    ++generation_;
    notify(msgs::TaskEvent::Kind::Preempted, r.message);
  }
  void notify(msgs::TaskEvent::Kind kind, const std::string& message) {
    if (observer_) observer_(kind, message);
  }
  void schedule(std::uint64_t generation) {
    bus_->callAfter(period_, [this, generation, alive = alive_] {
      if (!*alive || generation != generation_ || !current_) return;
      Feedback f;
      Result r;
      const TaskStep s = task_->step(bus_->now(), f, r);
      if (s == TaskStep::Running) {
        current_->publishFeedback(f);
        schedule(generation);
        return;
      }
      auto h = std::move(current_);
      current_.reset();
      const std::string message = r.message;
      if (s == TaskStep::Succeeded) h->succeed(r);
      else h->abort(r);
      notify(s == TaskStep::Succeeded ? msgs::TaskEvent::Kind::Succeeded : msgs::TaskEvent::Kind::Aborted, message);
    });
  }

  comm::Bus* bus_;
  TaskType* task_;
  Duration period_;
  std::shared_ptr<bool> alive_;
  std::unique_ptr<Server> server_;
  typename Server::HandlePtr current_;
  std::uint64_t generation_ = 0;
  std::string last_rejection_;
  Observer observer_;
};

}  // namespace brigade::tasks
