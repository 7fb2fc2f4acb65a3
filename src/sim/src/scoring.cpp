#include "brigade/sim/scoring.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade::sim {

double fireWeight(msgs::FireKind kind, int floor, Attacker by) {
  if (floor < 0 || floor > 2) throw Error(fmt::format("fire floor {} is not 0, 1 or 2", floor));
  switch (kind) {
    case msgs::FireKind::Outdoor: return by == Attacker::Ugv ? 5.0 : 10.0;
    case msgs::FireKind::Facade: return floor == 0 ? 14.0 : 8.0;
    case msgs::FireKind::Indoor: return floor == 0 ? 10.0 : floor == 1 ? 16.0 : 24.0;
    default: throw Error("a fire of unknown kind cannot be scored");
  }
}

TrialScore scoreTrial(const std::vector<FireOutcome>& fires, ScoringVariant variant, bool manual_mode) {
  TrialScore s;
  s.manual_mode = manual_mode;
  s.nominal_max = variant == ScoringVariant::Challenge3 ? 100.0 : 80.0;
  s.time_limit_s = variant == ScoringVariant::Challenge3 ? 900.0 : 1500.0;
  for (const auto& f : fires) {
    if (variant == ScoringVariant::GrandChallenge && f.kind == msgs::FireKind::Outdoor) {
      throw Error("the Grand Challenge variant has no outdoor (blanket) fires");
    }
    FireScore fs;
    const bool blanket = f.kind == msgs::FireKind::Outdoor;
    fs.value = std::clamp(blanket ? f.covered_fraction : f.water_on_target_l, 0.0, 1.0);
    fs.weight = fireWeight(f.kind, f.floor, f.by);
    fs.points = fs.value * fs.weight;
    s.total += fs.points;
    s.fires.push_back(fs);
  }
  return s;
}

namespace {

bool uavMay(const FireSlot& f) { return f.kind == msgs::FireKind::Facade || f.kind == msgs::FireKind::Indoor; }
bool ugvMay(const FireSlot& f) { return f.kind == msgs::FireKind::Indoor && f.floor == 0; }

// Max flow source -> robots (their water) -> eligible fires -> sink (the open fires' capacity),
// by augmenting paths on a graph of a dozen nodes.
class WaterFlow {
 public:
  WaterFlow(const std::vector<Payload>& team, const std::vector<FireSlot>& fires)
      : robots_(team.size()), fires_(fires.size()), n_(robots_ + fires_ + 2), cap_(n_ * n_, 0.0) {
    for (std::size_t r = 0; r < robots_; ++r) {
      cap(source(), robot(r)) = team[r].water_l;
      for (std::size_t f = 0; f < fires_; ++f) {
        if (team[r].uav ? uavMay(fires[f]) : ugvMay(fires[f])) cap(robot(r), fire(f)) = std::numeric_limits<double>::infinity();
      }
    }
  }
  /// Opens fire f (capacity 1 L) and returns how much more water now reaches the fires.
  double open(std::size_t f) {
    cap(fire(f), sink()) = 1.0;
    double added = 0;
    for (;;) {
      std::vector<int> parent(n_, -1);
      parent[source()] = static_cast<int>(source());
      std::vector<std::size_t> queue{source()};
      for (std::size_t q = 0; q < queue.size() && parent[sink()] < 0; ++q) {
        for (std::size_t v = 0; v < n_; ++v) {
          if (parent[v] < 0 && cap(queue[q], v) > 1e-12) {
            parent[v] = static_cast<int>(queue[q]);
            queue.push_back(v);
          }
        }
      }
      if (parent[sink()] < 0) return added;
      double push = std::numeric_limits<double>::infinity();
      for (std::size_t v = sink(); v != source(); v = static_cast<std::size_t>(parent[v])) push = std::min(push, cap(static_cast<std::size_t>(parent[v]), v));
      for (std::size_t v = sink(); v != source(); v = static_cast<std::size_t>(parent[v])) {
        cap(static_cast<std::size_t>(parent[v]), v) -= push;
        cap(v, static_cast<std::size_t>(parent[v])) += push;
      }
      added += push;
    }
  }

 private:
  std::size_t source() const { return 0; }
  std::size_t sink() const { return n_ - 1; }
  std::size_t robot(std::size_t r) const { return 1 + r; }
  std::size_t fire(std::size_t f) const { return 1 + robots_ + f; }
  double& cap(std::size_t a, std::size_t b) { return cap_[a * n_ + b]; }
  std::size_t robots_, fires_, n_;
  std::vector<double> cap_;
};

}  // namespace

double maxAchievable(const std::vector<Payload>& team, const std::vector<FireSlot>& fires) {
  double best = 0;
  // Water: open the fires from the highest weight down and push as much water as the
  // eligibilities allow. The reachable water vectors form a polymatroid, where this greedy order
  // is optimal.
  std::vector<std::size_t> water;
  for (std::size_t f = 0; f < fires.size(); ++f) {
    if (fires[f].kind != msgs::FireKind::Outdoor) water.push_back(f);
  }
  std::stable_sort(water.begin(), water.end(), [&](std::size_t a, std::size_t b) {
    return fireWeight(fires[a].kind, fires[a].floor, Attacker::Uav) > fireWeight(fires[b].kind, fires[b].floor, Attacker::Uav);
  });
  WaterFlow flow(team, fires);
  for (std::size_t f : water) best += fireWeight(fires[f].kind, fires[f].floor, Attacker::Uav) * flow.open(f);
  // Blankets: UAV blankets (weight 10) before UGV ones (5), one outdoor fire each.
  int outdoor = static_cast<int>(std::count_if(fires.begin(), fires.end(), [](const FireSlot& f) { return f.kind == msgs::FireKind::Outdoor; }));
  int uav_blankets = 0, ugv_blankets = 0;
  for (const auto& p : team) (p.uav ? uav_blankets : ugv_blankets) += p.blankets;
  const int by_uav = std::min(outdoor, uav_blankets);
  const int by_ugv = std::min(outdoor - by_uav, ugv_blankets);
  best += 10.0 * by_uav + 5.0 * by_ugv;
  return best;
}

}  // namespace brigade::sim
