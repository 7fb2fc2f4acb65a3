// The task framework end to end over the Bus: SimpleActionServer semantics and their mapping
// to BT results, halting preempts, the mission-execution service, and the motion tasks on a
// kinematic robot and a grid with a wall.
#include <gtest/gtest.h>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/map/nav_grid.hpp"
#include "brigade/tasks/mission_executor.hpp"
#include "brigade/tasks/motion_tasks.hpp"

namespace brigade::tasks {
namespace {

using std::chrono::milliseconds;

/// A TakeOff task whose outcome the test sets: it runs for `steps` steps, then succeeds or aborts.
struct ScriptedTakeOff : Task<TakeOffGoal, TakeOffFeedback, TakeOffResult> {
  std::string refuse;
  int steps = 3;
  bool abort = false;
  int started = 0, stopped = 0, stepped = 0;
  std::string check(const TakeOffGoal&) override { return refuse; }
  void start(const TakeOffGoal&, Time) override {
    ++started;
    stepped = 0;
  }
  TaskStep step(Time, TakeOffFeedback& f, TakeOffResult& r) override {
    f.height_m = ++stepped;
    r.height_m = stepped;
    if (stepped < steps) return TaskStep::Running;
    return abort ? TaskStep::Aborted : TaskStep::Succeeded;
  }
  void stop(TakeOffResult&) override { ++stopped; }
};

struct TaskFixture : ::testing::Test {
  comm::InProcessNetwork net{1};
  comm::Bus bus{net, "uav1"};
  ScriptedTakeOff task;
  TaskServer<TakeOffGoal, TakeOffFeedback, TakeOffResult> server{bus, taskAction("uav1", "take_off"), task, 10.0};
  RobotTaskClients clients{bus, "uav1"};
  bt::BehaviorTreeFactory factory;
  TaskFixture() { registerMissionNodes(factory, &clients); }

