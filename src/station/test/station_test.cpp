// The station on its own, with scripted robots that report states: the launch order and
// delays, the take-off zone lock, readiness, the relay, the separation holds and re-tasking
// (offers of unclaimed fires, bids, the award to the cheapest).
#include <gtest/gtest.h>

#include <map>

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
  std::vector<msgs::MissionGoal> goals;  ///< every goal received, in order
  std::optional<double> bid_cost;        ///< what it bids on offers (none: it refuses)
  std::vector<msgs::FireOffer> offers;
  comm::Subscription go_sub, hold_sub, offer_sub;
  std::shared_ptr<bool> alive = std::make_shared<bool>(true);
  FakeRobot(comm::InProcessNetwork& net, std::string n, Eigen::Vector3d at) : bus(net, n), name(std::move(n)) {
    state.robot = name;
    state.pose.translation() = at;
    state.ready = true;
    state.water_litres = 10;
    server = std::make_unique<Server>(bus, name + "/mission", [this](Server::HandlePtr h) {
      goal = h;
      goals.push_back(h->goal());
      return true;
    }, [](Server::HandlePtr) {});
    offer_sub = bus.subscribe<msgs::FireOffer>("team/fire_offer", [this](const msgs::FireOffer& o) {
      offers.push_back(o);
      msgs::FireBid b;
      b.robot = name;
      b.offer_id = o.offer_id;
      b.refused = !bid_cost;
      b.refusal = bid_cost ? "" : "no tree";
      b.path_cost_m = bid_cost.value_or(0);
      b.tree_id = "OfferedFacadeFire";
      b.inputs = {{"attack_point", "6;-10.5;2.5"}, {"facing", "1.5708"}};
      bus.publish(name + "/fire_bid", b);
    });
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

TEST_F(StationTest, TheNextUavWaitsUntilTheLastOneIsPastTheHoldDistanceFromItsStart) {
  // Out of the zone but 3.6 m from the next UAV's start (just north of the zone, where the first
  // one climbs): separation is not checked inside the zone, so a launch now would leave the zone
  // already closer than the minimum. It waits until the first is past min + hold margin (5 m).
  FakeRobot a(net, "m600", {-4, -12, 0}), b(net, "m210_1", {-1, -12, 0});
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(3000));
  ASSERT_TRUE(a.go_at);
  a.state.airborne = true;
  a.state.pose.translation() = Eigen::Vector3d(-1, -9, 2);
  net.runFor(milliseconds(5000));
  EXPECT_FALSE(b.go_at) << "3.6 m from its start";
  a.state.pose.translation() = Eigen::Vector3d(-1, -6, 4);  // 7.2 m
  net.runFor(milliseconds(3000));
  EXPECT_TRUE(b.go_at);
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

TEST_F(StationTest, HoldsTheLaterUavWhenTwoComeTooCloseBrakesTheEarlierOneAndReleasesThem) {
  FakeRobot a(net, "m600", {10, 0, 5}), b(net, "m210_1", {20, 0, 5});
  a.state.airborne = b.state.airborne = true;
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(3000));
  EXPECT_TRUE(a.holds.empty());
  EXPECT_TRUE(b.holds.empty());
  b.state.pose.translation() = Eigen::Vector3d(14, 0, 5);  // 4 m: inside min + hold margin (5 m)
  net.runFor(milliseconds(2000));
  ASSERT_FALSE(b.holds.empty());
  EXPECT_TRUE(b.holds.back().hold);
  EXPECT_EQ(b.holds.back().keep_clear_of, "m600");  // it backs away from the earlier one
  // The earlier one hovers meanwhile (braked: no one to back away from): the later one backs off
  // slower than it flies.
  ASSERT_FALSE(a.holds.empty());
  EXPECT_TRUE(a.holds.back().hold);
  EXPECT_EQ(a.holds.back().keep_clear_of, "");
  b.state.pose.translation() = Eigen::Vector3d(15.6, 0, 5);  // 5.6 m: past hold + brake release (5.5 m)
  net.runFor(milliseconds(2000));
  EXPECT_FALSE(a.holds.back().hold) << "the earlier one moves on";
  EXPECT_TRUE(b.holds.back().hold) << "the later one waits for hold + release margin (6.5 m)";
  b.state.pose.translation() = Eigen::Vector3d(18, 0, 5);  // 8 m: beyond hold + release margin
  net.runFor(milliseconds(2000));
  EXPECT_FALSE(b.holds.back().hold);
  EXPECT_FALSE(a.holds.back().hold);
}

