#include <gtest/gtest.h>

#include "bt_test_nodes.hpp"

namespace brigade::bt {
namespace {
using testing::registerTestLeaves;
using testing::wrap;

TEST(BtSmoke, SequenceRunsAndScripts) {
  BehaviorTreeFactory f;
  auto s = registerTestLeaves(f);
  (*s)["a"].running_ticks = 2;
  auto tree = f.createTreeFromText(wrap(R"(<Sequence><Script code="x := 1"/><Leaf id="a"/><Script code="x += 2; msg := 'n=' .. x"/></Sequence>)"));
  EXPECT_EQ(tree.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(tree.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(tree.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(tree.rootBlackboard()->get<int>("x"), 3);
  EXPECT_EQ(tree.rootBlackboard()->get<std::string>("msg"), "n=3");
}
}  // namespace
}  // namespace brigade::bt
