// Decorators and leaves against BT.CPP 4.10 (gtest_decorator, gtest_skipping, gtest_preconditions),
// on a simulated clock for the timed ones.
#include <gtest/gtest.h>

#include <deque>

#include "bt_test_nodes.hpp"

namespace brigade::bt {
namespace {
using testing::registerTestLeaves;
using testing::wrap;

struct DecoratorTest : ::testing::Test {
  BehaviorTreeFactory f;
  std::shared_ptr<std::map<std::string, testing::LeafScript>> s = registerTestLeaves(f);
  SimClock clock;
  testing::LeafScript& leaf(const std::string& id) { return (*s)[id]; }
  Tree make(const std::string& body) {
    Tree t = f.createTreeFromText(wrap(body));
    t.setClock(&clock);
    return t;
  }
  void wait(double seconds) { clock.advance(secondsToDuration(seconds)); }
};

TEST_F(DecoratorTest, InverterAndForce) {
  EXPECT_EQ(make(R"(<Inverter><AlwaysSuccess/></Inverter>)").tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(make(R"(<Inverter><AlwaysFailure/></Inverter>)").tickOnce(), NodeStatus::Success);
  EXPECT_EQ(make(R"(<ForceSuccess><AlwaysFailure/></ForceSuccess>)").tickOnce(), NodeStatus::Success);
  EXPECT_EQ(make(R"(<ForceFailure><AlwaysSuccess/></ForceFailure>)").tickOnce(), NodeStatus::Failure);
  leaf("r").running_ticks = 1;
  auto t = make(R"(<ForceFailure><Leaf id="r"/></ForceFailure>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
}

TEST_F(DecoratorTest, RepeatTicksASucceedingChildNTimes) {
  auto t = make(R"(<Repeat num_cycles="3"><Leaf id="a"/></Repeat>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);  // the wake-ups make it one tickOnce()
  EXPECT_EQ(leaf("a").ticks, 3);
  auto t2 = make(R"(<Repeat num_cycles="3"><Leaf id="b"/></Repeat>)");
  EXPECT_EQ(t2.tickExactlyOnce(), NodeStatus::Running);  // BT.CPP yields after each cycle
  leaf("c").result = NodeStatus::Failure;
  EXPECT_EQ(make(R"(<Repeat num_cycles="5"><Leaf id="c"/></Repeat>)").tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(leaf("c").ticks, 1);
}

TEST_F(DecoratorTest, RetryUntilSuccessfulRetriesAFailingChild) {
  auto t = make(R"(<Sequence><Script code="n := 0"/><RetryUntilSuccessful num_attempts="5"><ScriptCondition code="n += 1; n >= 3"/></RetryUntilSuccessful></Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(t.rootBlackboard()->get<int>("n"), 3);
  auto t2 = make(R"(<Sequence><Script code="n := 0"/><RetryUntilSuccessful num_attempts="2"><ScriptCondition code="n += 1; n >= 3"/></RetryUntilSuccessful></Sequence>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(t2.rootBlackboard()->get<int>("n"), 2);
}

TEST_F(DecoratorTest, RetryWithAnAsynchronousChild) {
  leaf("job").running_ticks = 2;
  leaf("job").result = NodeStatus::Failure;
  auto t = make(R"(<RetryUntilSuccessful num_attempts="2"><Leaf id="job"/></RetryUntilSuccessful>)");
  int ticks = 0;
  NodeStatus st;
  while ((st = t.tickOnce()) == NodeStatus::Running) ++ticks;
  EXPECT_EQ(st, NodeStatus::Failure);
  EXPECT_EQ(leaf("job").starts, 2);
  EXPECT_EQ(ticks, 4);  // 3 ticks per attempt; the second starts in the tick the first fails
}

TEST_F(DecoratorTest, KeepRunningUntilFailure) {
  auto t = make(R"(<KeepRunningUntilFailure><Cond id="c"/></KeepRunningUntilFailure>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  leaf("c").result = NodeStatus::Failure;
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
}

TEST_F(DecoratorTest, TimeoutHaltsASlowChild) {
  leaf("slow").running_ticks = 1000;
  auto t = make(R"(<Timeout msec="500"><Leaf id="slow"/></Timeout>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  wait(0.4);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  wait(0.2);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(leaf("slow").halts, 1);
  // A child that finishes in time is not disturbed, and the timer starts again next time.
  leaf("quick").running_ticks = 2;
  auto t2 = make(R"(<Timeout msec="500"><Leaf id="quick"/></Timeout>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Running);
  wait(0.2);
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Running);
  wait(0.2);
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Success);
  wait(1.0);
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Running);
}

TEST_F(DecoratorTest, DelayAndSleepFollowTheTreeClock) {
  auto t = make(R"(<Delay delay_msec="300"><Leaf id="a"/></Delay>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  wait(0.29);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(leaf("a").ticks, 0);
  wait(0.02);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  auto sleep = make(R"(<Sleep msec="1000"/>)");
  EXPECT_EQ(sleep.tickOnce(), NodeStatus::Running);
  wait(0.999);
  EXPECT_EQ(sleep.tickOnce(), NodeStatus::Running);
  wait(0.001);
  EXPECT_EQ(sleep.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(make(R"(<Sleep msec="0"/>)").tickOnce(), NodeStatus::Success);
}

TEST_F(DecoratorTest, RunOnce) {
  auto t = make(R"(<Sequence><RunOnce><Leaf id="a"/></RunOnce><Leaf id="b"/></Sequence>)");
  t.tickOnce();
  t.tickOnce();
  EXPECT_EQ(leaf("a").ticks, 1);
  EXPECT_EQ(leaf("b").ticks, 2);
  leaf("c").result = NodeStatus::Failure;
  auto t2 = make(R"(<RunOnce then_skip="false"><Leaf id="c"/></RunOnce>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(leaf("c").ticks, 1);
}

TEST_F(DecoratorTest, PreconditionNode) {
  auto t = make(R"(<Sequence><Script code="go := false"/><Precondition if="go" else="RUNNING"><Leaf id="a"/></Precondition></Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(leaf("a").ticks, 0);
  auto t2 = make(R"(<Precondition if="1 + 1 == 2"><Leaf id="b"/></Precondition>)");
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(make(R"(<Precondition if="false"><Leaf id="b"/></Precondition>)").tickOnce(), NodeStatus::Failure);
}

TEST_F(DecoratorTest, PreAndPostConditions) {
  auto t = make(R"(<Sequence>
      <Script code="a := 1; done := 0"/>
      <AlwaysFailure _skipIf="a == 1"/>
      <AlwaysFailure _successIf="a == 1"/>
      <AlwaysSuccess _onSuccess="done := done + 1" _post="done += 10"/>
      <AlwaysFailure _failureIf="a == 1" _onFailure="done += 100"/>
    </Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(t.rootBlackboard()->get<int>("done"), 111);
}

TEST_F(DecoratorTest, WhileConditionHaltsARunningNode) {
  leaf("w").running_ticks = 100;
  auto t = make(R"(<Sequence><Script code="keep := true; halted := 0"/><Leaf id="w" _while="keep" _onHalted="halted := 1"/></Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  t.rootBlackboard()->set("keep", Value(false));
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);  // the skipped child counts as done
  EXPECT_EQ(leaf("w").halts, 1);
  EXPECT_EQ(t.rootBlackboard()->get<int>("halted"), 1);
}

TEST_F(DecoratorTest, SetBlackboardConvertsToTheEntryType) {
  auto t = make(R"(<Sequence><SetBlackboard value="42" output_key="answer"/><SetBlackboard value="{answer}" output_key="copy"/>
                   <Repeat num_cycles="{answer}"><AlwaysSuccess/></Repeat></Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(t.rootBlackboard()->get<int>("copy"), 42);
}

TEST_F(DecoratorTest, LoopNodesPopOneValuePerTick) {
  auto t = make(R"(<Sequence><Script code="sum := 0.0"/><LoopDouble queue="1.5;2;3.5" value="{v}"><Script code="sum += v"/></LoopDouble></Sequence>)");
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);  // the empty queue: if_empty
  EXPECT_DOUBLE_EQ(*t.rootBlackboard()->get<double>("sum"), 7.0);
  auto shared = std::make_shared<std::deque<std::string>>(std::deque<std::string>{"a", "b"});
  auto t2 = make(R"(<LoopString queue="{names}" value="{name}" if_empty="FAILURE"><AlwaysSuccess/></LoopString>)");
  t2.rootBlackboard()->set("names", Value::object(std::any(shared)));
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(shared->size(), 1u);  // consumed in place, as BT.CPP's SharedQueue
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Running);
  EXPECT_EQ(t2.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(t2.rootBlackboard()->get<std::string>("name"), "b");
  auto empty = make(R"(<LoopInt queue="{nothing}" if_empty="SKIPPED"><AlwaysFailure/></LoopInt>)");
  EXPECT_EQ(empty.tickOnce(), NodeStatus::Skipped);
}

TEST_F(DecoratorTest, EntryUpdatedNodes) {
  auto t = make(R"(<Sequence><SkipUnlessUpdated entry="{goal}"><Leaf id="plan"/></SkipUnlessUpdated><WasEntryUpdated entry="goal"/></Sequence>)");
  auto bb = t.rootBlackboard();
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);  // never written: skipped, then not updated
  bb->set("goal", Value(1.0));
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(leaf("plan").ticks, 1);
  EXPECT_EQ(t.tickOnce(), NodeStatus::Failure);
  EXPECT_EQ(leaf("plan").ticks, 1);
  auto w = make(R"(<WaitValueUpdate entry="{x}"><AlwaysSuccess/></WaitValueUpdate>)");
  EXPECT_EQ(w.tickOnce(), NodeStatus::Running);
  w.rootBlackboard()->set("x", Value(2.0));
  EXPECT_EQ(w.tickOnce(), NodeStatus::Success);
}

}  // namespace
}  // namespace brigade::bt