TEST_F(StationTest, AHeldPairThatWaitsForEachOtherSwapsUntilItIsApart) {
  // The later UAV, held 4 m from the braked earlier one, cannot back away (a wall behind it): after
  // deadlock_s (10 s) the earlier one yields and backs away from it, the later one goes first;
  // once they are apart (after swap_s) the order is the launch order again.
  FakeRobot a(net, "m600", {10, 0, 5}), b(net, "m210_1", {14, 0, 5});
  a.state.airborne = b.state.airborne = true;
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(9000));
  ASSERT_FALSE(b.holds.empty());
  EXPECT_TRUE(b.holds.back().hold);
  EXPECT_EQ(b.holds.back().keep_clear_of, "m600");
  EXPECT_EQ(a.holds.back().keep_clear_of, "");  // braked
  net.runFor(milliseconds(3000));
  EXPECT_EQ(station.statistics().swaps, 1u);
  EXPECT_TRUE(a.holds.back().hold);
  EXPECT_EQ(a.holds.back().keep_clear_of, "m210_1") << "the earlier one backs away now";
  EXPECT_EQ(b.holds.back().keep_clear_of, "") << "the later one is braked while the other is near";
  a.state.pose.translation() = Eigen::Vector3d(8, 0, 5);  // 6 m: past the brake's release
  net.runFor(milliseconds(2000));
  EXPECT_FALSE(b.holds.back().hold) << "the later one goes first";
  a.state.pose.translation() = Eigen::Vector3d(4, 0, 5);  // 10 m apart
  net.runFor(milliseconds(31000));
  b.state.pose.translation() = Eigen::Vector3d(6, 0, 5);  // 2 m: the launch order holds again
  net.runFor(milliseconds(2000));
  EXPECT_EQ(b.holds.back().keep_clear_of, "m600");
  EXPECT_EQ(station.statistics().swaps, 1u);
}

TEST_F(StationTest, AHeldUavKeepsClearOfTheNearestAndEveryUavNearAHeldOneIsBraked) {
  // m210_2 is held for the M600; then the M600 moves off and m210_1 comes within 3 m of it: it
  // keeps clear of m210_1 now, and m210_1 (earlier in the order) hovers.
  FakeRobot a(net, "m600", {10, 0, 5}), b(net, "m210_1", {30, 0, 5}), c(net, "m210_2", {14, 0, 5});
  a.state.airborne = b.state.airborne = c.state.airborne = true;
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0), robot("m210_2", true, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(2000));
  ASSERT_FALSE(c.holds.empty());
  EXPECT_EQ(c.holds.back().keep_clear_of, "m600");
  a.state.pose.translation() = Eigen::Vector3d(-10, 0, 5);
  b.state.pose.translation() = Eigen::Vector3d(17, 0, 5);
  net.runFor(milliseconds(2000));
  EXPECT_TRUE(c.holds.back().hold);
  EXPECT_EQ(c.holds.back().keep_clear_of, "m210_1");
  ASSERT_FALSE(b.holds.empty());
  EXPECT_TRUE(b.holds.back().hold);
  EXPECT_EQ(b.holds.back().keep_clear_of, "");
  EXPECT_FALSE(a.holds.back().hold);
}

TEST_F(StationTest, TwoUavsClosingFastAreHeldBeforeTheyAreWithinTheHoldDistance) {
  // 8 m apart, closing at 4 m/s: within 1.5 s they would be 2 m apart. Held now, on the closest
  // approach, not once inside 5 m (stopping from 2 m/s each takes metres). Moving apart as fast
  // at the same distance, they are not.
  FakeRobot a(net, "m600", {10, 0, 5}), b(net, "m210_1", {18, 0, 5});
  a.state.airborne = b.state.airborne = true;
  a.state.velocity = Eigen::Vector3d(2, 0, 0);
  b.state.velocity = Eigen::Vector3d(-2, 0, 0);
  {
    Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0)}, params);
    station.start();
    net.runFor(milliseconds(1000));
    ASSERT_FALSE(b.holds.empty());
    EXPECT_TRUE(b.holds.back().hold);
  }
  b.holds.clear();
  a.state.velocity = Eigen::Vector3d(-2, 0, 0);
  b.state.velocity = Eigen::Vector3d(2, 0, 0);
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(1000));
  EXPECT_TRUE(b.holds.empty());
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

