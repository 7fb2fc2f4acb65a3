// The robot's side of re-tasking on its own: fires flagged claimed and out from its own tasks'
// answers, a bid with its planner's path length to the attack point in front of the wall, and
// the refusals (payload, platform, busy, on the ground, no tree).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "brigade/comm/action.hpp"
#include "brigade/comm/in_process_network.hpp"
#include "brigade/robot/fire_offer_responder.hpp"
#include "brigade/tasks/task_types.hpp"

namespace brigade::robot {
namespace {

using std::chrono::milliseconds;

const std::filesystem::path kMission = std::filesystem::path(BRIGADE_SOURCE_DIR) / "tests/data/trial/short/short_m210.xml";

/// 30 x 20 x 10 m at 0.25 m with a wall (a facade) in y 0.5..0.75 over x 5..25.
map::NavGrid wallGrid() {
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(-5, -10, 0);
  g.resolution = 0.25;
  g.size = Eigen::Vector3i(120, 80, 40);
  std::vector<std::uint8_t> obstacle(g.cellCount(), 0);
  for (int x = 0; x < g.size.x(); ++x)
    for (int y = 0; y < g.size.y(); ++y)
      for (int z = 0; z < g.size.z(); ++z) {
        const Eigen::Vector3d c = g.centerOf({x, y, z});
        if (c.x() > 5 && c.x() < 25 && c.y() > 0.5 && c.y() < 0.75) obstacle[g.indexOf({x, y, z})] = 1;
      }
  return map::NavGrid(g, std::move(obstacle), map::NavGridParams{.inflation_m = 0.5});
}

struct ResponderTest : ::testing::Test {
  comm::InProcessNetwork net{5};
  comm::Bus bus{net, "m210_1"};
  map::NavGrid grid = wallGrid();
  planning::GlobalPlanner planner{grid, planning::GlobalPlannerParams{}};
  ResponderSituation situation;
  ResponderTest() {
    situation.position = Eigen::Vector3d(10, -8, 4);
    situation.ready = situation.airborne = situation.mission_running = true;
    situation.water_l = 10;
  }
  FireOfferResponder make(bool uav = true, std::filesystem::path mission = kMission) {
    return FireOfferResponder(bus, "m210_1", uav, mission, planner, [this] { return situation; });
  }
  static msgs::FireOffer offer(msgs::FireKind kind, Eigen::Vector3d at, int floor = 0) {
    msgs::FireOffer o;
    o.offer_id = 7;
    o.kind = kind;
    o.position = at;
    o.floor = floor;
    o.needs = kind == msgs::FireKind::Outdoor ? msgs::FireOffer::Payload::Blanket : msgs::FireOffer::Payload::Water;
    return o;
  }
  static Eigen::Vector3d parse(const std::string& s) {
    Eigen::Vector3d p;
    EXPECT_EQ(std::sscanf(s.c_str(), "%lf;%lf;%lf", &p.x(), &p.y(), &p.z()), 3) << s;
    return p;
  }
};

TEST_F(ResponderTest, FlagsTheFiresItsOwnDetectionAndExtinguishingWentFor) {
  FireOfferResponder r = make();
  msgs::FireDetection mine, other;
  mine.fire_id = 3;
  mine.position = {12, 0.4, 2.5};
  other.fire_id = 4;
  other.position = {20, 0.4, 7.5};
  EXPECT_FALSE(r.flagged(mine).claimed);
  comm::detail::StatusMessage<tasks::FireDetection3DResult> found{1, comm::GoalState::Succeeded, tasks::FireDetection3DResult{true, mine, ""}};
  bus.publish(comm::detail::actionTopic(tasks::taskAction("m210_1", "fire_detection_3d"), "status", "m210_1"), found);
  net.runFor(milliseconds(100));
  EXPECT_TRUE(r.flagged(mine).claimed);
  EXPECT_FALSE(r.flagged(mine).out);
  EXPECT_FALSE(r.flagged(other).claimed) << "seen, but not what its mission goes for";

  tasks::FireExtinguishGoal g;
  g.variant = tasks::ExtinguishVariant::UavFacadeWater;
  g.fire_position = other.position + Eigen::Vector3d(0.3, 0, 0);  // the goal is the estimate, not the track
  bus.publish(comm::detail::actionTopic(tasks::taskAction("m210_1", "fire_extinguish"), "goal"), comm::detail::GoalMessage<tasks::FireExtinguishGoal>{1, "m210_1", g});
  net.runFor(milliseconds(100));
  EXPECT_TRUE(r.extinguishing());
  EXPECT_TRUE(r.flagged(other).claimed);
  EXPECT_TRUE(r.bid(offer(msgs::FireKind::Facade, {15, 0.5, 2.5})).refused) << "busy";
  bus.publish(comm::detail::actionTopic(tasks::taskAction("m210_1", "fire_extinguish"), "status", "m210_1"),
              comm::detail::StatusMessage<tasks::FireExtinguishResult>{1, comm::GoalState::Succeeded, tasks::FireExtinguishResult{}});
  net.runFor(milliseconds(100));
  EXPECT_FALSE(r.extinguishing());
  EXPECT_TRUE(r.flagged(other).out);
  EXPECT_FALSE(r.flagged(mine).out);
}

TEST_F(ResponderTest, BidsItsPlannersPathLengthToThePointInFrontOfTheWall) {
  FireOfferResponder r = make();
  const Eigen::Vector3d fire(12, 0.5, 2.5);  // on the wall's south face
  const msgs::FireBid b = r.bid(offer(msgs::FireKind::Facade, fire));
  ASSERT_FALSE(b.refused) << b.refusal;
  EXPECT_EQ(b.offer_id, 7u);
  EXPECT_EQ(b.tree_id, "OfferedFacadeFire");
  ASSERT_EQ(b.inputs.size(), 2u);
  EXPECT_EQ(b.inputs[0].first, "attack_point");
  const Eigen::Vector3d attack = parse(b.inputs[0].second);
  EXPECT_NEAR(attack.x(), 12.0, 0.3);
  EXPECT_NEAR(attack.y(), 0.5 - 2.5, 0.3) << "2.5 m out of the wall, on the open side";
  EXPECT_NEAR(attack.z(), 2.5, 0.3);
  EXPECT_EQ(b.inputs[1].first, "facing");
  EXPECT_NEAR(std::stod(b.inputs[1].second), std::numbers::pi / 2, 0.2) << "the nozzle points north, at the wall";
  // The path is straight here: its length is the distance, within a cell or two.
  EXPECT_NEAR(b.path_cost_m, (attack - situation.position).norm(), 0.6);

  // An outdoor fire: 3 m above it, with a blanket.
  situation.blankets = 1;
  const msgs::FireBid o = r.bid(offer(msgs::FireKind::Outdoor, {0, -6, 0.1}));
  ASSERT_FALSE(o.refused) << o.refusal;
  EXPECT_EQ(o.tree_id, "OfferedOutdoorFire");
  EXPECT_NEAR(parse(o.inputs[0].second).z(), 3.1, 0.3);
}

TEST_F(ResponderTest, RefusesWithoutPayloadTreeOrMissionAndSaysWhy) {
  FireOfferResponder r = make();
  const auto facade = offer(msgs::FireKind::Facade, {12, 0.5, 2.5});
  EXPECT_EQ(r.bid(offer(msgs::FireKind::Outdoor, {0, -6, 0})).refusal, "no blanket");
  EXPECT_EQ(r.bid(offer(msgs::FireKind::Indoor, {12, 3, 2.5})).refusal, "no tree OfferedIndoorFire in the mission file");
  situation.water_l = 0.1;
  EXPECT_EQ(r.bid(facade).refusal, "no water");
  situation.water_l = 10;
  situation.airborne = false;
  EXPECT_EQ(r.bid(facade).refusal, "on the ground");
  situation.airborne = true;
  situation.retasked = true;
  EXPECT_EQ(r.bid(facade).refusal, "busy: on a re-task already");
  situation.retasked = false;
  situation.ready = false;
  EXPECT_EQ(r.bid(facade).refusal, "not ready");
  situation.ready = true;
  EXPECT_FALSE(r.bid(facade).refused);

  // A mission file without the Offered trees: no bid.
  const auto dir = std::filesystem::temp_directory_path() / "brigade_responder_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bare.xml") << "<root BTCPP_format=\"4\"><BehaviorTree ID=\"M\"><AlwaysSuccess/></BehaviorTree></root>\n";
  FireOfferResponder bare = make(true, dir / "bare.xml");
  EXPECT_EQ(bare.bid(facade).refusal, "no tree OfferedFacadeFire in the mission file");
  std::filesystem::remove_all(dir);