  /// Ticks at 10 Hz of simulated time until the root completes (or 100 ticks).
  bt::NodeStatus run(bt::Tree& tree, int* ticks = nullptr) {
    bt::NodeStatus s = bt::NodeStatus::Running;
    int n = 0;
    for (; n < 100 && s == bt::NodeStatus::Running; ++n) {
      s = tree.tickOnce();
      net.runFor(milliseconds(100));
    }
    if (ticks) *ticks = n;
    return s;
  }
  bt::Tree make(const std::string& body) {
    bt::Tree t = factory.createTreeFromText(R"(<root BTCPP_format="4"><BehaviorTree ID="M">)" + body + "</BehaviorTree></root>");
    t.setClock(&net.clock());
    return t;
  }
};

TEST_F(TaskFixture, SucceededIsSuccessAndTheTaskRunsAtItsRate) {
  auto tree = make(R"(<TakeOff height="4"/>)");
  int ticks = 0;
  EXPECT_EQ(run(tree, &ticks), bt::NodeStatus::Success);
  EXPECT_EQ(task.started, 1);
  EXPECT_EQ(task.stepped, 3);
  EXPECT_LE(ticks, 6);
}

TEST_F(TaskFixture, NotAcceptedAbortedAndPreemptedAreFailure) {
  task.refuse = "not ready";
  auto t1 = make(R"(<TakeOff/>)");
  EXPECT_EQ(run(t1), bt::NodeStatus::Failure);
  EXPECT_EQ(task.started, 0);
  EXPECT_EQ(server.lastRejection(), "not ready");
  task.refuse.clear();
  task.abort = true;
  auto t2 = make(R"(<TakeOff/>)");
  EXPECT_EQ(run(t2), bt::NodeStatus::Failure);
  EXPECT_EQ(task.started, 1);
}

TEST_F(TaskFixture, HaltingTheNodePreemptsTheGoal) {
  task.steps = 1000;
  auto tree = make(R"(<ReactiveSequence><ScriptCondition code="go"/><TakeOff/></ReactiveSequence>)");
  tree.rootBlackboard()->set("go", bt::Value(true));
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(tree.tickOnce(), bt::NodeStatus::Running);
    net.runFor(milliseconds(100));
  }
  EXPECT_TRUE(server.busy());
  tree.rootBlackboard()->set("go", bt::Value(false));
  EXPECT_EQ(tree.tickOnce(), bt::NodeStatus::Failure);
  net.runFor(milliseconds(100));
  EXPECT_EQ(task.stopped, 1);
  EXPECT_FALSE(server.busy());
}

TEST_F(TaskFixture, MathOperationCheckBoolAndWait) {
  auto tree = make(R"(<Sequence>
      <MathOperation a="1;2;3" b="0;0;3" operator="+" result="{attack}"/>
      <MathOperation a="{attack}" b="2" operator="*" result="{twice}"/>
      <MathOperation a="10" b="4" operator="-" result="{six}"/>
      <Script code="ok := six == 6"/>
      <CheckBool value="{ok}"/>
      <Wait seconds="0.35"/>
    </Sequence>)");
  int ticks = 0;
  EXPECT_EQ(run(tree, &ticks), bt::NodeStatus::Success);
  EXPECT_TRUE(tree.rootBlackboard()->get<Eigen::Vector3d>("twice")->isApprox(Eigen::Vector3d(2, 4, 12)));
  EXPECT_EQ(ticks, 5);  // the Wait spans 0.35 s of simulated time at 10 Hz
  auto bad = make(R"(<MathOperation a="1;2;3" b="x" operator="+" result="{r}"/>)");
  EXPECT_THROW(bad.tickOnce(), Error);
  auto no = make(R"(<CheckBool value="false"/>)");
  EXPECT_EQ(no.tickOnce(), bt::NodeStatus::Failure);
}

TEST_F(TaskFixture, WaitForStartWaitsForTheStation) {
  auto tree = make(R"(<Sequence><WaitForStart/><AlwaysSuccess/></Sequence>)");
  comm::Bus station(net, "station");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(tree.tickOnce(), bt::NodeStatus::Running);
  msgs::MissionCommand go;
    go.robot = "uav1";
    go.action = msgs::MissionCommand::Action::Start;
    station.publish("uav1/mission/go", go);
  net.runFor(milliseconds(100));
  EXPECT_EQ(tree.tickOnce(), bt::NodeStatus::Success);
}

TEST(MissionExecutor, RunsATreeSentAsAGoalAndStopsItOnCancel) {
  comm::InProcessNetwork net(1);
  comm::Bus robot(net, "siar");
  comm::Bus station(net, "station");
  MissionExecutor exec(robot, "siar");
  comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult> client(station, "siar/mission");
  std::optional<comm::GoalState> final_state;
  std::optional<msgs::MissionResult> result;
  std::string running;
  auto send = [&](const std::string& body) {
    final_state.reset();
    comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult>::Callbacks cb;
    cb.on_feedback = [&](const msgs::MissionFeedback& f) { running = f.running_node; };
    cb.on_result = [&](comm::GoalState s, const std::optional<msgs::MissionResult>& r) {
      final_state = s;
      result = r;
    };
    msgs::MissionGoal g;
    g.tree_xml = R"(<root BTCPP_format="4"><BehaviorTree ID="M">)" + body + "</BehaviorTree></root>";
    return client.sendGoal(g, cb);
  };
  send(R"(<Sequence><Wait name="pause" seconds="1"/><AlwaysSuccess/></Sequence>)");
  net.runFor(milliseconds(500));
  EXPECT_EQ(running, "pause");
  net.runFor(milliseconds(1000));
  ASSERT_TRUE(final_state);
  EXPECT_EQ(*final_state, comm::GoalState::Succeeded);
  EXPECT_EQ(result->status, "SUCCESS");

  send(R"(<Unknown/>)");
  net.runFor(milliseconds(100));
  EXPECT_EQ(*final_state, comm::GoalState::Rejected);

  const auto id = send(R"(<Wait seconds="100"/>)");
  net.runFor(milliseconds(300));
  EXPECT_TRUE(exec.running());
  client.cancel(id);
  net.runFor(milliseconds(100));
  EXPECT_EQ(*final_state, comm::GoalState::Preempted);
  EXPECT_FALSE(exec.running());
}

/// A robot that moves exactly as commanded (velocity in map frame for UAVs, body vx and yaw rate
/// for the UGV), stepped by the test.
struct KinematicRobot : Platform {
  bool uav = true;
  PlatformState s;
  msgs::VelocityCommand last;
  bool takeoff_requested = false;
  bool isUav() const override { return uav; }
  PlatformState state() const override { return s; }
  void sendVelocity(const msgs::VelocityCommand& c) override { last = c; }
  void sendFlightMode(msgs::FlightModeCommand::Action a) override {
    if (a == msgs::FlightModeCommand::Action::TakeOff) takeoff_requested = true;
    else s.airborne = false;
  }
  void advance(double dt, Time now) {
    if (takeoff_requested && !s.airborne) {
      takeoff_requested = false;
      s.airborne = true;
      s.pose.translation().z() += 1.0;  // the autopilot's own take-off climbs a metre
    }
    if (uav) {
      s.pose.translation() += last.linear * dt;
    } else {
      const double yaw = std::atan2(s.pose.linear()(1, 0), s.pose.linear()(0, 0)) + last.yaw_rate * dt;
      s.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      s.pose.translation() += Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0) * last.linear.x() * dt;
    }
    s.stamp = now;
  }
};

