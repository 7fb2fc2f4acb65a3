#include "brigade/tasks/mission_executor.hpp"

#include <fmt/format.h>

#include "brigade/core/log.hpp"

namespace brigade::tasks {

MissionExecutor::MissionExecutor(comm::Bus& bus, std::string robot, MissionExecutorParams params)
    : bus_(bus), robot_(std::move(robot)), params_(std::move(params)), clock_(bus), clients_(bus, robot_), alive_(std::make_shared<bool>(true)) {
  if (!(params_.tick_hz > 0)) throw Error(fmt::format("mission executor of {}: tick_hz must be positive", robot_));
  registerMissionNodes(factory_, &clients_);
  server_ = std::make_unique<Server>(
      bus, robot_ + "/mission", [this](Server::HandlePtr h) { return onGoal(std::move(h)); }, [this](Server::HandlePtr h) { onCancel(std::move(h)); });
}

MissionExecutor::~MissionExecutor() {
  *alive_ = false;
  log_.reset();
}

bool MissionExecutor::onGoal(Server::HandlePtr h) {
  const msgs::MissionGoal& g = h->goal();
  std::optional<bt::Tree> tree;
  try {
    factory_.clearRegisteredBehaviorTrees();
    if (!g.tree_xml.empty()) factory_.registerBehaviorTreeFromText(g.tree_xml);
    else factory_.registerBehaviorTreeFromFile(g.tree_file);
    tree.emplace(factory_.createTree(g.tree_id));
  } catch (const Error& e) {
    // Not accepted (the paper's CANCELED); the reason goes to the log, the client sees REJECTED.
    logger("tasks")->warn("{}: mission not accepted: {}", robot_, e.what());
    return false;
  }
  if (goal_) {
    tree_->haltTree();
    goal_->preempted(msgs::MissionResult{"HALTED", "preempted by a new mission"});
  }
  log_.reset();
  tree_ = std::move(tree);
  tree_->setClock(&clock_);
  if (!params_.log_dir.empty()) {
    std::filesystem::create_directories(params_.log_dir);
    log_ = std::make_unique<bt::FileLogger>(*tree_, params_.log_dir / (robot_ + ".btlog"));
  }
  goal_ = std::move(h);
  ticks_ = 0;
  tick(++generation_);
  return true;
}

void MissionExecutor::onCancel(Server::HandlePtr h) {
  if (h != goal_) return;
  tree_->haltTree();
  if (log_) log_->flush();
  auto g = std::move(goal_);
  goal_.reset();
  ++generation_;
  g->preempted(msgs::MissionResult{"HALTED", "stopped by " + g->client()});
}

std::string MissionExecutor::runningNode() const {
  std::string deepest;
  for (const auto& n : tree_->nodes())
    if (n->status() == bt::NodeStatus::Running) deepest = n->name();  // creation order: later is deeper on the running branch
  return deepest;
}

void MissionExecutor::tick(std::uint64_t generation) {
  if (generation != generation_ || !goal_) return;
  bt::NodeStatus s;
  try {
    s = tree_->tickOnce();
  } catch (const Error& e) {
    tree_->haltTree();
    auto g = std::move(goal_);
    goal_.reset();
    g->abort(msgs::MissionResult{"FAILURE", fmt::format("the tree threw: {}", e.what())});
    return;
  }
  ++ticks_;
  if (s == bt::NodeStatus::Running) {
    goal_->publishFeedback(msgs::MissionFeedback{goal_->goal().tree_id, runningNode(), ticks_});
    bus_.callAfter(secondsToDuration(1.0 / params_.tick_hz), [this, generation, alive = alive_] {
      if (*alive) tick(generation);
    });
    return;
  }
  if (log_) log_->flush();
  auto g = std::move(goal_);
  goal_.reset();
  const msgs::MissionResult r{std::string(bt::toString(s)), {}};
  if (s == bt::NodeStatus::Success) g->succeed(r);
  else g->abort(r);
}

}  // namespace brigade::tasks
