// The robot's jet model and the lock-on zones it gives: against an independent integration of a
// drop with linear drag, at several attack distances, for the UAVs' body nozzles and SIAR's pan
// & tilt hose; and the onboard files that hold them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "brigade/core/error.hpp"
#include "brigade/robot/jet_model.hpp"
#include "brigade/robot/onboard_config.hpp"

namespace brigade::robot {
namespace {

const std::filesystem::path kOnboard = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/onboard";

// A drop from `nozzle` (jet along its x axis) at `speed`, relaxing to still air with `tau`,
// integrated with small steps until `stop` says so; returns where it stopped.
template <class Stop>
Eigen::Vector3d integrateDrop(const Pose3& nozzle, double speed, double tau, Stop stop, const Eigen::Vector3d& wind = Eigen::Vector3d::Zero()) {
  Eigen::Vector3d p = nozzle.translation(), v = nozzle.linear().col(0) * speed;
  const double dt = 1e-5;
  for (int i = 0; i < 1'000'000 && !stop(p); ++i) {
    const Eigen::Vector3d a = Eigen::Vector3d(0, 0, -9.81) - (v - wind) / tau;
    v += a * dt;
    p += v * dt;
  }
  return p;
}

TEST(JetModel, OnboardFilesHoldCamerasNozzleAndJet) {
  const auto m600 = loadOnboardConfig(kOnboard / "m600.yaml");
  ASSERT_EQ(m600.fire.cameras.size(), 2u);
  EXPECT_NE(m600.fire.byMount("front"), nullptr);
  EXPECT_NE(m600.fire.byMount("nadir"), nullptr);
  EXPECT_NEAR(m600.fire.byMount("front")->model().intrinsics.fx, 558.0, 0.5);  // the simulator's 32 deg over 320 px
  const auto siar = loadOnboardConfig(kOnboard / "siar.yaml");
  ASSERT_NE(siar.fire.byMount("pan_tilt"), nullptr);
  EXPECT_TRUE(siar.fire.pan_tilt.present);
  EXPECT_EQ(siar.fire.nozzle.mount, "pan_tilt");
  EXPECT_EQ(siar.fire.byMount("pan_tilt")->calibration.width, 320);
  const auto m210 = loadOnboardConfig(kOnboard / "m210.yaml");
  EXPECT_EQ(m210.fire.cameras.size(), 1u);
  // The told range: a 45-degree throw lands at 3 m (UAV) and 2 m (UGV).
  auto range45 = [](const JetModel& jet) {
    const Pose3 n = makePose(0, 0, 0, 0, -kPi / 4, 0);
    return integrateDrop(n, jet.exit_speed_m_s, jet.drag_time_s, [](const Eigen::Vector3d& p) { return p.z() < -1e-9; }).x();
  };
  EXPECT_NEAR(range45(m600.fire.nozzle.jet), 3.0, 0.05);
  EXPECT_NEAR(range45(siar.fire.nozzle.jet), 2.0, 0.05);
}

TEST(JetModel, HeightMatchesAnIntegratedDrop) {
  JetModel jet;
  for (double e : {-0.1, 0.0, 0.2, 0.6})
    for (double d : {0.5, 1.5, 2.5}) {
      const auto h = jet.heightAt(e, d);
      ASSERT_TRUE(h);
      const Eigen::Vector3d p = integrateDrop(makePose(0, 0, 0, 0, -e, 0), jet.exit_speed_m_s, jet.drag_time_s,
                                              [d](const Eigen::Vector3d& q) { return q.x() >= d; });
      EXPECT_NEAR(*h, p.z(), 2e-3) << "elevation " << e << ", distance " << d;
    }
  EXPECT_FALSE(jet.heightAt(0.0, 20.0));  // drag stops it first
}

TEST(JetModel, FlightInWindMatchesAnIntegratedDrop) {
  // The M600's nozzle at a facade 1.8 m ahead in the trials' 2.2 m/s mean wind, from four sides:
  // the mean wind alone moves the hit by up to 0.1 m, two thirds of the opening's half.
  const auto cfg = loadOnboardConfig(kOnboard / "m600.yaml").fire;
  const Pose3 nozzle = cfg.nozzle.pose.pose();
  const double ahead = 1.8;
  const auto still = bodyJetHit(cfg, Eigen::Vector3d(nozzle.translation().x() + ahead, 0, 0));
  ASSERT_TRUE(still);
  double largest_shift = 0;
  for (const Eigen::Vector3d& wind : {Eigen::Vector3d(2, 1, 0), Eigen::Vector3d(-2, 1, 0), Eigen::Vector3d(1, -2, 0), Eigen::Vector3d(-1, 2, 0)}) {
    const auto hit = bodyJetHit(cfg, Eigen::Vector3d(nozzle.translation().x() + ahead, 0, 0), wind);
    ASSERT_TRUE(hit) << wind.transpose();
    const Eigen::Vector3d expected = integrateDrop(nozzle, cfg.nozzle.jet.exit_speed_m_s, cfg.nozzle.jet.drag_time_s,
                                                   [&](const Eigen::Vector3d& p) { return p.x() >= nozzle.translation().x() + ahead; }, wind);
    EXPECT_LT((*hit - expected).norm(), 2e-3) << wind.transpose();
    largest_shift = std::max(largest_shift, (*hit - *still).norm());
  }
  EXPECT_GT(largest_shift, 0.07);
  // A headwind stronger than the jet turns the drops back before they get there.
  const JetModel jet = cfg.nozzle.jet;
  EXPECT_FALSE(jet.flightTo(Eigen::Vector3d(2.0, 0, 0), Eigen::Vector3d(-6, 0, 0), 1.5));
  EXPECT_TRUE(jet.flightTo(Eigen::Vector3d(2.0, 0, 0), Eigen::Vector3d(3, 0, 0), 1.5));  // a tailwind carries them
}

TEST(JetModel, BodyHitFollowsTheLeanAndTheBodysVelocity) {
  // A UAV leans to accelerate (4 deg of pitch for 0.7 m/s^2) and its drops leave with its
  // velocity: both move the hit by centimetres at 1.8 m, a good part of the opening's 0.15 m.
  const auto cfg = loadOnboardConfig(kOnboard / "m210.yaml").fire;
  const Pose3 mount = cfg.nozzle.pose.pose();
  const double ahead = 1.8;
  const Eigen::Vector3d fire(mount.translation().x() + ahead, 0, 0);
  const Eigen::Matrix3d pitched = Eigen::AngleAxisd(4.0 * kPi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d carrier(0, 0.6, 0);
  const auto hit = bodyJetHit(cfg, fire, Eigen::Vector3d::Zero(), carrier, pitched);
  ASSERT_TRUE(hit);
  Pose3 tilted = Pose3::Identity();
  tilted.linear() = pitched;
  const Pose3 nozzle = tilted * mount;
  // The reference: a drop from the tilted nozzle, its velocity plus the body's.
  Eigen::Vector3d p = nozzle.translation(), v = nozzle.linear().col(0) * cfg.nozzle.jet.exit_speed_m_s + carrier;
  for (int i = 0; i < 1'000'000 && p.x() < fire.x(); ++i) {
    v += (Eigen::Vector3d(0, 0, -9.81) - v / cfg.nozzle.jet.drag_time_s) * 1e-5;
    p += v * 1e-5;
  }
  EXPECT_LT((*hit - p).norm(), 2e-3);
  const auto level = bodyJetHit(cfg, fire);
  ASSERT_TRUE(level);
  EXPECT_LT(hit->z() - level->z(), -0.1);  // nose down: lower
  EXPECT_GT(hit->y() - level->y(), 0.05);  // carried along
}

TEST(JetModel, UavZoneIsWhereTheJetCrossesTheFiresDistance) {
  const auto cfg = loadOnboardConfig(kOnboard / "m210.yaml").fire;
  const auto& cam = *cfg.byMount("front");
  const auto model = cam.model();
  const Pose3 optical = cam.bodyFromOptical(cfg.pan_tilt);
  double last_v = -1;
  for (double distance : {2.0, 2.5, 3.0, 3.5}) {
    const auto aim = lockOnZoneFor(cfg, cam, Eigen::Vector3d(distance, 0, 0));
    ASSERT_TRUE(aim) << distance;
    const Eigen::Vector3d hit = integrateDrop(cfg.nozzle.pose.pose(), cfg.nozzle.jet.exit_speed_m_s, cfg.nozzle.jet.drag_time_s,
                                              [distance](const Eigen::Vector3d& p) { return p.x() >= distance; });
    const auto px = model.project(optical.inverse() * hit);
    ASSERT_TRUE(px);
    EXPECT_NEAR(aim->zone.center.x(), px->x(), 0.5);
    EXPECT_NEAR(aim->zone.center.y(), px->y(), 0.5) << "at " << distance << " m";
    EXPECT_GT(aim->zone.center.y(), last_v);  // the farther, the more the stream has dropped
    last_v = aim->zone.center.y();
    // Half the 0.3 m opening less the spread, at the fire's depth: tens of pixels at 2-3 m.
    EXPECT_GT(aim->zone.half_size.x(), 5.0);
    EXPECT_LT(aim->zone.half_size.x(), 558.0 * 0.15 / (distance - 0.4));
  }
  EXPECT_FALSE(lockOnZoneFor(cfg, cam, Eigen::Vector3d(8.0, 0, 0)));  // beyond the jet's reach
}

TEST(JetModel, PanTiltAimPutsTheJetThroughTheFire) {
  const auto cfg = loadOnboardConfig(kOnboard / "siar.yaml").fire;
  const auto& cam = *cfg.byMount("pan_tilt");
  for (const Eigen::Vector3d& fire : {Eigen::Vector3d(2.2, 0.0, 1.0), Eigen::Vector3d(1.8, 0.5, 1.1), Eigen::Vector3d(1.4, -0.3, 0.7)}) {
    const auto aim = lockOnZoneFor(cfg, cam, fire, 2.0, false);
    ASSERT_TRUE(aim) << fire.transpose();
    const Pose3 nozzle = cfg.pan_tilt.headPose(aim->pan, aim->tilt) * cfg.nozzle.pose.pose();
    const double d = (fire - nozzle.translation()).head<2>().norm();
    const Eigen::Vector3d hit = integrateDrop(nozzle, cfg.nozzle.jet.exit_speed_m_s, cfg.nozzle.jet.drag_time_s,
                                              [&](const Eigen::Vector3d& p) { return (p - nozzle.translation()).head<2>().norm() >= d; });
    EXPECT_LT((hit - fire).norm(), 0.02) << fire.transpose();
    // The hose is parallel to the camera, 0.13 m below it, and throws 2 m at 45 deg: aimed, it
    // points well above the fire, which is then below the image (12 deg half view). The aim is
    // in joint space (the zone is no use to it).
    EXPECT_LT(aim->tilt, 0.0);
    EXPECT_FALSE(lockOnZoneFor(cfg, cam, fire)) << fire.transpose();
  }
  EXPECT_FALSE(lockOnZoneFor(cfg, cam, Eigen::Vector3d(6.0, 0, 0.5), 2.0, false));  // beyond its reach
}

TEST(JetModel, BadFireGroupsAreRejected) {
  const std::string two_fronts = "cameras:\n  - {name: a, mount: front}\n  - {name: b, mount: front}\n";
  EXPECT_THROW(readParams<FireOnboardConfig>(parseYamlText(two_fronts, "x.yaml"), "x.yaml"), ParamError);
  const std::string no_unit = "cameras:\n  - {name: a, mount: pan_tilt}\n";
  EXPECT_THROW(readParams<FireOnboardConfig>(parseYamlText(no_unit, "y.yaml"), "y.yaml"), ParamError);
}

}  // namespace
}  // namespace brigade::robot
