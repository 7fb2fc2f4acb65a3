// The readiness gate of the onboard stack: a robot whose LIDAR is silent reports that it is not
// ready (and why), and does not start its mission when the station's go arrives.
#include <gtest/gtest.h>

#include <filesystem>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/map/likelihood_grid.hpp"
#include "brigade/robot/onboard_stack.hpp"
#include "brigade/robot/team_config.hpp"
#include "brigade/sim/prior_map_export.hpp"
#include "brigade/sim/scenario.hpp"

namespace brigade {
namespace {

using std::chrono::milliseconds;

const std::filesystem::path kData = std::filesystem::path(BRIGADE_SOURCE_DIR) / "tests/data/trial/short";

TEST(Readiness, ARobotWhoseLidarIsSilentIsNotReadyAndDoesNotStart) {
  const auto scenario = sim::loadScenario(kData / "short.yaml");
  const map::VoxelGrid prior = sim::priorMapGrid(scenario.world);
  const robot::TeamConfig team = robot::loadTeamConfig(kData / "short.team.yaml");
  const robot::TeamRobot& me = *team.find("m210_1");
  robot::OnboardConfig config = robot::loadOnboardConfig(team.onboardPath(me));
  config.odometry_source = "simulated";  // odometry comes from outside the stack (published below)
  const map::LikelihoodGrid likelihood = map::LikelihoodGrid::build(prior, config.localization.sigma_m);
  const map::NavGrid nav = robot::navigationGrid(config, prior);
  robot::PriorMapView view{&prior, &likelihood, &nav, sim::truthCalibration(scenario)};

  comm::InProcessNetwork net(1);
  comm::Bus bus(net, "m210_1"), station(net, "station");
  robot::OnboardStack stack(bus, team, me, config, view, RandomStream(3));
  std::vector<msgs::RobotState> states;
  std::vector<msgs::TaskEvent> events;
  auto s1 = station.subscribe<msgs::RobotState>("m210_1/state", [&](const msgs::RobotState& s) { states.push_back(s); });
  auto s2 = bus.subscribe<msgs::TaskEvent>("m210_1/task_events", [&](const msgs::TaskEvent& e) { events.push_back(e); });

  // Everything but the LIDAR: the IMU at 100 Hz, odometry at 10 Hz, the autopilot's status.
  std::function<void()> sensors = [&] {
    msgs::Imu imu;
    imu.header = {bus.now(), "m210_1/imu"};
    bus.publish("m210_1/imu", imu);
    if (bus.now().nanoseconds % 100'000'000 == 0) {
      msgs::Odometry odom;
      odom.header = {bus.now(), "odom"};
      odom.pose = me.startPose();
      bus.publish("m210_1/odom", odom);
      msgs::FlightStatus f;
      f.header = {bus.now(), "m210_1/base_link"};
      bus.publish("m210_1/flight_status", f);
    }
    bus.callAfter(milliseconds(10), sensors);
  };
  bus.callAfter(milliseconds(10), sensors);

  comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult> mission(station, "m210_1/mission");
  msgs::MissionGoal goal;
  goal.tree_file = (kData / "short_m210.xml").string();
  goal.inputs = {{"home", "-1;-12;2.5"}, {"landing_zone", "-1;-12;0"}};
  std::optional<comm::GoalState> state;
  comm::ActionClient<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult>::Callbacks cb;
  cb.on_state = [&](comm::GoalState s) { state = s; };
  mission.sendGoal(goal, cb);
  net.runFor(milliseconds(2000));
  msgs::MissionCommand go;
  go.robot = "m210_1";
  go.action = msgs::MissionCommand::Action::Start;
  station.publish("m210_1/mission/go", go);
  net.runFor(milliseconds(8000));

  EXPECT_EQ(state, comm::GoalState::Active);  // the mission is loaded and waits
  EXPECT_FALSE(stack.ready());
  EXPECT_EQ(stack.notReadyBecause(), "no LIDAR scan");
  ASSERT_FALSE(states.empty());
  EXPECT_FALSE(states.back().ready);
  EXPECT_EQ(states.back().not_ready_because, "no LIDAR scan");
  EXPECT_TRUE(events.empty()) << "a task started: " << events.front().task;  // no take-off without the LIDAR
}

}  // namespace
}  // namespace brigade
