// The station on its own, with scripted robots that report states: the launch order and
// delays, the take-off zone lock, readiness, the relay and the separation holds.
#include <gtest/gtest.h>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/station/station.hpp"

namespace brigade::station {
namespace {

using std::chrono::milliseconds;

/// A robot that accepts its mission and reports a scripted state at 2 Hz.
struct FakeRobot {
  using Server = comm::ActionServer<msgs::MissionGoal, msgs::MissionFeedback, msgs::MissionResult>;
  comm::Bus bus;
  std::string name;
  msgs::RobotState state;
  std::optional<double> go_at;
  std::vector<msgs::HoldCommand> holds;
  std::unique_ptr<Server> server;
  Server::HandlePtr goal;
  comm::Subscription go_sub, hold_sub;
  std::shared_ptr<bool> alive = std::make_shared<bool>(true);
  FakeRobot(comm::InProcessNetwork& net, std::string n, Eigen::Vector3d at) : bus(net, n), name(std::move(n)) {
    state.robot = name;
    state.pose.translation() = at;
    state.ready = true;
    server = std::make_unique<Server>(bus, name + "/mission", [this](Server::HandlePtr h) { goal = h; return true; }, [](Server::HandlePtr) {});
    go_sub = bus.subscribe<msgs::MissionCommand>(name + "/mission/go", [this](const msgs::MissionCommand&) {
      if (!go_at) go_at = bus.now().seconds();
    });
    hold_sub = bus.subscribe<msgs::HoldCommand>(name + "/hold", [this](const msgs::HoldCommand& h) { holds.push_back(h); });
    report();
  }
  ~FakeRobot() { *alive = false; }
  void report() {
    state.header.stamp = bus.now();
    bus.publish(name + "/state", state);
    bus.callAfter(milliseconds(500), [this, a = alive] {
      if (*a) report();
    });
  }
};

struct StationTest : ::testing::Test {
  comm::InProcessNetwork net{3};
  comm::Bus bus{net, "station"};
  StationParams params;
  StationTest() {
    params.takeoff_min = {-5, -13};
    params.takeoff_max = {3, -11};
  }
  static StationRobot robot(const std::string& name, bool uav, double delay) {
    StationRobot r;
    r.name = name;
    r.uav = uav;
    r.launch_delay_s = delay;
    r.mission.tree_file = name + ".xml";
    return r;
  }
};

TEST_F(StationTest, LaunchesInOrderWithDelaysAndOneUavInTheTakeoffZoneAtATime) {
  FakeRobot a(net, "m600", {-4, -12, 0}), b(net, "m210_1", {-1, -12, 0}), u(net, "siar", {-7, -8, 0});
  Station station(bus, {robot("m600", true, 2.0), robot("siar", false, 1.0), robot("m210_1", true, 1.0)}, params);
  station.start();
  net.runFor(milliseconds(10000));
  ASSERT_TRUE(a.go_at);
  EXPECT_NEAR(*a.go_at, 2.0, 0.5);
  ASSERT_TRUE(u.go_at);  // the UGV needs no take-off zone
  EXPECT_NEAR(*u.go_at, 3.0, 0.5);
  EXPECT_FALSE(b.go_at) << "the M600 has not taken off yet: the zone is locked";
  a.state.airborne = true;
  a.state.pose.translation() = Eigen::Vector3d(-4, -12, 3);  // airborne but still over the zone
  net.runFor(milliseconds(5000));
  EXPECT_FALSE(b.go_at);
  a.state.pose.translation() = Eigen::Vector3d(-4, -5, 4);  // out of the zone
  net.runFor(milliseconds(3000));
  ASSERT_TRUE(b.go_at);
  EXPECT_GT(*b.go_at, 15.0);
  ASSERT_EQ(station.statistics().launches.size(), 3u);
  EXPECT_EQ(station.statistics().launches[2].robot, "m210_1");
}

TEST_F(StationTest, ARobotThatIsNotReadyIsNotLaunchedAndHoldsUpTheOrder) {
  FakeRobot a(net, "m600", {-4, -12, 0}), u(net, "siar", {-7, -8, 0});
  a.state.ready = false;
  Station station(bus, {robot("m600", true, 0.0), robot("siar", false, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(10000));
  EXPECT_FALSE(a.go_at);
  EXPECT_FALSE(u.go_at);
  a.state.ready = true;
  net.runFor(milliseconds(3000));
  EXPECT_TRUE(a.go_at);
  EXPECT_TRUE(u.go_at);
}

TEST_F(StationTest, HoldsTheLaterUavWhenTwoComeTooCloseAndReleasesIt) {
  FakeRobot a(net, "m600", {10, 0, 5}), b(net, "m210_1", {20, 0, 5});
  a.state.airborne = b.state.airborne = true;
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(3000));
  EXPECT_TRUE(a.holds.empty());
  EXPECT_TRUE(b.holds.empty());
  b.state.pose.translation() = Eigen::Vector3d(14, 0, 5);  // 4 m: inside min + hold margin (5 m)
  net.runFor(milliseconds(2000));
  EXPECT_TRUE(a.holds.empty()) << "the earlier UAV keeps going";
  ASSERT_FALSE(b.holds.empty());
  EXPECT_TRUE(b.holds.back().hold);
  EXPECT_EQ(b.holds.back().keep_clear_of, "m600");
  b.state.pose.translation() = Eigen::Vector3d(18, 0, 5);  // 8 m: beyond hold + release margin
  net.runFor(milliseconds(2000));
  EXPECT_FALSE(b.holds.back().hold);
}

TEST_F(StationTest, RelaysTheTeamAndTheFiresReported) {
  FakeRobot a(net, "m600", {10, 0, 5});
  comm::Bus listener(net, "m210_1");
  std::optional<msgs::TeamState> team;
  auto sub = listener.subscribe<msgs::TeamState>("team/state", [&](const msgs::TeamState& t) { team = t; });
  Station station(bus, {robot("m600", true, 0.0)}, params);
  station.start();
  msgs::FireDetection f;
  f.robot = "m600";
  f.fire_id = 3;
  f.position = {6, -8, 0};
  a.bus.publish("m600/fires", f);
  net.runFor(milliseconds(2000));
  ASSERT_TRUE(team);
  ASSERT_EQ(team->robots.size(), 1u);
  EXPECT_EQ(team->robots[0].robot, "m600");
  ASSERT_EQ(team->fires.size(), 1u);
  EXPECT_EQ(team->fires[0].position, Eigen::Vector3d(6, -8, 0));
}

}  // namespace
}  // namespace brigade::station
