#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "brigade/core/error.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/sim/scripted_pilot.hpp"
#include "brigade/sim/simulation.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::sim {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kScenario = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/default.yaml";

std::uint64_t runDigest(double seconds, int threads, std::uint64_t seed = 1) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
  auto scenario = loadScenario(kScenario);
  scenario.spec.seed = seed;
  comm::InProcessNetwork net(seed);
  Simulation sim(std::move(scenario), net);
  ScriptedPilots pilots(sim, net);
  sim.start();
  pilots.start();
  net.runUntil(Time::fromSeconds(seconds));
  EXPECT_TRUE(sim.statistics().collisions.empty());
  return sim.statistics().digest.value();
}

TEST(Simulation, SameSeedSameBytesWhateverTheThreadCount) {
  const auto one = runDigest(8.0, 1);
  EXPECT_EQ(runDigest(8.0, 2), one);
  EXPECT_NE(runDigest(8.0, 2, 2), one);
}

TEST(Simulation, ScriptedTeamFliesAndDrivesWithoutCollisions) {
  auto scenario = loadScenario(kScenario);
  comm::InProcessNetwork net(1);
  Simulation sim(std::move(scenario), net);
  ScriptedPilots pilots(sim, net);
  comm::Bus listener(net, "m600");
  int scans = 0;
  std::size_t rings = 0;
  auto sub = listener.subscribe<msgs::PointCloud>("m600/lidar/points", [&](const msgs::PointCloud& c) {
    ++scans;
    rings = c.ring.empty() ? 0 : *std::max_element(c.ring.begin(), c.ring.end()) + 1;
  });
  sim.start();
  pilots.start();
  net.runUntil(Time::fromSeconds(60));
  EXPECT_TRUE(sim.statistics().collisions.empty());
  EXPECT_NEAR(scans, 600, 1);  // 10 Hz for 60 s
  EXPECT_EQ(rings, 16u);
  for (std::size_t i = 0; i < sim.robotCount(); ++i) {
    const auto t = sim.truth(i);
    const auto& name = sim.scenario().spec.robots[i].name;
    if (name == "siar") {
      // Inside the annex or beyond by now (its entrance is at y = 0.7).
      EXPECT_GT(t.pose.translation().y(), 0.7) << name;
    } else if (name != "m210_2") {
      EXPECT_TRUE(t.airborne) << name;
      EXPECT_GT(t.pose.translation().z(), 4.0) << name;
    }
  }
}

