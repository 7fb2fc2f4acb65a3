#include <cmath>

#include <gtest/gtest.h>

#include "brigade/sim/blanket.hpp"
#include "brigade/sim/water_jet.hpp"
#include "brigade/sim/world.hpp"

namespace brigade::sim {
namespace {

// Ground, and a wall whose front face is the plane x = 0 with a water fire at height 1 m.
struct Range {
  TriangleMesh mesh;
  std::vector<Fire> fires;
  std::unique_ptr<RayCaster> caster;
  Range() {
    mesh.addBox({-30, -30, -0.1f}, {30, 30, 0}, 0);
    mesh.addBox({0, -5, 0}, {0.2f, 5, 4}, 1);
    FireSpec spec;
    spec.kind = "indoor";
    spec.position = {0.0, 0.0, 1.0};
    spec.normal = {-1, 0, 0};
    fires.push_back(makeFire(spec, FireTargetParams{}));
    caster = std::make_unique<RayCaster>(mesh);
  }
};

Pose3 nozzleAt(const Eigen::Vector3d& p, double elevation, double yaw = 0.0) {
  Pose3 n = Pose3::Identity();
  n.translation() = p;
  n.linear() = rotationFromRollPitchYaw(0.0, -elevation, yaw);  // pitch < 0 aims up
  return n;
}

/// Runs the pump for `seconds` and lets every drop land; returns (emitted, on target) in ml.
std::pair<double, double> spray(WaterJet& jet, const Range& range, const Pose3& nozzle, double seconds,
                                const Eigen::Vector3d& wind = Eigen::Vector3d::Zero()) {
  const double dt = 0.01;
  double emitted = 0;
  std::vector<double> on(range.fires.size(), 0.0);
  auto rng = RandomStream(7).at(0);
  for (int k = 0; k < static_cast<int>(seconds / dt) + 1000; ++k) {
    if (k * dt < seconds) {
      const double ml = jet.params().flow_ml_s * dt;
      jet.emit(nozzle, Eigen::Vector3d::Zero(), ml, rng);
      emitted += ml;
    }
    jet.advance(dt, wind, *range.caster, range.fires, on);
  }
  EXPECT_TRUE(jet.drops().empty());
  return {emitted, on[0]};
}

PumpParams ugvPump() {
  PumpParams p;
  p.flow_ml_s = 17.0;
  p.range_m = 2.0;
  return p;
}

TEST(WaterJet, LaunchSpeedGivesTheRange) {
  for (double range_m : {2.0, 3.0}) {
    PumpParams p;
    p.range_m = range_m;
    const WaterJet jet(p);
    EXPECT_NEAR(jet.heightAt(kPi / 4, range_m), 0.0, 1e-6) << range_m;
    EXPECT_GT(jet.launchSpeed(), std::sqrt(9.81 * range_m));  // drag costs range: it must leave faster than in vacuum
  }
}

TEST(WaterJet, AimedAtThePlateFromTwoMetresMostOfTheFlowLands) {
  const Range range;
  for (const PumpParams& p : {ugvPump(), PumpParams{}}) {
    WaterJet jet(p);
    const double elevation = jet.aimElevation(2.0, 0.0);
    ASSERT_FALSE(std::isnan(elevation));
    const auto [emitted, on] = spray(jet, range, nozzleAt({-2.0, 0.0, 1.0}, elevation), 20.0);
    EXPECT_NEAR(emitted, 20.0 * p.flow_ml_s, 1e-6);
    EXPECT_GT(on / emitted, 0.6) << "range " << p.range_m;
  }
}

TEST(WaterJet, AimedAwayNothingLands) {
  const Range range;
  WaterJet jet(ugvPump());
  const auto [emitted, on] = spray(jet, range, nozzleAt({-2.0, 0.0, 1.0}, jet.aimElevation(2.0, 0.0), kPi / 2), 10.0);
  EXPECT_GT(emitted, 100.0);
  EXPECT_EQ(on, 0.0);
  // Out of range: the jet falls short of a plate 4 m away.
  WaterJet far(ugvPump());
  EXPECT_TRUE(std::isnan(far.aimElevation(4.0, 0.0)));
  EXPECT_EQ(spray(far, range, nozzleAt({-4.0, 0.0, 1.0}, kPi / 4), 10.0).second, 0.0);
}

TEST(WaterJet, CrossWindBlowsTheJetOffTarget) {
  const Range range;
  WaterJet calm(PumpParams{}), windy(PumpParams{});
  const double e = calm.aimElevation(2.0, 0.0);
  const double still = spray(calm, range, nozzleAt({-2.0, 0.0, 1.0}, e), 10.0).second;
  const double blown = spray(windy, range, nozzleAt({-2.0, 0.0, 1.0}, e), 10.0, {0.0, 6.0, 0.0}).second;
  EXPECT_LT(blown, 0.5 * still);
}

struct Drop {
  Blanket blanket;
  Fire fire;
  Drop() : blanket(BlanketParams{}, 1.5, RandomStream(11)) {
    FireSpec spec;
    spec.kind = "outdoor";
    spec.position = {0, 0, 0};
    spec.normal = {0, 0, 1};
    fire = makeFire(spec, FireTargetParams{});
  }
  /// Hovers at `height` over (x, y), unrolls (or not), releases, and lets it land.
  double run(double height, bool unroll, const Eigen::Vector3d& wind = Eigen::Vector3d::Zero()) {
    Pose3 uav = Pose3::Identity();
    uav.translation() = Eigen::Vector3d(0, 0, height);
    auto floor = [](double, double) { return 0.0; };
    for (int k = 0; k < 10; ++k) blanket.step(0.01, uav, Eigen::Vector3d::Zero(), uav.translation(), wind, floor);
    if (unroll) blanket.setMagnets(false, true);
    for (int k = 0; k < 10; ++k) blanket.step(0.01, uav, Eigen::Vector3d::Zero(), uav.translation(), wind, floor);
    blanket.setMagnets(false, false);
    for (int k = 0; k < 3000 && blanket.state() != Blanket::State::Landed; ++k)
      blanket.step(0.01, uav, Eigen::Vector3d::Zero(), uav.translation(), wind, floor);
    EXPECT_EQ(blanket.state(), Blanket::State::Landed);
    return coveredFraction(fire, {blanket.cover()});
  }
};

TEST(Blanket, DroppedCentredFromLowHeightCoversMostOfTheFire) {
  Drop d;
  EXPECT_GT(d.run(2.5, true), 0.8);
  EXPECT_FALSE(d.blanket.fellRolled());
}

TEST(Blanket, ReleasedStillRolledCoversAStrip) {
  Drop d;
  const double covered = d.run(2.5, false);
  EXPECT_TRUE(d.blanket.fellRolled());
  EXPECT_LT(covered, 0.4);
  EXPECT_GT(covered, 0.05);
}

TEST(Blanket, WindCarriesItDownwind) {
  Drop d;
  d.run(8.0, true, {4.0, 0.0, 0.0});
  EXPECT_GT(d.blanket.position().x(), 2.0);
}

TEST(Blanket, CoveredFractionOfAnOffsetSquareIsItsOverlap) {
  Drop d;
  // A square whose edge runs through the disc centre covers half of it.
  GroundCover half;
  half.centre = {0.75, 0.0};
  EXPECT_NEAR(coveredFraction(d.fire, {half}), 0.5, 0.02);
  GroundCover all;
  EXPECT_NEAR(coveredFraction(d.fire, {all}), 1.0, 1e-12);
  EXPECT_EQ(coveredFraction(d.fire, {}), 0.0);
}

}  // namespace
}  // namespace brigade::sim