/// A 20 x 20 m floor at 0.2 m with a wall across the middle (open at its north end) and a closed
/// box around (15, 3).
map::NavGrid floorWithWall() {
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(0, 0, 0);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(100, 100, 1);
  std::vector<std::uint8_t> occupied(g.cellCount(), 0);
  auto set = [&](int x, int y) { occupied[static_cast<std::size_t>(y * 100 + x)] = 1; };
  for (int y = 0; y < 75; ++y) set(50, y);
  for (int i = 70; i <= 80; ++i) set(i, 10), set(i, 20), set(70, i - 60), set(80, i - 60);
  return map::NavGrid(g, occupied, map::NavGridParams{.inflation_m = 0.3, .unknown_is_obstacle = false});
}

TEST(MotionTasks, GoToGoalGoesAroundTheWallAndRefusesAnEnclosedGoal) {
  const map::NavGrid grid = floorWithWall();
  planning::GlobalPlanner planner(grid, {});
  KinematicRobot robot;
  robot.uav = false;
  robot.s.localized = true;
  robot.s.pose.translation() = Eigen::Vector3d(5, 5, 0.1);
  GoToGoalTask task(robot, planner);
  GoToGoalGoal goal;
  goal.waypoint = Eigen::Vector3d(15, 12, 0);
  ASSERT_EQ(task.check(goal), "");
  Time now;
  task.start(goal, now);
  TaskStep s = TaskStep::Running;
  GoToGoalFeedback f;
  GoToGoalResult r;
  double min_wall_gap = 1e9;
  for (int i = 0; i < 2000 && s == TaskStep::Running; ++i) {
    now += milliseconds(50);
    robot.advance(0.05, now);
    s = task.step(now, f, r);
    const auto& p = robot.s.pose.translation();
    if (p.y() < 15) min_wall_gap = std::min(min_wall_gap, std::abs(p.x() - 10.1));
  }
  EXPECT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_LT((robot.s.pose.translation() - Eigen::Vector3d(15, 12, 0.1)).head<2>().norm(), 0.5);
  EXPECT_GT(min_wall_gap, 0.2);  // it went round the wall's north end, not through it
  GoToGoalGoal enclosed;
  enclosed.waypoint = Eigen::Vector3d(15, 3, 0);
  EXPECT_NE(task.check(enclosed).find("no path"), std::string::npos);
}

TEST(MotionTasks, TakeOffLandAndTheirRefusals) {
  KinematicRobot robot;
  robot.s.pose.translation() = Eigen::Vector3d(0, 0, 0.2);
  TakeOffTask take_off(robot);
  EXPECT_NE(take_off.check({3.0}).find("not ready"), std::string::npos);
  robot.s.localized = true;
  ASSERT_EQ(take_off.check({3.0}), "");
  Time now;
  take_off.start({3.0}, now);
  TaskStep s = TaskStep::Running;
  TakeOffFeedback f;
  TakeOffResult r;
  for (int i = 0; i < 500 && s == TaskStep::Running; ++i) {
    now += milliseconds(50);
    robot.advance(0.05, now);
    s = take_off.step(now, f, r);
  }
  EXPECT_EQ(s, TaskStep::Succeeded);
  EXPECT_NEAR(robot.s.pose.translation().z(), 3.2, 0.3);
  EXPECT_NE(take_off.check({3.0}).find("already airborne"), std::string::npos);
  LandTask land(robot);
  ASSERT_EQ(land.check({}), "");
  land.start({}, now);
  LandFeedback lf;
  LandResult lr;
  robot.advance(0.05, now);
  EXPECT_EQ(land.step(now, lf, lr), TaskStep::Succeeded);
  EXPECT_NE(land.check({}).find("already on the ground"), std::string::npos);
  KinematicRobot ugv;
  ugv.uav = false;
  EXPECT_NE(TakeOffTask(ugv).check({2.0}).find("does not fly"), std::string::npos);
}

}  // namespace
}  // namespace brigade::tasks