TEST_F(StationTest, RelaysTheAnemometersMeanOverItsWindow) {
  // Readings of 3 m/s east for 70 s, then 1 m/s: the relay is the mean of the last 60 s.
  comm::Bus mast(net, "station_mast"), listener(net, "m210_1");
  std::optional<msgs::TeamState> team;
  auto sub = listener.subscribe<msgs::TeamState>("team/state", [&](const msgs::TeamState& t) { team = t; });
  Station station(bus, {}, params);
  station.start();
  net.runFor(milliseconds(1000));
  ASSERT_TRUE(team);
  EXPECT_EQ(team->wind_samples, 0);  // no anemometer yet
  for (int k = 0; k < 100; ++k) {
    msgs::Wind w;
    w.header.stamp = mast.now();
    w.velocity = Eigen::Vector3d(k < 70 ? 3.0 : 1.0, (k % 2) ? 0.5 : -0.5, 0.0);
    mast.publish("station/wind", w);
    net.runFor(milliseconds(1000));
  }
  ASSERT_TRUE(team);
  EXPECT_GE(team->wind_samples, 59);
  EXPECT_LE(team->wind_samples, 61);
  // 30 readings of 1 and about 30 of 3 in the window; the alternating north-south part averages out.
  EXPECT_NEAR(team->wind.x(), (30 * 1.0 + (team->wind_samples - 30) * 3.0) / team->wind_samples, 0.05);
  EXPECT_NEAR(team->wind.y(), 0.0, 0.02);
}

/// A fire report as a robot sends it on <robot>/fires.
msgs::FireDetection fireReport(const std::string& robot, std::uint32_t id, Eigen::Vector3d at, bool claimed = false, bool out = false) {
  msgs::FireDetection f;
  f.robot = robot;
  f.fire_id = id;
  f.kind = msgs::FireKind::Facade;
  f.position = at;
  f.claimed = claimed;
  f.out = out;
  return f;
}

TEST_F(StationTest, OffersAnUnclaimedFireOnceAndAwardsTheCheapestBid) {
  FakeRobot a(net, "m600", {10, -6, 5}), b(net, "m210_1", {20, -6, 5}), c(net, "m210_2", {0, -6, 5}), u(net, "siar", {-7, -8, 0});
  b.bid_cost = 12.0;
  c.bid_cost = 8.5;  // cheapest
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0), robot("m210_2", true, 0.0), robot("siar", false, 0.0)}, params);
  station.start();
  net.runFor(milliseconds(1000));
  // m600 reports a fire it will not attack, m210_1 the same one 1 m off: one fire, one offer.
  a.bus.publish("m600/fires", fireReport("m600", 2, {6, 0.6, 2.5}));
  net.runFor(milliseconds(500));
  b.bus.publish("m210_1/fires", fireReport("m210_1", 5, {6.8, 0.6, 2.0}));
  net.runFor(milliseconds(static_cast<int>(params.unattended_after_s * 1000) - 1000));
  EXPECT_TRUE(a.offers.empty()) << "not before it has been unclaimed for unattended_after_s";
  net.runFor(milliseconds(1000));
  ASSERT_EQ(a.offers.size(), 1u);
  EXPECT_EQ(a.offers[0].kind, msgs::FireKind::Facade);
  EXPECT_EQ(a.offers[0].floor, 0);
  EXPECT_EQ(a.offers[0].needs, msgs::FireOffer::Payload::Water);
  EXPECT_EQ(a.offers[0].reported_by, "m600");
  EXPECT_TRUE(c.goals.size() == 1u) << "the award waits for the bid window";
  net.runFor(milliseconds(static_cast<int>(params.bid_window_s * 1000) + 500));
  ASSERT_EQ(c.goals.size(), 2u);  // its own mission, then the award
  const msgs::MissionGoal& g = c.goals.back();
  EXPECT_EQ(g.tree_file, "m210_2.xml") << "a tree of its own mission file";
  EXPECT_EQ(g.tree_id, "OfferedFacadeFire");
  std::map<std::string, std::string> in(g.inputs.begin(), g.inputs.end());
  EXPECT_EQ(in["fire"], "6.000;0.600;2.500");
  EXPECT_EQ(in["attack_point"], "6;-10.5;2.5") << "the bid's own inputs, passed back";
  EXPECT_EQ(b.goals.size(), 1u);
  ASSERT_EQ(station.statistics().awards.size(), 1u);
  const StationAward& aw = station.statistics().awards[0];
  EXPECT_EQ(aw.robot, "m210_2");
  EXPECT_EQ(aw.reported_by, "m600");
  EXPECT_EQ(aw.bids, 2u);
  EXPECT_DOUBLE_EQ(aw.path_cost_m, 8.5);
  EXPECT_TRUE(aw.accepted);
  // Awarded: never offered again, though the reports go on.
  for (int i = 0; i < 60; ++i) {
    a.bus.publish("m600/fires", fireReport("m600", 2, {6, 0.6, 2.5}));
    net.runFor(milliseconds(500));
  }
  EXPECT_EQ(a.offers.size(), 1u);
  EXPECT_EQ(station.statistics().awards.size(), 1u);
}

