// The control nodes against BT.CPP 4.10's behaviour (its gtest_sequence, gtest_reactive,
// gtest_parallel, gtest_fallback, gtest_switch, gtest_if_then_else, gtest_while_do_else).
#include <gtest/gtest.h>

#include "bt_test_nodes.hpp"

namespace brigade::bt {
namespace {
using testing::registerTestLeaves;
using testing::wrap;

struct ControlTest : ::testing::Test {
  BehaviorTreeFactory f;
  std::shared_ptr<std::map<std::string, testing::LeafScript>> s = registerTestLeaves(f);
  testing::LeafScript& leaf(const std::string& id) { return (*s)[id]; }
  Tree make(const std::string& body) { return f.createTreeFromText(wrap(body)); }
};

TEST_F(ControlTest, SequenceStopsAtTheFirstFailureAndResumesAtARunningChild) {
  leaf("b").running_ticks = 1;
  auto t = make(R"(<Sequence><Leaf id="a"/><Leaf id="b"/><Leaf id="c"/></Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("a").ticks, 1);  // not ticked again while b ran
  EXPECT_EQ(leaf("b").ticks, 2);
  EXPECT_EQ(leaf("c").ticks, 1);
  leaf("b").result = NodeStatus::Failure;
  leaf("b").running_ticks = 0;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(leaf("c").ticks, 1);
  EXPECT_EQ(t.rootNode()->status(), NodeStatus::Idle);  // a completed root is reset
}

TEST_F(ControlTest, SequenceWithMemoryResumesAtTheFailedChild) {
  leaf("b").result = NodeStatus::Failure;
  auto t = make(R"(<SequenceWithMemory><Leaf id="a"/><Leaf id="b"/></SequenceWithMemory>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
  leaf("b").result = NodeStatus::Success;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("a").ticks, 1);
  EXPECT_EQ(leaf("b").ticks, 2);
}

TEST_F(ControlTest, ReactiveSequenceHaltsTheRunningActionWhenTheConditionFails) {
  leaf("act").running_ticks = 100;
  auto t = make(R"(<ReactiveSequence><Cond id="ok"/><Leaf id="act"/></ReactiveSequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(leaf("ok").ticks, 2);  // re-checked every tick
  leaf("ok").result = NodeStatus::Failure;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(leaf("act").halts, 1);
  EXPECT_EQ(t.nodes()[2]->status(), NodeStatus::Idle);
}

TEST_F(ControlTest, ReactiveSequenceHaltsAnEarlierRunningChildWhenALaterOneRuns) {
  leaf("first").running_ticks = 1;
  leaf("second").running_ticks = 10;
  auto t = make(R"(<ReactiveSequence><Leaf id="first"/><Leaf id="second"/></ReactiveSequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);  // first RUNNING
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);  // first SUCCESS, second RUNNING
  leaf("first").running_ticks = 5;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);  // first starts again and runs: second halted
  EXPECT_EQ(leaf("second").halts, 1);
}

TEST_F(ControlTest, FallbackStopsAtTheFirstSuccess) {
  leaf("a").result = NodeStatus::Failure;
  auto t = make(R"(<Fallback><Leaf id="a"/><Leaf id="b"/><Leaf id="c"/></Fallback>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("c").ticks, 0);
  leaf("b").result = NodeStatus::Failure;
  leaf("c").result = NodeStatus::Failure;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
}

TEST_F(ControlTest, ReactiveFallbackHaltsTheActionWhenTheConditionSucceeds) {
  leaf("done").result = NodeStatus::Failure;
  leaf("work").running_ticks = 100;
  auto t = make(R"(<ReactiveFallback><Cond id="done"/><Leaf id="work"/></ReactiveFallback>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  leaf("done").result = NodeStatus::Success;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("work").halts, 1);
}

TEST_F(ControlTest, ParallelThresholds) {
  leaf("slow").running_ticks = 3;
  // success_count 2 of 3: the two fast children decide; the slow one (ticked first) is halted.
  auto t = make(R"(<Parallel success_count="2" failure_count="2"><Leaf id="slow"/><Leaf id="a"/><Leaf id="b"/></Parallel>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("slow").halts, 1);
  // failure_count 1: one failure fails it at once.
  leaf("b").result = NodeStatus::Failure;
  auto t2 = make(R"(<Parallel success_count="-1" failure_count="1"><Leaf id="a"/><Leaf id="b"/><Leaf id="slow"/></Parallel>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
  // Default (-1, 1): all must succeed; a completed child is not ticked again.
  leaf("b").result = NodeStatus::Success;
  auto t3 = make(R"(<Parallel><Leaf id="a"/><Leaf id="slow"/></Parallel>)");
  const int a_before = leaf("a").ticks;
  EXPECT_EQ(t3.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t3.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t3.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t3.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("a").ticks - a_before, 1);
}

TEST_F(ControlTest, ParallelFailsWhenSuccessBecomesImpossible) {
  leaf("x").result = NodeStatus::Failure;
  leaf("slow").running_ticks = 5;
  auto t = make(R"(<Parallel success_count="2" failure_count="3"><Leaf id="x"/><Leaf id="slow"/></Parallel>)");
  EXPECT_THROW(t.tickOnce(), Error);  // 3 failures of 2 children: BT.CPP's "Can never fail."
  auto t2 = make(R"(<Parallel success_count="2" failure_count="2"><Leaf id="x"/><Leaf id="slow"/></Parallel>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
}

TEST_F(ControlTest, ParallelAllWaitsForEveryChild) {
  leaf("f").result = NodeStatus::Failure;
  leaf("slow").running_ticks = 1;
  auto t = make(R"(<ParallelAll max_failures="2"><Leaf id="f"/><Leaf id="slow"/></ParallelAll>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);  // one failure < 2
  auto t2 = make(R"(<ParallelAll max_failures="1"><Leaf id="f"/><Leaf id="slow"/></ParallelAll>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
}

TEST_F(ControlTest, IfThenElseTakesTheBranchOnce) {
  leaf("then").running_ticks = 1;
  auto t = make(R"(<IfThenElse><Cond id="c"/><Leaf id="then"/><Leaf id="else"/></IfThenElse>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  leaf("c").result = NodeStatus::Failure;  // not re-checked while the branch runs
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("c").ticks, 1);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("else").ticks, 1);
  auto t2 = make(R"(<IfThenElse><Cond id="c"/><Leaf id="then"/></IfThenElse>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
}

TEST_F(ControlTest, WhileDoElseHaltsTheOtherBranchWhenTheConditionChanges) {
  leaf("do").running_ticks = 100;
  leaf("else").running_ticks = 100;
  auto t = make(R"(<WhileDoElse><Cond id="c"/><Leaf id="do"/><Leaf id="else"/></WhileDoElse>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  leaf("c").result = NodeStatus::Failure;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(leaf("do").halts, 1);
  EXPECT_EQ(leaf("else").starts, 1);
}

TEST_F(ControlTest, SwitchPicksTheMatchingCaseAndHaltsTheOldOne) {
  leaf("one").running_ticks = 100;
  auto t = make(R"(<Switch3 variable="{v}" case_1="1" case_2="red" case_3="2.5"><Leaf id="one"/><Leaf id="red"/><Leaf id="half"/><Leaf id="default"/></Switch3>)");
  auto bb = t.rootBlackboard();
  bb->set<std::string>("v", "1");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  bb->set<std::string>("v", "red");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("one").halts, 1);
  bb->set<std::string>("v", "2.50");  // compared as numbers
  t.tickOnce();
  EXPECT_EQ(leaf("half").ticks, 1);
  bb->set<std::string>("v", "green");
  t.tickOnce();
  EXPECT_EQ(leaf("default").ticks, 1);
}

TEST_F(ControlTest, TryCatchRunsTheCatchBranchOnFailure) {
  leaf("risky").result = NodeStatus::Failure;
  auto t = make(R"(<TryCatch><Leaf id="a"/><Leaf id="risky"/><Leaf id="cleanup"/></TryCatch>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(leaf("cleanup").ticks, 1);
  leaf("risky").result = NodeStatus::Success;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("cleanup").ticks, 1);
}

TEST_F(ControlTest, TryCatchWithCatchOnHaltRunsTheCatchWhenHalted) {
  leaf("long").running_ticks = 100;
  auto t = make(R"(<TryCatch catch_on_halt="true"><Leaf id="long"/><Leaf id="cleanup"/></TryCatch>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  t.haltTree();
  EXPECT_EQ(leaf("long").halts, 1);
  EXPECT_EQ(leaf("cleanup").ticks, 1);
}

TEST_F(ControlTest, AsyncSequenceYieldsAfterEachChildAndTickOnceCarriesOn) {
  auto t = make(R"(<AsyncSequence><Leaf id="a"/><Leaf id="b"/><Leaf id="c"/></AsyncSequence>)");
  EXPECT_EQ(t.tickExactlyOnce(), NodeStatus::Running);
  EXPECT_EQ(leaf("a").ticks, 1);
  EXPECT_EQ(leaf("b").ticks, 0);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);  // the wake-ups tick b and c within this call
  EXPECT_EQ(leaf("c").ticks, 1);
  auto f = make(R"(<AsyncFallback><Cond id="no"/><Leaf id="d"/></AsyncFallback>)");
  leaf("no").result = NodeStatus::Failure;
  EXPECT_EQ(f.tickExactlyOnce(), NodeStatus::Running);
  EXPECT_EQ(f.tickExactlyOnce(), NodeStatus::Success);
}

TEST_F(ControlTest, AllChildrenSkippedMakesTheParentSkipped) {
  auto t = make(R"(<Sequence _skipIf="false"><AlwaysSuccess _skipIf="true"/><AlwaysFailure _skipIf="true"/></Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Skipped);
}

}  // namespace
}  // namespace brigade::bt
