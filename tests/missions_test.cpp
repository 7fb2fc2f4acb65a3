// The paper's missions run end to end on the mission-execution service, with task servers that
// record the goals they get and finish after a few steps: the order of the tasks, the attack
// points computed in the trees, preemption of the exploration when a fire is found, and the
// ForceSuccess around each sub-mission.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/testing/testing.hpp"
#include "brigade/tasks/mission_executor.hpp"
#include "brigade/tasks/task_server.hpp"

namespace brigade::tasks {
namespace {

using std::chrono::milliseconds;

const std::filesystem::path kMissions = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/missions";

/// Every goal the servers received, in order: "take_off 4", "go_to_goal -2.7,3,7.5", ...
struct Journal {
  std::vector<std::string> entries;
  int preempted = 0;
};

template <class G, class F, class R>
struct RecordingTask : Task<G, F, R> {
  Journal& journal;
  std::string name;
  std::function<std::string(const G&)> describe;
  std::function<void(R&)> fill;  ///< the result it succeeds with
  int steps = 3, done = 0;
  RecordingTask(Journal& j, std::string n, std::function<std::string(const G&)> d, std::function<void(R&)> f = {})
      : journal(j), name(std::move(n)), describe(std::move(d)), fill(std::move(f)) {}
  std::string check(const G&) override { return {}; }
  void start(const G& g, Time) override {
    done = 0;
    journal.entries.push_back(name + (describe ? " " + describe(g) : ""));
  }
  TaskStep step(Time, F&, R& r) override {
    if (++done < steps) return TaskStep::Running;
    if (fill) fill(r);
    return TaskStep::Succeeded;
  }
  void stop(R&) override {
    ++journal.preempted;
    journal.entries.push_back(name + " preempted");
  }
};

std::string xyz(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%g,%g,%g", p.x(), p.y(), p.z());
  return buf;
}

struct Team : ::testing::Test {
  comm::InProcessNetwork net{1};
  comm::Bus robot{net, "m600"};
  comm::Bus station{net, "station"};
  Journal journal;
  bool detection_finds = true;
  Eigen::Vector3d next_fire = Eigen::Vector3d(6, -8, 0);

  RecordingTask<TakeOffGoal, TakeOffFeedback, TakeOffResult> take_off{journal, "take_off", [](const TakeOffGoal& g) { return fmt(g.height_m); }};
  RecordingTask<LandGoal, LandFeedback, LandResult> land{journal, "land", {}};
  RecordingTask<GoToGoalGoal, GoToGoalFeedback, GoToGoalResult> go_to{journal, "go_to_goal", [](const GoToGoalGoal& g) { return xyz(g.waypoint); }};
  RecordingTask<FollowPathGoal, FollowPathFeedback, FollowPathResult> follow{journal, "follow_path",
                                                                           [](const FollowPathGoal& g) { return std::to_string(g.waypoints.size()) + " waypoints"; }};
  RecordingTask<FireDetection3DGoal, FireDetection3DFeedback, FireDetection3DResult> detect{
      journal, "fire_detection", {}, [this](FireDetection3DResult& r) {
        r.found = detection_finds;
        r.fire.position = next_fire;
      }};
  RecordingTask<FireExtinguishGoal, FireExtinguishFeedback, FireExtinguishResult> extinguish{
      journal, "fire_extinguish", [](const FireExtinguishGoal& g) { return std::string(toString(g.variant)) + " " + xyz(g.fire_position); }};

  static std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }

  TaskServer<TakeOffGoal, TakeOffFeedback, TakeOffResult> s1{robot, taskAction("m600", "take_off"), take_off, 10};
  TaskServer<LandGoal, LandFeedback, LandResult> s2{robot, taskAction("m600", "land"), land, 10};
  TaskServer<GoToGoalGoal, GoToGoalFeedback, GoToGoalResult> s3{robot, taskAction("m600", "go_to_goal"), go_to, 10};
  TaskServer<FollowPathGoal, FollowPathFeedback, FollowPathResult> s4{robot, taskAction("m600", "follow_path"), follow, 10};
  TaskServer<FireDetection3DGoal, FireDetection3DFeedback, FireDetection3DResult> s5{robot, taskAction("m600", "fire_detection_3d"), detect, 10};
  TaskServer<FireExtinguishGoal, FireExtinguishFeedback, FireExtinguishResult> s6{robot, taskAction("m600", "fire_extinguish"), extinguish, 10};