TEST_F(StationTest, EqualBidsGoToTheRobotFirstByName) {
  FakeRobot b(net, "m210_2", {20, -6, 5}), c(net, "m210_1", {0, -6, 5});
  b.bid_cost = c.bid_cost = 10.0;
  Station station(bus, {robot("m210_2", true, 0.0), robot("m210_1", true, 0.0)}, params);
  station.start();
  b.bus.publish("m210_2/fires", fireReport("m210_2", 1, {6, 0.6, 2.5}));
  net.runFor(milliseconds(10000));
  ASSERT_EQ(station.statistics().awards.size(), 1u);
  EXPECT_EQ(station.statistics().awards[0].robot, "m210_1");
}

TEST_F(StationTest, NeverOffersAFireThatARobotClaimsOrReportsOut) {
  FakeRobot a(net, "m600", {10, -6, 5}), b(net, "m210_1", {20, -6, 5});
  b.bid_cost = 5.0;
  Station station(bus, {robot("m600", true, 0.0), robot("m210_1", true, 0.0)}, params);
  station.start();
  for (int i = 0; i < 30; ++i) {
    a.bus.publish("m600/fires", fireReport("m600", 1, {6, 0.6, 2.5}));                // unclaimed by m600 ...
    b.bus.publish("m210_1/fires", fireReport("m210_1", 4, {6.5, 0.6, 2.5}, true));    // ... but m210_1 goes for it
    a.bus.publish("m600/fires", fireReport("m600", 2, {20, 0.6, 7.5}, false, true));  // out
    net.runFor(milliseconds(500));
  }
  EXPECT_TRUE(a.offers.empty());
  EXPECT_TRUE(station.statistics().awards.empty());
}

TEST_F(StationTest, OffersAgainWhenNobodyBid) {
  FakeRobot a(net, "m600", {10, -6, 5});
  params.reoffer_s = 10.0;
  Station station(bus, {robot("m600", true, 0.0)}, params);
  station.start();
  a.bus.publish("m600/fires", fireReport("m600", 1, {6, 0.6, 2.5}));
  net.runFor(milliseconds(10000));
  ASSERT_EQ(a.offers.size(), 1u);
  EXPECT_TRUE(station.statistics().awards.empty());
  a.bid_cost = 3.0;
  net.runFor(milliseconds(10000));
  ASSERT_EQ(a.offers.size(), 2u);
  EXPECT_NE(a.offers[1].offer_id, a.offers[0].offer_id);
  EXPECT_NEAR(a.offers[1].header.stamp.seconds() - a.offers[0].header.stamp.seconds(), params.bid_window_s + params.reoffer_s, 0.5);
  net.runFor(milliseconds(5000));
  ASSERT_EQ(station.statistics().awards.size(), 1u);
  EXPECT_EQ(station.statistics().awards[0].robot, "m600");
  EXPECT_EQ(station.statistics().offers, 2u);
}

}  // namespace
}  // namespace brigade::station
