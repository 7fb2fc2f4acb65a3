#pragma once
// Challenge 3 scoring as the judges applied it (DESIGN.md section 1): each fire scores 0..1
// (litres of water on target, 1 L = 1.0; or the fraction a blanket covers), weighted by its kind,
// floor and (outdoor fires) who attacked it. Also the best score a team can reach without a
// refill, from payloads and which robot kinds may attack which fire.

#include <string>
#include <vector>

#include "brigade/msgs/mission.hpp"

namespace brigade::sim {

enum class Attacker { None, Uav, Ugv };

/// What one robot put on one fire. Covers of several robots may overlap, so their fractions can
/// add up to more than the fire's own covered_fraction.
struct FireContribution {
  std::string robot;
  double water_on_target_l = 0.0;
  double covered_fraction = 0.0;  ///< of the disc, under this robot's blankets alone
};

struct FireOutcome {
  msgs::FireKind kind = msgs::FireKind::Facade;
  int floor = 0;                   ///< 0 ground, 1 first, 2 second (outdoor fires: 0)
  double water_on_target_l = 0.0;  ///< water fires
  double covered_fraction = 0.0;   ///< blanket fires
  Attacker by = Attacker::None;    ///< the first attacker's kind: it sets the weight (the judges' rule)
  std::vector<FireContribution> contributions;  ///< per robot that put something on it, in team order
};

enum class ScoringVariant { Challenge3, GrandChallenge };

struct FireScore {
  double value = 0;   ///< 0..1
  double weight = 0;
  double points = 0;  ///< value x weight
};

struct TrialScore {
  std::vector<FireScore> fires;
  double total = 0;
  double nominal_max = 0;  ///< 100 for Challenge 3, 80 for the Grand Challenge (no blanket fires)
  bool manual_mode = false;  ///< a reset was called: the run counts as manual
  double time_limit_s = 900;
};

/// The weight of a fire: outdoor 10 by UAV / 5 by UGV; facade 14 on the ground floor, 8 above;
/// indoor 10, 16, 24 by floor. Throws brigade::Error for floors outside 0..2.
double fireWeight(msgs::FireKind kind, int floor, Attacker by);

TrialScore scoreTrial(const std::vector<FireOutcome>& fires, ScoringVariant variant, bool manual_mode);

/// One robot's payload for the bound below.
struct Payload {
  bool uav = true;
  double water_l = 1.0;
  int blankets = 0;
};
/// A fire to put out: its kind and floor.
struct FireSlot {
  msgs::FireKind kind = msgs::FireKind::Facade;
  int floor = 0;
};

/// The highest score the team can reach without a refill: water is shared out optimally (a fire
/// takes at most 1 L; facade fires only from UAVs; upper indoor fires only from UAVs; the
/// ground-floor indoor fire from either), blankets cover one outdoor fire each. Paths and time
/// are not considered.
double maxAchievable(const std::vector<Payload>& team, const std::vector<FireSlot>& fires);

}  // namespace brigade::sim