  std::filesystem::path log_dir;

  /// Runs `mission` on the robot's executor, gives the go after 1 s; returns the final state.
  /// Exploration paths never end on their own: detection decides.
  comm::GoalState run(const std::string& mission) {
    follow.steps = 100000;
    MissionExecutor exec(robot, "m600", MissionExecutorParams{10.0, log_dir});
    comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult> client(station, "m600/mission");
    std::optional<comm::GoalState> final_state;
    comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult>::Callbacks cb;
    cb.on_result = [&](comm::GoalState s, const std::optional<msgs::MissionResult>&) { final_state = s; };
    msgs::MissionGoal g;
    g.tree_file = (kMissions / mission).string();
    g.inputs = {{"home", "-4;-12;4"}, {"landing_zone", "-4;-12;0"}};  // from the team file
    client.sendGoal(g, cb);
    net.runFor(milliseconds(1000));
    EXPECT_TRUE(journal.entries.empty());  // waiting for the station's go
    msgs::MissionCommand go;
    go.robot = "m600";
    go.action = msgs::MissionCommand::Action::Start;
    station.publish("m600/mission/go", go);
    for (int i = 0; i < 600 && !final_state; ++i) net.runFor(milliseconds(100));
    return final_state.value_or(comm::GoalState::Lost);
  }
};

TEST_F(Team, M600MissionRunsItsTasksInThePapersOrder) {
  bool facade = false;
  detect.fill = [&](FireDetection3DResult& r) {
    r.found = true;
    r.fire.position = facade ? Eigen::Vector3d(-0.2, 3.0, 7.5) : Eigen::Vector3d(6, -8, 0);
    facade = true;
  };
  EXPECT_EQ(run("m600.xml"), comm::GoalState::Succeeded);
  const std::vector<std::string> expected = {
      "take_off 4",
      "follow_path 10 waypoints", "fire_detection", "follow_path preempted",  // found: the exploration stops
      "go_to_goal 6,-8,3", "fire_extinguish uav_blanket 6,-8,0",           // 3 m above the outdoor fire
      "follow_path 4 waypoints", "fire_detection", "follow_path preempted",
      "go_to_goal -2.7,3,7.5", "fire_extinguish uav_facade_water -0.2,3,7.5",  // 2.5 m in front of the west facade
      "go_to_goal -4,-12,4", "land"};
  EXPECT_EQ(journal.entries, expected);
}

TEST_F(Team, AFailedSubMissionDoesNotStopTheNext) {
  detection_finds = false;
  EXPECT_EQ(run("m600.xml"), comm::GoalState::Succeeded);
  // Nothing found: no attack, but each sub-mission still ran and the UAV went home and landed.
  ASSERT_GE(journal.entries.size(), 3u);
  EXPECT_EQ(journal.entries[journal.entries.size() - 2], "go_to_goal -4,-12,4");
  EXPECT_EQ(journal.entries.back(), "land");
  EXPECT_EQ(std::count(journal.entries.begin(), journal.entries.end(), "fire_detection"), 2);
  EXPECT_EQ(std::count_if(journal.entries.begin(), journal.entries.end(), [](const std::string& e) { return e.rfind("fire_extinguish", 0) == 0; }), 0);
}

TEST_F(Team, EachRunLeavesABtlogGroot2CanReplay) {
  brigade::testing::TempDir dir;
  log_dir = dir.path();
  EXPECT_EQ(run("siar.xml"), comm::GoalState::Succeeded);
  const bt::BtLog log = bt::readBtLog(dir / "m600.btlog");
  EXPECT_NE(log.tree_xml.find(R"(<WaitForStart name="wait_for_start" _uid="2"/>)"), std::string::npos) << log.tree_xml;
  ASSERT_FALSE(log.transitions.empty());
  // Tree time: the run starts at 0 and the go comes after a second of waiting.
  EXPECT_EQ(log.start_us, 0);
  const auto last = log.transitions.back();
  EXPECT_EQ(last.uid, 1);
  EXPECT_EQ(last.status, bt::NodeStatus::Idle);
  EXPECT_GT(last.offset_us, 1'000'000);
  std::int64_t previous = 0;
  for (const auto& t : log.transitions) {
    EXPECT_GE(t.offset_us, previous);
    previous = t.offset_us;
  }
}

}  // namespace
}  // namespace brigade::tasks
