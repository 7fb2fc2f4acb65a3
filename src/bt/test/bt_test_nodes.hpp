#pragma once
// Scriptable leaves for the semantics tests: each instance reports its ticks and halts, and
// returns what the test sets (after `running_ticks` ticks of RUNNING when asynchronous).

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "brigade/bt/factory.hpp"
#include "brigade/core/error.hpp"

namespace brigade::bt::testing {

struct LeafScript {
  NodeStatus result = NodeStatus::Success;
  int running_ticks = 0;  ///< RUNNING this many ticks before `result`
  int ticks = 0, starts = 0, halts = 0;
};

/// Registers "Leaf" (async action with port `id`) and "Cond" (condition with port `id`); the
/// returned map holds each id's script, created on first use.
inline std::shared_ptr<std::map<std::string, LeafScript>> registerTestLeaves(BehaviorTreeFactory& f) {
  auto scripts = std::make_shared<std::map<std::string, LeafScript>>();
  class Leaf : public StatefulActionNode {
   public:
    Leaf(const std::string& name, NodeConfig c, std::shared_ptr<std::map<std::string, LeafScript>> s) : StatefulActionNode(name, std::move(c)), s_(std::move(s)) {}
    NodeStatus onStart() override {
      auto& st = mine();
      ++st.ticks;
      ++st.starts;
      left_ = st.running_ticks;
      return left_ > 0 ? (--left_, NodeStatus::Running) : st.result;
    }
    NodeStatus onRunning() override {
      auto& st = mine();
      ++st.ticks;
      return left_ > 0 ? (--left_, NodeStatus::Running) : st.result;
    }
    void onHalted() override { ++mine().halts; }

   private:
    LeafScript& mine() { return (*s_)[getInput<std::string>("id").value()]; }
    std::shared_ptr<std::map<std::string, LeafScript>> s_;
    int left_ = 0;
  };
  NodeManifest leaf{NodeKind::Action, "Leaf", {InputPort<std::string>("id")}, "test leaf", false};
  f.registerBuilder(leaf, [scripts](const std::string& n, NodeConfig c) { return std::make_unique<Leaf>(n, std::move(c), scripts); });
  f.registerSimpleCondition(
      "Cond",
      [scripts](TreeNode& self) {
        auto& st = (*scripts)[self.getInput<std::string>("id").value()];
        ++st.ticks;
        return st.result;
      },
      {InputPort<std::string>("id")});
  return scripts;
}

/// The message of the brigade::Error `f` throws, or "no error".
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

inline std::string wrap(const std::string& body) {
  return R"(<root BTCPP_format="4"><BehaviorTree ID="Main">)" + body + "</BehaviorTree></root>";
}

}  // namespace brigade::bt::testing