  // The UGV: indoor fires on its floor only.
  FireOfferResponder ugv = make(false);
  EXPECT_EQ(ugv.bid(facade).refusal, "the UGV attacks indoor fires on floor 0 only");
  EXPECT_EQ(ugv.bid(offer(msgs::FireKind::Indoor, {12, 3, 7.5}, 1)).refusal, "the UGV attacks indoor fires on floor 0 only");
}

TEST_F(ResponderTest, AnswersOffersOnTheBus) {
  FireOfferResponder r = make();
  comm::Bus station(net, "station");
  std::vector<msgs::FireBid> bids;
  auto sub = station.subscribe<msgs::FireBid>("m210_1/fire_bid", [&](const msgs::FireBid& b) { bids.push_back(b); });
  station.publish("team/fire_offer", offer(msgs::FireKind::Facade, {12, 0.5, 2.5}));
  net.runFor(milliseconds(200));
  ASSERT_EQ(bids.size(), 1u);
  EXPECT_FALSE(bids[0].refused) << bids[0].refusal;
  EXPECT_EQ(bids[0].robot, "m210_1");
  EXPECT_GT(bids[0].path_cost_m, 5.0);
  EXPECT_EQ(r.answers().size(), 1u);
}

}  // namespace
}  // namespace brigade::robot