std::string scenarioError(const std::string& robots_yaml) {
  brigade::testing::TempDir dir;
  const auto src = kScenario.parent_path();
  std::filesystem::copy(src / "arena.yaml", dir / "arena.yaml");
  std::filesystem::create_directories(dir / "robots");
  for (const char* f : {"m600.yaml", "m210.yaml", "siar.yaml"}) std::filesystem::copy(src / "robots" / f, dir / "robots" / f);
  std::ofstream(dir / "s.yaml") << "name: t\narena: arena.yaml\n" << robots_yaml;
  try {
    loadScenario(dir / "s.yaml");
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Simulation, BadScenariosAreRejected) {
  EXPECT_THAT(scenarioError("robots:\n  - {name: a, profile: robots/m210.yaml, start: [5, 0.7, 2.0]}\n"),
              HasSubstr("'robots[0].start': robot 'a' would start inside the geometry"));
  EXPECT_THAT(scenarioError("robots:\n  - {name: a, profile: robots/m210.yaml}\n  - {name: a, profile: robots/m210.yaml, start: [3, -10, 0]}\n"),
              HasSubstr("'robots[1].name': robot 'a' appears twice"));
  EXPECT_THAT(scenarioError("robots:\n  - {name: a, profile: robots/m210.yaml, start: [3, -10, 0], speed: 3}\n"),
              HasSubstr("'robots[0].speed': unknown key"));
  EXPECT_THAT(scenarioError("physics_rate_hz: -5\n"), HasSubstr("'physics_rate_hz': value -5 is out of range [10, 2000]"));
  EXPECT_THAT(scenarioError("robots:\n  - {name: a, profile: robots/none.yaml}\n"), HasSubstr("none.yaml: cannot open"));
}

TEST(Gps, FaultsDriftJumpAndDrop) {
  GpsParams p;
  p.noise_m = 0;
  p.faults = {GpsFault{"drift", 10, 70, {0.1, 0, 0}, {}}, GpsFault{"jump", 100, 110, {}, {15, 0, 0}},
              GpsFault{"dropout", 200, 210, {}, {}}};
  TriangleMesh floor;
  floor.addBox({-50, -50, -1}, {50, 50, 0}, 0);
  const RayCaster caster(floor);
  const GpsModel gps(p, {24.4, 54.4, 5}, RandomStream(1));
  auto enu = [&](double t) {
    const auto f = gps.measure(caster, {1, 2, 3}, Time::fromSeconds(t), 0);
    EXPECT_EQ(f.status, msgs::GpsFix::Status::Fix);
    return gps.plane().toEnu({f.latitude_deg, f.longitude_deg, f.altitude_m});
  };
  EXPECT_NEAR((enu(5) - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-6);
  EXPECT_NEAR(enu(40).x(), 1 + 0.1 * 30, 1e-6);  // 30 s of drift at 0.1 m/s
  EXPECT_NEAR(enu(105).x(), 16, 1e-6);
  EXPECT_NEAR(enu(120).x(), 1, 1e-6);
  EXPECT_EQ(gps.measure(caster, {1, 2, 3}, Time::fromSeconds(205), 0).status, msgs::GpsFix::Status::NoFix);
  // Under a roof every satellite is hidden: no fix.
  TriangleMesh roof = floor;
  roof.addBox({-50, -50, 10}, {50, 50, 11}, 0);
  EXPECT_EQ(gps.measure(RayCaster(roof), {1, 2, 3}, Time::fromSeconds(5), 0).status, msgs::GpsFix::Status::NoFix);
}

TEST(Vehicles, UavFollowsItsLagAndLimits) {
  UavDynamicsParams p;
  UavDynamics uav(p, {0, 0, 0}, 0);
  uav.command({{Time{}, "map"}, {1, 0, 0}, 0});
  uav.step(0.01, Eigen::Vector3d::Zero(), 0);
  EXPECT_EQ(uav.velocity().norm(), 0.0);  // landed: commands are ignored
  uav.takeOff();
  for (int i = 0; i < 300 && uav.mode() != UavDynamics::Mode::Flying; ++i) uav.step(0.01, Eigen::Vector3d::Zero(), 0);
  ASSERT_EQ(uav.mode(), UavDynamics::Mode::Flying);
  EXPECT_NEAR(uav.position().z(), p.takeoff_height, 0.05);
  uav.command({{Time{}, "map"}, {20, 0, 0}, 0});  // above the 5 m/s limit
  double t = 0;
  for (; t < 0.4 - 1e-9; t += 0.01) uav.step(0.01, Eigen::Vector3d::Zero(), 0);
  // After one time constant: at most 63% of the (saturated) command, and limited by 3 m/s^2.
  EXPECT_LE(uav.velocity().x(), 0.632 * 5.0 + 0.05);
  EXPECT_LE(uav.velocity().x(), 3.0 * 0.4 + 0.02);
  for (; t < 6; t += 0.01) uav.step(0.01, Eigen::Vector3d::Zero(), 0);
  EXPECT_NEAR(uav.velocity().x(), 5.0, 0.01);
  EXPECT_GT(rollPitchYawOf(uav.pose().linear()).pitch, -1e-9);  // no nose-up while holding speed
}

TEST(Vehicles, UgvRespectsItsLimits) {
  UgvDynamics ugv(UgvDynamicsParams{}, {0, 0, 0}, 0);
  ugv.command({{Time{}, "base_link"}, {3, 0, 0}, 5});
  for (int i = 0; i < 500; ++i) ugv.step(0.01, [](double, double) { return 0.0; });
  EXPECT_NEAR(ugv.speed(), 0.7, 1e-6);
  EXPECT_NEAR(ugv.yawRate(), 1.0, 1e-6);
}

}  // namespace
}  // namespace brigade::sim
