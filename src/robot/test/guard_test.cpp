// A UAV's on-board safety between the tasks and the autopilot: held by the station it backs away
// only into free space and otherwise holds its place; airborne with no task commanding it, it
// holds its place until a task or a landing takes over.
#include <gtest/gtest.h>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/robot/bus_platform.hpp"
#include "brigade/robot/separation_guard.hpp"

namespace brigade::robot {
namespace {

using std::chrono::milliseconds;

/// 20 x 20 x 10 m at 0.2 m with a wall in x 10..10.2, inflated by 1 m.
map::NavGrid wallGrid() {
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(0, 0, 0);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(100, 100, 50);
  std::vector<std::uint8_t> obstacle(g.cellCount(), 0);
  for (int y = 0; y < g.size.y(); ++y)
    for (int z = 0; z < g.size.z(); ++z) obstacle[g.indexOf({50, y, z})] = 1;
  return map::NavGrid(g, std::move(obstacle), map::NavGridParams{.inflation_m = 1.0});
}

struct GuardTest : ::testing::Test {
  comm::InProcessNetwork net{3};
  comm::Bus bus{net, "m210_1"};
  map::NavGrid grid = wallGrid();
  /// The station holds m210_1 for `other` at `other_at` (empty: braked, the team state without it).
  void holdFor(const std::string& other, const Eigen::Vector3d& other_at) {
    msgs::TeamState t;
    t.header.stamp = net.now();
    msgs::RobotState r;
    r.robot = other;
    r.pose.translation() = other_at;
    r.airborne = true;
    if (!other.empty()) t.robots.push_back(r);
    bus.publish("team/state", t);
    msgs::HoldCommand h;
    h.header.stamp = net.now();
    h.robot = "m210_1";
    h.keep_clear_of = other;
    bus.publish("m210_1/hold", h);
    net.runFor(milliseconds(10));
  }
  /// `robot` reports itself (`<robot>/state`), airborne at `where`.
  void report(const std::string& robot, const Eigen::Vector3d& where, bool held = false) {
    msgs::RobotState r;
    r.header.stamp = net.now();
    r.robot = robot;
    r.airborne = true;
    r.held = held;
    r.pose.translation() = where;
    bus.publish(robot + "/state", r);
    net.runFor(milliseconds(10));
  }
  /// The station's last word (an empty team state) now.
  void teamStateNow() {
    msgs::TeamState t;
    t.header.stamp = net.now();
    bus.publish("team/state", t);
  }
  static Pose3 at(const Eigen::Vector3d& p) {
    Pose3 pose = Pose3::Identity();
    pose.translation() = p;
    return pose;
  }
  static msgs::VelocityCommand forward() {
    msgs::VelocityCommand c;
    c.header.frame_id = "map";
    c.linear = Eigen::Vector3d(1, 0, 0);
    return c;
  }
};

TEST_F(GuardTest, HeldItBacksAwayIntoFreeSpace) {
  SeparationGuard guard(bus, "m210_1", {}, {}, &grid);
  holdFor("m210_2", {3, 5, 4});
  ASSERT_TRUE(guard.held());
  const auto v = guard.filter(forward(), at({5, 5, 4})).linear;
  EXPECT_GT(v.x(), 0.5);  // away from the other UAV, along +x, with the wall 5 m off
}

TEST_F(GuardTest, HeldWithAWallBehindItHoldsItsPlaceInstead) {
  // The other UAV is on the open side: backing away means flying into the wall 1.7 m behind.
  SeparationGuard guard(bus, "m210_1", {}, {}, &grid);
  holdFor("m210_2", {6.5, 5, 4});
  const auto first = guard.filter(forward(), at({8.3, 5, 4})).linear;
  EXPECT_LT(first.norm(), 1e-9);  // at the hold point: no velocity, neither away nor forward
  // Pushed 0.3 m towards the wall by a gust, it comes back to where the hold found it.
  const auto pushed = guard.filter(forward(), at({8.6, 5, 4})).linear;
  EXPECT_LT(pushed.x(), -0.2);
  // Without the map it backs away as before (the only choice it knows).
  SeparationGuard blind(bus, "m210_1", {}, {});
  EXPECT_GT(blind.filter(forward(), at({8.3, 5, 4})).linear.x(), 0.5);
}

TEST_F(GuardTest, AHoldThatFindsItInAWindowStartsOnceItIsThrough) {
  // Inside the wall's inflation (flying out of a window, +x) or within 0.6 m of it: the task's
  // command goes on until the UAV is clear of both, then the hold holds (and brings it back if a
  // gust pushes it in).
  SeparationGuard guard(bus, "m210_1", {}, {}, &grid);
  holdFor("m210_2", {6.0, 5, 4});
  EXPECT_NEAR(guard.filter(forward(), at({10.6, 5, 4})).linear.x(), 1.0, 1e-9);
  EXPECT_NEAR(guard.filter(forward(), at({11.1, 5, 4})).linear.x(), 1.0, 1e-9);
  EXPECT_NEAR(guard.filter(forward(), at({11.5, 5, 4})).linear.x(), 1.0, 1e-9);  // 1.4 m off the wall's cells
  EXPECT_GT(guard.filter(forward(), at({11.8, 5, 4})).linear.x(), 0.5);  // clear: backs away, +x
  EXPECT_GT(guard.filter(forward(), at({11.0, 5, 4})).linear.x(), 0.2);  // pushed back in: back out
}

TEST_F(GuardTest, WithoutNewsOfTheTeamItKeepsToItsBandAndStillCorrectsInsideIt) {
  // No team state: the band [2, 5] holds. A second from its top, a climb slows to reach it in a
  // second (a stop there left the tracker no way up while a gust pressed it down: default seed
  // 7's M600 sank into the annex's AC unit); inside, commands pass; above, it comes back down.
  SeparationGuard guard(bus, "m210_1", GroundBox{{0, 0}, {20, 20}}, {2.0, 5.0}, &grid);
  ASSERT_TRUE(guard.teamStale());
  msgs::VelocityCommand up;
  up.header.frame_id = "map";
  up.linear = Eigen::Vector3d(0, 0, 1.0);
  EXPECT_NEAR(guard.filter(up, at({5, 5, 4.6})).linear.z(), 0.4, 1e-9);
  up.linear.z() = 0.3;
  EXPECT_NEAR(guard.filter(up, at({5, 5, 4.6})).linear.z(), 0.3, 1e-9);
  EXPECT_NEAR(guard.filter(up, at({5, 5, 5.3})).linear.z(), -0.5, 1e-9);
  // And the sector's edge alike.
  EXPECT_NEAR(guard.filter(forward(), at({19.5, 5, 4})).linear.x(), 0.5, 1e-9);
}

TEST_F(GuardTest, WithTheStationLateItYieldsToAnEarlierUavItHearsDirectly) {
  // The station's last word is 2 s old: the UAV launched before this one, reporting itself 3 m
  // ahead, is backed away from as the station would have had it; 10 m off, commands pass.
  SeparationGuard guard(bus, "m210_1", {}, {}, &grid);
  guard.watchPeers({"m600"});
  teamStateNow();
  net.runFor(milliseconds(2000));
  ASSERT_TRUE(guard.teamLate());
  ASSERT_FALSE(guard.teamStale());
  report("m600", {6.0, 5, 4});
  EXPECT_FALSE(guard.held());
  EXPECT_LT(guard.filter(forward(), at({3.0, 5, 4})).linear.x(), -0.5);
  EXPECT_TRUE(guard.held());  // the tasks see it held (FlyThrough backs out, GoToGoal waits)
  // Held, it backs away until the release distance (6.5 m), not only to the clear distance (6 m):
  // hovering between the two it would stay held while the peer hovered.
  report("m600", {9.2, 5, 4});
  EXPECT_LT(guard.filter(forward(), at({3.0, 5, 4})).linear.x(), -0.5);
  report("m600", {9.8, 5, 4});
  EXPECT_NEAR(guard.filter(forward(), at({3.0, 5, 4})).linear.x(), 1.0, 1e-9);
  EXPECT_FALSE(guard.held());
  SeparationGuard other(bus, "m210_1", {}, {}, &grid);
  other.watchPeers({"m600"});
  report("m600", {13.0, 5, 4});
  EXPECT_NEAR(other.filter(forward(), at({3.0, 5, 4})).linear.x(), 1.0, 1e-9);
  // 4 m off with the wall between them (a slab between floors, as the station sees it): not held.
  SeparationGuard beyond(bus, "m210_1", {}, {}, &grid);
  beyond.watchPeers({"m600"});
  report("m600", {12.0, 5, 4});
  EXPECT_NEAR(beyond.filter(forward(), at({8.0, 5, 4})).linear.x(), 1.0, 1e-9);
  EXPECT_FALSE(beyond.held());
}

TEST_F(GuardTest, HeldBesideTheWallItsTaskGoesOnButNotTowardsTheOtherUav) {
  // 1.3 m from the wall's cell centres, within the inflation (1 m) plus the hold's margin: the
  // hold waits, the task's commands pass, less the part that closes on the UAV 3 m south.
  SeparationGuard guard(bus, "m210_1", {}, {}, &grid);
  holdFor("m600", {8.8, 2, 4});
  ASSERT_TRUE(guard.besideStructure({8.8, 5, 4}));
  ASSERT_FALSE(guard.blockedAt({8.8, 5, 4}));
  msgs::VelocityCommand towards = forward();
  towards.linear = Eigen::Vector3d(-0.5, -1.5, 0);
  const auto v = guard.filter(towards, at({8.8, 5, 4})).linear;
  EXPECT_NEAR(v.x(), -0.5, 1e-9);
  EXPECT_NEAR(v.y(), 0.0, 1e-9);
  EXPECT_NEAR(guard.filter(forward(), at({8.8, 5, 4})).linear.x(), 1.0, 1e-9);  // not closing: as it was
}

TEST_F(GuardTest, WithoutTheStationItBrakesForALaterUavHeldNearby) {
  // No word from the station: the UAV launched after this one reports itself held 3 m off, so
  // this one hovers (as the station's brake would have it); not held, it passes.
  SeparationGuard guard(bus, "m600", {}, {}, &grid);
  guard.watchPeers({}, {"m210_1"});
  report("m210_1", {6.0, 5, 4}, false);
  EXPECT_NEAR(guard.filter(forward(), at({3.0, 5, 4})).linear.x(), 1.0, 1e-9);
  EXPECT_FALSE(guard.held());
  report("m210_1", {6.0, 5, 4}, true);
  EXPECT_LT(guard.filter(forward(), at({3.0, 5, 4})).linear.norm(), 1e-9);
  EXPECT_TRUE(guard.held());
}

TEST_F(GuardTest, BrakedWithTheStationLateItHoversRatherThanBackingOff) {
  // The station brakes this UAV (hold with no one to keep clear of) and then falls silent for
  // 2 s: a peer it hears 3 m off does not turn the hover into a back-off.
  SeparationGuard guard(bus, "m210_1", {}, {}, &grid);
  guard.watchPeers({"m600"});
  holdFor("", Eigen::Vector3d::Zero());  // braked: no one to keep clear of
  net.runFor(milliseconds(2000));
  ASSERT_TRUE(guard.teamLate());
  report("m600", {6.0, 5, 4});
  EXPECT_LT(guard.filter(forward(), at({3.0, 5, 4})).linear.norm(), 1e-9);
  EXPECT_TRUE(guard.held());
}

TEST(BusPlatformIdleHold, AnAirborneUavNoTaskCommandsHoldsItsPlace) {
  comm::InProcessNetwork net{3};
  comm::Bus bus{net, "m210_1"};
  BusPlatform platform(bus, "m210_1", true);
  std::vector<msgs::VelocityCommand> sent;
  auto sub = bus.subscribe<msgs::VelocityCommand>("m210_1/cmd_vel", [&](const msgs::VelocityCommand& c) { sent.push_back(c); });
  msgs::Pose correction;
  correction.header.stamp = net.now();
  bus.publish("m210_1/map_to_odom", correction);
  msgs::FlightStatus status;
  status.mode = msgs::FlightStatus::Mode::InAir;
  bus.publish("m210_1/flight_status", status);
  // The UAV drifts east at 0.3 m/s (a gust) while nothing commands it.
  auto fly = [&](double seconds) {
    for (int i = 0; i < static_cast<int>(seconds * 10); ++i) {
      net.runFor(milliseconds(100));
      msgs::Odometry o;
      o.header.stamp = net.now();
      o.pose.translation() = Eigen::Vector3d(0.3 * net.now().seconds(), 0, 5);
      bus.publish("m210_1/odom", o);
    }
    net.runFor(milliseconds(10));
  };
  msgs::VelocityCommand task;
  task.header = {net.now(), "map"};
  platform.sendVelocity(task);
  net.runFor(milliseconds(10));
  sent.clear();
  fly(0.8);
  EXPECT_TRUE(sent.empty()) << "a task commanded it 0.8 s ago";
  fly(2.0);
  ASSERT_FALSE(sent.empty());
  EXPECT_LT(sent.back().linear.x(), -0.2) << "back west, towards where the idle hold began";
  // A landing is the autopilot's: no hold commands while it lands.
  platform.sendFlightMode(msgs::FlightModeCommand::Action::Land);
  fly(0.2);
  sent.clear();
  fly(3.0);
  EXPECT_TRUE(sent.empty());
}

}  // namespace
}  // namespace brigade::robot
