#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/sim/scoring.hpp"

namespace brigade::sim {
namespace {

using msgs::FireKind;

std::vector<FireSlot> challengeFires() {
  return {{FireKind::Facade, 0}, {FireKind::Facade, 1}, {FireKind::Facade, 2}, {FireKind::Indoor, 0},
          {FireKind::Indoor, 1}, {FireKind::Indoor, 2}, {FireKind::Outdoor, 0}, {FireKind::Outdoor, 0}};
}

TEST(Scoring, WeightsSumToOneHundred) {
  double sum = 0;
  for (const auto& f : challengeFires()) sum += fireWeight(f.kind, f.floor, Attacker::Uav);
  EXPECT_DOUBLE_EQ(sum, 100.0);
  EXPECT_DOUBLE_EQ(fireWeight(FireKind::Outdoor, 0, Attacker::Ugv), 5.0);
  EXPECT_THROW(fireWeight(FireKind::Indoor, 3, Attacker::Uav), Error);
}

TEST(Scoring, HandMadeOutcomeIsTheWeightedSum) {
  // The paper's trial 2: the UGV put 350 ml on the ground-floor indoor fire; a blanket covered
  // half of an outdoor fire; a facade fire on the first floor took 0.2 L.
  const std::vector<FireOutcome> outcome = {
      {FireKind::Indoor, 0, 0.35, 0, Attacker::Ugv, {}},
      {FireKind::Outdoor, 0, 0, 0.5, Attacker::Uav, {}},
      {FireKind::Facade, 1, 0.2, 0, Attacker::Uav, {}},
      {FireKind::Indoor, 2, 1.7, 0, Attacker::Uav, {}},  // more than a litre counts as one
  };
  const auto s = scoreTrial(outcome, ScoringVariant::Challenge3, false);
  EXPECT_DOUBLE_EQ(s.total, 0.35 * 10 + 0.5 * 10 + 0.2 * 8 + 1.0 * 24);
  EXPECT_DOUBLE_EQ(s.nominal_max, 100);
  EXPECT_DOUBLE_EQ(s.time_limit_s, 900);
  const auto g = scoreTrial({{FireKind::Facade, 0, 1.0, 0, Attacker::Uav, {}}}, ScoringVariant::GrandChallenge, true);
  EXPECT_DOUBLE_EQ(g.nominal_max, 80);
  EXPECT_DOUBLE_EQ(g.time_limit_s, 1500);
  EXPECT_TRUE(g.manual_mode);
  EXPECT_THROW(scoreTrial({{FireKind::Outdoor, 0, 0, 1, Attacker::Uav, {}}}, ScoringVariant::GrandChallenge, false), Error);
}

TEST(Scoring, MaxAchievableOfTheReferenceTeamIs74) {
  // M600 (1 L + blanket), two M210 (1 L), SIAR (3 L, no blanket): DESIGN.md's 24 + 16 + 14 + 10 + 10.
  const std::vector<Payload> team = {{true, 1.0, 1}, {true, 1.0, 0}, {true, 1.0, 0}, {false, 3.0, 0}};
  EXPECT_DOUBLE_EQ(maxAchievable(team, challengeFires()), 74.0);
  // Without the UGV the ground-floor indoor fire competes for UAV water and loses to weight 14.
  EXPECT_DOUBLE_EQ(maxAchievable({{true, 1.0, 1}, {true, 1.0, 0}, {true, 1.0, 0}}, challengeFires()), 64.0);
  // A UGV alone can only reach the ground-floor indoor fire, and only one litre of it counts.
  EXPECT_DOUBLE_EQ(maxAchievable({{false, 3.0, 0}}, challengeFires()), 10.0);
  // Half a litre per UAV: water splits across fires.
  EXPECT_DOUBLE_EQ(maxAchievable({{true, 0.5, 0}, {true, 0.5, 0}, {true, 0.5, 0}}, challengeFires()), 24 + 0.5 * 16);
  // A UGV blanket is worth 5.
  EXPECT_DOUBLE_EQ(maxAchievable({{false, 0.0, 2}}, challengeFires()), 10.0);
}

}  // namespace
}  // namespace brigade::sim
