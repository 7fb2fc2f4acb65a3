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
  for (auto& m : stack_) m->log.reset();
}

namespace {
/// Preempts the running tasks (the leaves) and leaves the control nodes where they are, so the
/// tree resumes at the same place.
void suspendTree(bt::Tree& tree) {
  for (const auto& n : tree.nodes())
    if (n->children().empty() && n->status() == bt::NodeStatus::Running) n->haltNode();
}
}  // namespace

bool MissionExecutor::onGoal(Server::HandlePtr h) {
  const msgs::MissionGoal& g = h->goal();
  std::unique_ptr<Mission> mission;
  try {
    factory_.clearRegisteredBehaviorTrees();
    if (!g.tree_xml.empty()) factory_.registerBehaviorTreeFromText(g.tree_xml);
    else factory_.registerBehaviorTreeFromFile(g.tree_file);
    mission = std::make_unique<Mission>(factory_.createTree(g.tree_id));
    for (const auto& [key, value] : g.inputs) mission->tree.rootBlackboard()->set(key, value);
  } catch (const Error& e) {
    // Not accepted (the paper's CANCELED); the reason goes to the log, the client sees REJECTED.
    logger("tasks")->warn("{}: mission not accepted: {}", robot_, e.what());
    return false;
  }
  if (!stack_.empty()) suspendTree(stack_.back()->tree);
  mission->tree.setClock(&clock_);
  if (!params_.log_dir.empty()) {
    std::filesystem::create_directories(params_.log_dir);
    const std::string name = missions_ == 0 ? robot_ + ".btlog" : fmt::format("{}.{}.btlog", robot_, missions_ + 1);
    mission->log = std::make_unique<bt::FileLogger>(mission->tree, params_.log_dir / name);
  }
  ++missions_;
  mission->goal = std::move(h);
  stack_.push_back(std::move(mission));
  tick(++generation_);
  return true;
}

void MissionExecutor::onCancel(Server::HandlePtr h) {
  for (std::size_t i = 0; i < stack_.size(); ++i) {
    if (stack_[i]->goal != h) continue;
    auto m = std::move(stack_[i]);
    stack_.erase(stack_.begin() + static_cast<std::ptrdiff_t>(i));
    m->tree.haltTree();
    if (m->log) m->log->flush();
    m->goal->preempted(msgs::MissionResult{"HALTED", "stopped by " + m->goal->client()});
    if (i == stack_.size()) tick(++generation_);  // it was running: resume the one below, if any
    return;
  }
}

std::string MissionExecutor::runningNode() const {
  std::string deepest;
  for (const auto& n : stack_.back()->tree.nodes())
    if (n->status() == bt::NodeStatus::Running) deepest = n->name();  // creation order: later is deeper on the running branch
  return deepest;
}

void MissionExecutor::scheduleTick() {
  bus_.callAfter(secondsToDuration(1.0 / params_.tick_hz), [this, generation = generation_, alive = alive_] {
    if (*alive) tick(generation);
  });
}

void MissionExecutor::finishTop() {
  auto m = std::move(stack_.back());
  stack_.pop_back();
  if (m->log) m->log->flush();
  ++generation_;
  if (!stack_.empty()) scheduleTick();  // the suspended mission resumes at the next tick
}

void MissionExecutor::tick(std::uint64_t generation) {
  if (generation != generation_ || stack_.empty()) return;
  Mission& m = *stack_.back();
  bt::NodeStatus s;
  try {
    s = m.tree.tickOnce();
  } catch (const Error& e) {
    m.tree.haltTree();
    auto goal = m.goal;
    finishTop();
    goal->abort(msgs::MissionResult{"FAILURE", fmt::format("the tree threw: {}", e.what())});
    return;
  }
  ++m.ticks;
  if (s == bt::NodeStatus::Running) {
    m.goal->publishFeedback(msgs::MissionFeedback{m.goal->goal().tree_id, runningNode(), m.ticks});
    scheduleTick();
    return;
  }
  auto goal = m.goal;
  finishTop();
  const msgs::MissionResult r{std::string(bt::toString(s)), {}};
  if (s == bt::NodeStatus::Success) goal->succeed(r);
  else goal->abort(r);
}

}  // namespace brigade::tasks
