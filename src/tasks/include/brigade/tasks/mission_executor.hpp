#pragma once
// A robot's mission-execution service (Section 6): an action on "<robot>/mission" whose goal
// loads a behaviour tree and runs it on board, ticked at a fixed rate on the Bus's clock;
// feedback names the running node; cancelling halts the tree (preempting its running task).
// A tree that does not load is not accepted, with the loader's message. The goal's inputs are
// set on the tree's root blackboard before its first tick.
//
// A goal that arrives while a mission runs (the station re-tasking the robot) suspends it: its
// running tasks are preempted but its control nodes keep their place, the new mission runs,
// and when it ends the suspended one resumes where it was (its interrupted task starts again).
// Missions are logged for Groot2 to <log_dir>/<robot>.btlog (the first), then
// <robot>.<n>.btlog.

#include <filesystem>
#include <memory>
#include <optional>

#include "brigade/bt/factory.hpp"
#include "brigade/bt/file_logger.hpp"
#include "brigade/comm/action.hpp"
#include "brigade/core/params.hpp"
#include "brigade/msgs/mission.hpp"
#include "brigade/tasks/task_nodes.hpp"

namespace brigade::tasks {

struct MissionExecutorParams {
  double tick_hz = 10;                ///< the paper's executive ran its trees at 10 Hz
  std::filesystem::path log_dir;      ///< empty: no .btlog
  void visit(ParamVisitor& v) { v.value("tick_hz", tick_hz, "tree tick rate [Hz]", {.min = 0.0, .max = 1000.0, .exclusive_min = true}); }
};

class MissionExecutor {
 public:
  MissionExecutor(comm::Bus& bus, std::string robot, MissionExecutorParams params = {});
  ~MissionExecutor();
  MissionExecutor(const MissionExecutor&) = delete;
  MissionExecutor& operator=(const MissionExecutor&) = delete;

  /// The factory the trees are made with: the built-ins and the mission nodes; add a robot's
  /// own nodes here before the first goal.
  bt::BehaviorTreeFactory& factory() { return factory_; }
  RobotTaskClients& clients() { return clients_; }
  /// The running mission's tree (the top of the stack).
  const bt::Tree* tree() const { return stack_.empty() ? nullptr : &stack_.back()->tree; }
  bool running() const { return !stack_.empty(); }
  /// Missions suspended under the running one.
  std::size_t suspended() const { return stack_.empty() ? 0 : stack_.size() - 1; }
  std::uint64_t ticks() const { return stack_.empty() ? 0 : stack_.back()->ticks; }

 private:
  class BusClock final : public Clock {
   public:
    explicit BusClock(comm::Bus& bus) : bus_(bus) {}
    Time now() const override { return bus_.now(); }

   private:
    comm::Bus& bus_;
  };
  using Server = comm::ActionServer<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult>;
  struct Mission {
    explicit Mission(bt::Tree t) : tree(std::move(t)) {}
    bt::Tree tree;
    std::unique_ptr<bt::FileLogger> log;
    Server::HandlePtr goal;
    std::uint64_t ticks = 0;
  };
  bool onGoal(Server::HandlePtr h);
  void onCancel(Server::HandlePtr h);
  void tick(std::uint64_t generation);
  void scheduleTick();
  void finishTop();
  std::string runningNode() const;

  comm::Bus& bus_;
  std::string robot_;
  MissionExecutorParams params_;
  BusClock clock_;
  bt::BehaviorTreeFactory factory_;
  RobotTaskClients clients_;
  std::vector<std::unique_ptr<Mission>> stack_;  ///< the running mission last
  std::uint64_t generation_ = 0, missions_ = 0;
  std::shared_ptr<bool> alive_;
  std::unique_ptr<Server> server_;
};

}  // namespace brigade::tasks
