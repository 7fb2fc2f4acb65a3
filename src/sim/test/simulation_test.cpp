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
  auto scenario = loadScenario(kScenario, seed);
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

/// A scenario folder with the default arena and profiles, `scenario_yaml` after a name and arena
/// line, and `extra` files; returns the loader's error.
struct ScenarioFolder {
  brigade::testing::TempDir dir;
  explicit ScenarioFolder(const std::string& scenario_yaml, const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    const auto src = kScenario.parent_path();
    std::filesystem::copy(src / "arena.yaml", dir / "arena.yaml");
    std::filesystem::create_directories(dir / "robots");
    for (const char* f : {"m600.yaml", "m210.yaml", "siar.yaml"}) std::filesystem::copy(src / "robots" / f, dir / "robots" / f);
    for (const auto& [name, text] : extra) std::ofstream(dir / name) << text;
    std::ofstream(dir / "s.yaml") << "name: t\narena: arena.yaml\n" << scenario_yaml;
  }
  std::filesystem::path file() const { return dir / "s.yaml"; }
};

std::string scenarioError(const std::string& yaml, const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  const ScenarioFolder folder(yaml, extra);
  try {
    loadScenario(folder.file());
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

TEST(Simulation, BadFiresClutterAndRatesAreRejected) {
  // A plate centred inside the tower's south wall (its faces are y = 0.6 and 0.8).
  EXPECT_THAT(scenarioError("fire_placement: fixed\nfires:\n  - {name: f, kind: facade, position: [2.0, 0.7, 2.5], normal: [0, -1, 0]}\n"),
              HasSubstr("'fires[0].position': fire 'f' lies inside 'tower_south'"));
  EXPECT_THAT(scenarioError("fire_placement: fixed\nfires:\n  - {name: f, kind: facade, position: [2.0, -3.0, 2.5], normal: [0, -1, 0]}\n"),
              HasSubstr("'fires[0].position': fire 'f' is not on a surface"));
  EXPECT_THAT(scenarioError("fire_placement: fixed\nfires:\n  - {name: f, kind: outdoor, floor: 1, position: [-15, -5, 0], normal: [0, 0, 1]}\n"),
              HasSubstr("'fires[0].floor': outdoor fires are on the ground"));
  EXPECT_THAT(scenarioError("variant: grand_challenge\nfire_placement: fixed\nfires:\n  - {kind: outdoor, position: [-15, -5, 0], normal: [0, 0, 1]}\n"),
              HasSubstr("'fires[0].kind': the grand challenge has no outdoor (blanket) fires"));
  EXPECT_THAT(scenarioError("clutter:\n  - {name: crate, min: [0, 0, 0], max: [1, 1, 1], material: marble}\n"),
              HasSubstr("'clutter[0].material': unknown arena material 'marble'"));
  EXPECT_THAT(scenarioError("resets:\n  - {time_s: 10, robot: ghost}\n"), HasSubstr("'resets[0].robot': no robot named 'ghost'"));
  EXPECT_THAT(scenarioError("takeoff_zone: {min: [-5, -13, 0], max: [3, -11, 0]}\nrobots:\n  - {name: a, profile: robots/m210.yaml, start: [10, -12, 0]}\n"),
              HasSubstr("'robots[0].start': UAV 'a' must start in the shared take-off zone"));
  // A negative rate in a robot profile names the profile file and the key.
  const std::string error = scenarioError("robots:\n  - {name: a, profile: robots/bad.yaml, start: [3, -10, 0]}\n",
                                          {{"robots/bad.yaml", "platform: m210\nthermal_cameras:\n  - {name: front, rate_hz: -9}\n"}});
  EXPECT_THAT(error, HasSubstr("bad.yaml: line 3"));
  EXPECT_THAT(error, HasSubstr("'thermal_cameras[0].rate_hz': value -9 is out of range"));
  EXPECT_THAT(scenarioError("robots:\n  - {name: a, profile: robots/bad.yaml, start: [3, -10, 0]}\n",
                            {{"robots/bad.yaml", "platform: m210\npump: {mount: pan_tilt}\n"}}),
              HasSubstr("'has_pan_tilt': a camera or the nozzle is mounted on the pan & tilt unit"));
}

TEST(Simulation, FiresAreDrawnByTheRulesFromTheSeed) {
  const auto a = loadScenario(kScenario, 1), b = loadScenario(kScenario, 1), c = loadScenario(kScenario, 2);
  ASSERT_EQ(a.fires.size(), 8u);
  int facade[3] = {0, 0, 0}, indoor[3] = {0, 0, 0}, outdoor = 0;
  for (const auto& f : a.fires) {
    if (f.kind == msgs::FireKind::Facade) ++facade[f.floor];
    if (f.kind == msgs::FireKind::Indoor) ++indoor[f.floor];
    if (f.kind == msgs::FireKind::Outdoor) ++outdoor;
    EXPECT_EQ(fireProblem(a.world, f), "") << f.name;
  }
  for (int floor = 0; floor < 3; ++floor) {
    EXPECT_EQ(facade[floor], 1);
    EXPECT_EQ(indoor[floor], 1);
  }
  EXPECT_EQ(outdoor, 2);
  EXPECT_NE(a.fires[6].position, a.fires[7].position);  // two different outdoor sites
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.fires.size(); ++i) {
    same = same && a.fires[i].position == b.fires[i].position;
    differs = differs || a.fires[i].position != c.fires[i].position;
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
  // Facade fires burn with a flame; the others are plates or discs only.
  for (const auto& f : a.fires) EXPECT_EQ(f.flame, f.kind == msgs::FireKind::Facade) << f.name;
  // Per-trial clutter that the prior map does not have: the parked vehicle and five boxes.
  int clutter = 0;
  for (const auto& s : a.world.surfaces) clutter += !s.in_prior_map;
  EXPECT_EQ(clutter, 6);
}

/// A one-robot world with fixed fires and no wind, run through the Bus as the robots' software will.
struct OneRobotTrial {
  ScenarioFolder folder;
  Scenario scenario;
  comm::InProcessNetwork net{1};
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<comm::Bus> bus;
  OneRobotTrial(const std::string& robot_yaml, const std::string& fires_yaml)
      : folder("wind: {mean: [0, 0, 0], gust_stddev: 0}\nfire_placement: fixed\nfires:\n" + fires_yaml + "robots:\n" + robot_yaml),
        scenario(loadScenario(folder.file())) {
    sim = std::make_unique<Simulation>(scenario, net);
    bus = std::make_unique<comm::Bus>(net, scenario.spec.robots[0].name);
    sim->start();
  }
  void runFor(double seconds) { net.runUntil(net.now() + secondsToDuration(seconds)); }
  template <class M>
  void send(const std::string& topic, M m) {
    m.header.stamp = net.now();
    bus->publish(scenario.spec.robots[0].name + "/" + topic, std::move(m));
  }
};

TEST(Simulation, UgvPutsOutTheIndoorFireWithItsHose) {
  // SIAR facing the annex's west inner wall, 1.6 m from the plate, camera and hose on the pan & tilt.
  OneRobotTrial t("  - {name: siar, profile: robots/siar.yaml, start: [-8.25, 3.0, 0.0], yaw: 3.14159265}\n",
                  "  - {name: indoor_0, kind: indoor, position: [-10.2, 3.0, 1.0], normal: [1, 0, 0]}\n");
  const auto& prof = t.scenario.spec.robots[0].loaded;
  // Aim: the elevation for the nozzle's distance and rise, iterated since the nozzle moves with the tilt.
  const WaterJet jet(prof.pump);
  double tilt = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d head = prof.pan_tilt.offset;
    const Eigen::Vector3d nozzle = head + rotationFromRollPitchYaw(0.0, tilt, 0.0) * prof.pump.nozzle_offset;
    tilt = -jet.aimElevation(-8.25 - nozzle.x() + 10.2, 1.0 - nozzle.z());
  }
  int frames = 0, hot = 0;
  auto sub = t.bus->subscribe<msgs::ThermalImage>("siar/thermal/front/image", [&](const msgs::ThermalImage& img) {
    ++frames;
    hot = 0;
    for (float c : img.celsius) hot += c > 100.0f;
  });
  msgs::PanTiltCommand aim;
  aim.tilt = tilt;
  t.send("pan_tilt", aim);
  t.runFor(3.0);
  EXPECT_GT(hot, 100) << "the camera on the pan & tilt sees the plate";
  msgs::PumpCommand pump;
  pump.on = true;
  t.send("pump", pump);
  t.runFor(70.0);
  EXPECT_GT(frames, 9 * 70);
  const auto outcome = t.sim->fireOutcomes().at(0);
  EXPECT_NEAR(t.sim->statistics().water_emitted_ml, 17.0 * 70, 17.0 * 0.5);
  EXPECT_GT(outcome.water_on_target_l, 0.6);
  EXPECT_EQ(outcome.by, Attacker::Ugv);
  const auto score = t.sim->score();
  EXPECT_NEAR(score.total, 10.0 * std::min(1.0, outcome.water_on_target_l), 1e-9);  // ground-floor indoor fire: weight 10
  EXPECT_FALSE(score.manual_mode);
}

TEST(Simulation, UavDropsItsBlanketOnTheOutdoorFire) {
  // The M600's blanket hangs 0.3 m behind its centre: start so that it hangs over the fire.
  OneRobotTrial t("  - {name: m600, profile: robots/m600.yaml, start: [-14.7, -5.0, 0.0], yaw: 0.0}\n",
                  "  - {name: outdoor_0, kind: outdoor, position: [-15.0, -5.0, 0.0], normal: [0, 0, 1]}\n");
  t.send("flight_mode", msgs::FlightModeCommand{{}, msgs::FlightModeCommand::Action::TakeOff});
  t.runFor(4.0);
  msgs::VelocityCommand climb;
  climb.header.frame_id = "map";
  climb.linear = {0, 0, 1.0};
  t.send("cmd_vel", climb);
  t.runFor(1.5);
  t.send("cmd_vel", msgs::VelocityCommand{{{}, "map"}, Eigen::Vector3d::Zero(), 0.0});
  t.runFor(2.0);
  EXPECT_GT(t.sim->truth(0).pose.translation().z(), 2.0);
  t.send("magnets", msgs::MagnetCommand{{}, msgs::MagnetCommand::Group::Rolling, false});
  t.runFor(1.0);
  t.send("magnets", msgs::MagnetCommand{{}, msgs::MagnetCommand::Group::Dropping, false});
  t.runFor(5.0);
  EXPECT_EQ(t.sim->statistics().blankets_released, 1);
  const auto outcome = t.sim->fireOutcomes().at(0);
  EXPECT_GT(outcome.covered_fraction, 0.6);
  EXPECT_EQ(outcome.by, Attacker::Uav);
  EXPECT_NEAR(t.sim->score().total, 10.0 * outcome.covered_fraction, 1e-9);  // outdoor fire by a UAV: weight 10
}

TEST(Simulation, AResetRefillsAndMarksTheRunManual) {
  ScenarioFolder folder("fire_placement: fixed\nfires:\n  - {kind: indoor, position: [-10.2, 3.0, 1.0], normal: [1, 0, 0]}\n"
                        "resets:\n  - {time_s: 5, robot: siar}\nrobots:\n  - {name: siar, profile: robots/siar.yaml, start: [-8.25, 3.0, 0.0]}\n");
  comm::InProcessNetwork net(1);
  Simulation sim(loadScenario(folder.file()), net);
  comm::Bus bus(net, "siar");
  double water = -1;
  auto sub = bus.subscribe<msgs::PayloadState>("siar/payload", [&](const msgs::PayloadState& p) { water = p.water_litres; });
  sim.start();
  bus.publish("siar/pump", msgs::PumpCommand{{}, true});
  net.runUntil(Time::fromSeconds(4.9));
  EXPECT_NEAR(water, 3.0 - 0.017 * 4.5, 0.02);
  EXPECT_FALSE(sim.manualMode());
  net.runUntil(Time::fromSeconds(5.6));
  EXPECT_NEAR(water, 3.0, 1e-9);  // refilled, and the pump was switched off
  EXPECT_TRUE(sim.manualMode());
  EXPECT_TRUE(sim.score().manual_mode);
  EXPECT_EQ(sim.statistics().resets, 1);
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

// How far a UAV drifts from where its automatic take-off (or, after a calm take-off, landing)
// began in a steady 3 m/s gust (0.9 m/s through the velocity loop), with the hold's gain.
double autoFlightDrift(double hold_gain, bool landing) {
  UavDynamicsParams p;
  p.auto_hold_gain_1_s = hold_gain;
  UavDynamics uav(p, {0, 0, 0}, 0);
  const Eigen::Vector3d gust(3, 0, 0);
  uav.takeOff();
  for (int i = 0; i < 3000 && uav.mode() != UavDynamics::Mode::Flying; ++i) uav.step(0.01, landing ? Eigen::Vector3d::Zero() : gust, 0);
  EXPECT_EQ(uav.mode(), UavDynamics::Mode::Flying);
  if (!landing) return uav.position().head<2>().norm();
  const Eigen::Vector2d start = uav.position().head<2>();
  uav.land();
  for (int i = 0; i < 3000 && uav.mode() != UavDynamics::Mode::Landed; ++i) uav.step(0.01, gust, 0);
  EXPECT_EQ(uav.mode(), UavDynamics::Mode::Landed);
  return (uav.position().head<2>() - start).norm();
}

TEST(Vehicles, TheAutomaticLandingHoldsItsPlaceInAGust) {
  // For the whole descent from 4 m: within half a metre of where it began; without, metres off.
  EXPECT_LT(autoFlightDrift(2.0, true), 0.5);
  EXPECT_GT(autoFlightDrift(0.0, true), 2.0);
}

TEST(Vehicles, TheAutomaticTakeOffHoldsItsPlaceInAGust) {
  // While climbing to the take-off height: the gusty bench's UAVs drifted 2 m into the tower
  // before their first command. A proportional hold stands off push / gain = 0.45 m.
  EXPECT_LT(autoFlightDrift(2.0, false), 0.6);
  EXPECT_GT(autoFlightDrift(0.0, false), 1.0);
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
