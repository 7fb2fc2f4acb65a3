// What the trial and the fire bench need from the simulator: per-robot records of what each fire
// received, comm outages, mounting errors, wet spots, hot things that are not fires, gust shelter
// under slabs, and the bench scenarios.
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/core/error.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/sim/comm_outages.hpp"
#include "brigade/sim/simulation.hpp"
#include "brigade/sim/world.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade::sim {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kScenarios = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3";

/// A scenario folder with the default arena and profiles; `yaml` follows a name and arena line.
struct Folder {
  brigade::testing::TempDir dir;
  explicit Folder(const std::string& yaml) {
    std::filesystem::copy(kScenarios / "arena.yaml", dir / "arena.yaml");
    std::filesystem::create_directories(dir / "robots");
    for (const char* f : {"m600.yaml", "m210.yaml", "siar.yaml"}) std::filesystem::copy(kScenarios / "robots" / f, dir / "robots" / f);
    std::ofstream(dir / "s.yaml") << "name: t\narena: arena.yaml\n" << yaml;
  }
  std::filesystem::path file() const { return dir / "s.yaml"; }
};

std::string loadError(const std::string& yaml) {
  const Folder folder(yaml);
  try {
    loadScenario(folder.file());
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

/// The annex's west inner wall fire, which SIAR waters from the east.
const std::string kIndoorFire = "  - {name: indoor_0, kind: indoor, position: [-10.2, 3.0, 1.0], normal: [1, 0, 0]}\n";
const Eigen::Vector3d kIndoorFirePosition(-10.2, 3.0, 1.0);

/// Pan and tilt that put the jet's centre (still air, no mounting error) on `target` for a UGV at
/// `start` with heading pi, iterated since the nozzle moves with the head.
std::pair<double, double> aimSiar(const RobotProfile& prof, const Eigen::Vector3d& start, const Eigen::Vector3d& target) {
  const WaterJet jet(prof.pump);
  double pan = 0, tilt = 0;
  const Eigen::Matrix3d body = rotationFromRollPitchYaw(0, 0, kPi);
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d nozzle = start + body * (prof.pan_tilt.offset + rotationFromRollPitchYaw(0.0, tilt, pan) * prof.pump.nozzle_offset);
    const Eigen::Vector3d d = body.transpose() * (target - nozzle);
    pan = std::atan2(d.y(), d.x());
    tilt = -jet.aimElevation(d.head<2>().norm(), d.z());
  }
  return {pan, tilt};
}

struct Trial {
  Folder folder;
  Scenario scenario;
  comm::InProcessNetwork net{1};
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<comm::Bus> bus;
  explicit Trial(const std::string& yaml) : folder(yaml), scenario(loadScenario(folder.file())) {
    sim = std::make_unique<Simulation>(scenario, net);
    bus = std::make_unique<comm::Bus>(net, "test");
    sim->start();
  }
  void runFor(double seconds) { net.runUntil(net.now() + secondsToDuration(seconds)); }
  template <class M>
  void send(const std::string& topic, M m) {
    m.header.stamp = net.now();
    bus->publish(topic, std::move(m));
  }
  void aim(const std::string& robot, double pan, double tilt) {
    msgs::PanTiltCommand c;
    c.pan = pan;
    c.tilt = tilt;
    send(robot + "/pan_tilt", c);
  }
  void pump(const std::string& robot, bool on) { send(robot + "/pump", msgs::PumpCommand{{}, on}); }
};

const std::string kCalm = "wind: {mean: [0, 0, 0], gust_stddev: 0}\nfire_placement: fixed\n";

TEST(FireRecords, EachRobotsWaterIsKeptAndTheFirstAttackerSetsTheWeight) {
  // Two SIARs 1.2 m apart water one plate from 1.9 m.
  const Eigen::Vector3d a(-8.3, 2.4, 0.0), b(-8.3, 3.6, 0.0);
  Trial t(kCalm + "fires:\n" + kIndoorFire +
          "robots:\n  - {name: ugv_a, profile: robots/siar.yaml, start: [-8.3, 2.4, 0.0], yaw: 3.14159265}\n"
          "  - {name: ugv_b, profile: robots/siar.yaml, start: [-8.3, 3.6, 0.0], yaw: 3.14159265}\n");
  const auto& prof = t.scenario.spec.robots[0].loaded;
  const auto [pan_a, tilt_a] = aimSiar(prof, a, kIndoorFirePosition);
  const auto [pan_b, tilt_b] = aimSiar(prof, b, kIndoorFirePosition);
  t.aim("ugv_a", pan_a, tilt_a);
  t.aim("ugv_b", pan_b, tilt_b);
  t.runFor(2.0);
  t.pump("ugv_a", true);
  t.runFor(10.0);
  t.pump("ugv_b", true);
  t.runFor(5.0);
  t.pump("ugv_a", false);
  t.pump("ugv_b", false);
  t.runFor(3.0);
  const auto outcome = t.sim->fireOutcomes().at(0);
  ASSERT_EQ(outcome.contributions.size(), 2u);
  const auto& ca = outcome.contributions[0];
  const auto& cb = outcome.contributions[1];
  EXPECT_EQ(ca.robot, "ugv_a");
  EXPECT_EQ(cb.robot, "ugv_b");
  // 15 s and 5 s of 17 ml/s, most of it in the opening.
  EXPECT_GT(ca.water_on_target_l, 0.6 * 0.017 * 15);
  EXPECT_GT(cb.water_on_target_l, 0.6 * 0.017 * 5);
  EXPECT_LT(cb.water_on_target_l, ca.water_on_target_l);
  EXPECT_NEAR(ca.water_on_target_l + cb.water_on_target_l, outcome.water_on_target_l, 1e-12);
  EXPECT_EQ(outcome.by, Attacker::Ugv);
}

TEST(FireRecords, EachRobotsBlanketCoverIsKept) {
  // The M600's blanket hangs 0.3 m behind its centre: start so that it hangs over the fire.
  Trial t(kCalm + "fires:\n  - {name: outdoor_0, kind: outdoor, position: [-15.0, -5.0, 0.0], normal: [0, 0, 1]}\n"
                  "robots:\n  - {name: m600, profile: robots/m600.yaml, start: [-14.7, -5.0, 0.0], yaw: 0.0}\n"
                  "  - {name: siar, profile: robots/siar.yaml, start: [-7.2, -8.0, 0.0]}\n");
  t.send("m600/flight_mode", msgs::FlightModeCommand{{}, msgs::FlightModeCommand::Action::TakeOff});
  t.runFor(4.0);
  t.send("m600/cmd_vel", msgs::VelocityCommand{{{}, "map"}, Eigen::Vector3d(0, 0, 1.0), 0.0});
  t.runFor(1.5);
  t.send("m600/cmd_vel", msgs::VelocityCommand{{{}, "map"}, Eigen::Vector3d::Zero(), 0.0});
  t.runFor(2.0);
  t.send("m600/magnets", msgs::MagnetCommand{{}, msgs::MagnetCommand::Group::Rolling, false});
  t.runFor(1.0);
  t.send("m600/magnets", msgs::MagnetCommand{{}, msgs::MagnetCommand::Group::Dropping, false});
  t.runFor(5.0);
  const auto outcome = t.sim->fireOutcomes().at(0);
  ASSERT_EQ(outcome.contributions.size(), 1u);
  EXPECT_EQ(outcome.contributions[0].robot, "m600");
  EXPECT_GT(outcome.covered_fraction, 0.6);
  EXPECT_DOUBLE_EQ(outcome.contributions[0].covered_fraction, outcome.covered_fraction);
  EXPECT_EQ(outcome.contributions[0].water_on_target_l, 0.0);
}

TEST(CommOutages, CutTheLinksOfAHostOrAPairForTheirWindow) {
  const Folder folder(kCalm + "fires:\n" + kIndoorFire +
                      "robots:\n  - {name: siar, profile: robots/siar.yaml, start: [-7.2, -8.0, 0.0]}\n"
                      "  - {name: m600, profile: robots/m600.yaml, start: [-4.0, -12.0, 0.0]}\n"
                      "comm_outages:\n  - {start_s: 2, duration_s: 3, host: station}\n  - {start_s: 10, duration_s: 1, host: siar, peer: m600}\n");
  const auto scenario = loadScenario(folder.file());
  const auto windows = commOutageWindows(scenario);
  using W = OutageWindows;
  const W station{{Time::fromSeconds(2), Time::fromSeconds(5)}};
  EXPECT_EQ(windows.at({"station", "siar"}), station);
  EXPECT_EQ(windows.at({"m600", "station"}), station);
  EXPECT_EQ(windows.at({"siar", "m600"}), (W{{Time::fromSeconds(10), Time::fromSeconds(11)}}));
  EXPECT_EQ(windows.count({"siar", "siar"}), 0u);

  // On the Bus: the station's messages do not reach a robot during the window, and do after it.
  comm::InProcessNetwork net(1);
  comm::LinkModel base;
  base.latency = std::chrono::milliseconds(5);
  applyCommOutages(scenario, net, base);
  comm::Bus station_bus(net, "station"), robot_bus(net, "siar");
  std::vector<double> received;
  auto sub = robot_bus.subscribe<msgs::PumpCommand>("siar/pump", [&](const msgs::PumpCommand& m) { received.push_back(m.header.stamp.seconds()); });
  for (double s : {1.0, 3.0, 6.0}) {
    net.runUntil(Time::fromSeconds(s));
    station_bus.publish("siar/pump", msgs::PumpCommand{{net.now(), ""}, true});
  }
  net.runUntil(Time::fromSeconds(7));
  EXPECT_EQ(received, (std::vector<double>{1.0, 6.0}));

  EXPECT_THAT(loadError("comm_outages:\n  - {start_s: 1, duration_s: 2, host: ghost}\n"),
              HasSubstr("'comm_outages[0].host': no robot named 'ghost'"));
  EXPECT_THAT(loadError("comm_outages:\n  - {start_s: 1, duration_s: 0, host: station}\n"), HasSubstr("'comm_outages[0].duration_s'"));
}

/// SIAR aiming its head (camera and hose) at the indoor plate from 2.0 m, with a nozzle error.
struct MisalignedSiar : Trial {
  explicit MisalignedSiar(const std::string& errors)
      : Trial(kCalm + "fires:\n" + kIndoorFire + "robots:\n  - {name: siar, profile: robots/siar.yaml, start: [-8.05, 3.0, 0.0], yaw: 3.14159265}\n" +
              errors) {
    const auto [pan, tilt] = aimSiar(scenario.spec.robots[0].loaded, Eigen::Vector3d(-8.05, 3.0, 0.0), kIndoorFirePosition);
    aim("siar", pan, tilt);
    runFor(2.0);
  }
  double waterAfter(double seconds) {
    pump("siar", true);
    runFor(seconds);
    pump("siar", false);
    runFor(2.0);
    return sim->fireOutcomes().at(0).water_on_target_l;
  }
};

TEST(MountingErrors, AMisalignedHoseMissesWhereTheCameraAims) {
  const std::string error = "mounting_errors:\n  - {robot: siar, nozzle: {pan_deg: 4, tilt_deg: 2}}\n";
  MisalignedSiar aligned(""), misaligned(error);
  const double good = aligned.waterAfter(20.0), bad = misaligned.waterAfter(20.0);
  EXPECT_GT(good, 0.8 * 0.017 * 20);
  EXPECT_LT(bad, 0.7 * good) << "4 deg of pan and 2 of tilt at 2 m put much of the jet beside the opening";
  EXPECT_EQ(aligned.sim->statistics().water_emitted_ml, misaligned.sim->statistics().water_emitted_ml);
  // The water that missed cools the plate beside the opening: the wet spot's centroid is off its
  // centre, on the side the error turns the hose to.
  const FireAppearance look = misaligned.sim->appearance(0, misaligned.net.now());
  ASSERT_EQ(look.cooling_cells, 24);
  const Fire& f = misaligned.sim->fires()[0];
  double sum = 0, su = 0;
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 24; ++i) {
      const double c = look.cooling[static_cast<std::size_t>(j) * 24 + i];
      sum += c;
      su += c * ((i + 0.5) / 24 * 2 - 1) * f.half_size_m;
    }
  ASSERT_GT(sum, 0);
  // The body's left (pan > 0) at heading pi is world -y; face u = up x normal = z x x = +y.
  EXPECT_LT(su / sum, -0.05);
  EXPECT_THAT(loadError("mounting_errors:\n  - {robot: ghost, nozzle: {pan_deg: 4}}\n"), HasSubstr("'mounting_errors[0].robot': no robot named 'ghost'"));
  EXPECT_THAT(loadError("robots:\n  - {name: s, profile: robots/siar.yaml, start: [-7.2, -8.0, 0.0]}\n"
                        "mounting_errors:\n  - {robot: s, cameras: [{camera: rear, pan_deg: 1}]}\n"),
              HasSubstr("robot 's' has no camera named 'rear'"));
}

TEST(MountingErrors, ACameraErrorMovesTheFireInTheImage) {
  const auto column = [](const std::string& errors) {
    MisalignedSiar t(errors);
    t.aim("siar", 0.0, 0.0);  // the camera straight at the plate (the hose's aim looks above it)
    t.runFor(2.0);
    double sum = 0, n = 0;
    auto sub = t.bus->subscribe<msgs::ThermalImage>("siar/thermal/front/image", [&](const msgs::ThermalImage& img) {
      sum = n = 0;
      for (int v = 0; v < img.height; ++v)
        for (int u = 0; u < img.width; ++u)
          if (img.celsius[static_cast<std::size_t>(v) * img.width + u] > 100.0f) sum += u, ++n;
    });
    t.runFor(0.5);
    return n > 50 ? sum / n : -1.0;
  };
  const double straight = column(""), panned = column("mounting_errors:\n  - {robot: siar, cameras: [{camera: front, pan_deg: 4}]}\n");
  ASSERT_GT(straight, 0);
  ASSERT_GT(panned, 0);
  // Panned 4 deg left, the camera sees the plate f tan(4 deg) = 39 px further right.
  const double f = 160.0 / std::tan(16.0 * kPi / 180.0);
  EXPECT_NEAR(panned - straight, f * std::tan(4.0 * kPi / 180.0), 6.0);
}

TEST(WetSpots, WaterCoolsThePlateWhereItLandsAndTheSpotFades) {
  // Spray a burst with the head aimed for the jet (its camera then looks above the plate), then
  // look at the plate, as a calibration would.
  MisalignedSiar t("mounting_errors:\n  - {robot: siar, nozzle: {pan_deg: 8}}\n");
  const auto [pan, tilt] = aimSiar(t.scenario.spec.robots[0].loaded, Eigen::Vector3d(-8.05, 3.0, 0.0), kIndoorFirePosition);
  int cool = 0, hot = 0;
  auto sub = t.bus->subscribe<msgs::ThermalImage>("siar/thermal/front/image", [&](const msgs::ThermalImage& img) {
    cool = hot = 0;
    for (float c : img.celsius) cool += c > 45.0f && c < 80.0f, hot += c > 100.0f;
  });
  t.aim("siar", 0.0, 0.0);
  t.runFor(2.0);
  const int cool_dry = cool, hot_dry = hot;
  t.aim("siar", pan, tilt);
  t.runFor(2.0);
  t.waterAfter(8.0);
  t.aim("siar", 0.0, 0.0);
  t.runFor(1.5);
  const int cool_wet = cool, hot_wet = hot;
  const Fire& f = t.sim->fires()[0];
  double peak = 0;
  for (float c : t.sim->appearance(0, t.net.now()).cooling) peak = std::max<double>(peak, c);
  EXPECT_GT(peak, 0.9 * (f.celsius - 30.0)) << "a soaked cell reads near the water's temperature";
  EXPECT_GT(cool_wet, cool_dry + 100) << "the camera sees the cooled spot";
  EXPECT_LT(hot_wet, hot_dry - 100);
  t.runFor(60.0);
  double left = 0;
  for (float c : t.sim->appearance(0, t.net.now()).cooling) left = std::max<double>(left, c);
  EXPECT_LT(left, 0.2 * peak) << "the plate reheats within tens of seconds";
  EXPECT_GT(hot_dry, 1000);
  EXPECT_LT(cool, cool_dry + 20);
}

TEST(HotObjects, GlintsShowOnlyNearTheSunsMirrorDirection) {
  SunSpec sun;
  sun.azimuth_deg = 180;  // due south, 45 deg up
  sun.elevation_deg = 45;
  HotObjectSpec g;
  g.kind = "glint";
  g.position = {0, 0, 0};
  g.normal = {0, 0, 1};
  g.celsius = 150;
  g.glint_half_angle_deg = 4;
  const HotObject glint(g, 35.0);
  // The mirror direction of a flat plate: towards the north, 45 deg up.
  const auto peak = glint.seenFrom(Eigen::Vector3d(0, 10, 10), Time{}, sun);
  ASSERT_TRUE(peak.has_value());
  EXPECT_NEAR(peak->celsius, 150.0, 1e-6);
  const auto edge = glint.seenFrom(Eigen::Vector3d(0, 10, 9.0), Time{}, sun);  // 2.9 deg off
  ASSERT_TRUE(edge.has_value());
  EXPECT_LT(edge->celsius, 100.0);
  EXPECT_FALSE(glint.seenFrom(Eigen::Vector3d(0, 10, 8.0), Time{}, sun).has_value());  // 6 deg off
  EXPECT_FALSE(glint.seenFrom(Eigen::Vector3d(3, 10, 10), Time{}, sun).has_value());
  // A hot plate is hot from any side it faces, not from behind.
  HotObjectSpec p;
  p.normal = {0, -1, 0};
  const HotObject plate(p, 35.0);
  EXPECT_TRUE(plate.seenFrom(Eigen::Vector3d(1, -5, 2), Time{}, sun).has_value());
  EXPECT_FALSE(plate.seenFrom(Eigen::Vector3d(1, 5, 2), Time{}, sun).has_value());
}

TEST(HotObjects, ACurvedGlintMovesOverItsFaceAsTheViewpointMoves) {
  SunSpec sun;
  sun.azimuth_deg = 180;
  sun.elevation_deg = 45;
  HotObjectSpec g;
  g.kind = "glint";
  g.position = {0, 0, 1.5};
  g.normal = {0, 0, 1};
  g.width_m = 4.0;
  g.height_m = 2.0;
  g.curvature_radius_m = 2.0;
  g.radius_m = 0.05;
  g.celsius = 150;
  const HotObject glint(g, 35.0);
  // From the mirror direction the spot is at the top; from elsewhere it has moved over the roof.
  const auto top = glint.seenFrom(Eigen::Vector3d(0, 10, 11.5), Time{}, sun);
  const auto side = glint.seenFrom(Eigen::Vector3d(6, 10, 6.5), Time{}, sun);
  ASSERT_TRUE(top.has_value());
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR((top->centre - Eigen::Vector3d(0, 0, 1.55)).norm(), 0, 1e-6);
  EXPECT_GT((side->centre - top->centre).norm(), 0.3);
  EXPECT_DOUBLE_EQ(side->celsius, 150.0);
  // Seen from so far aside that the specular point would be off the face: nothing.
  EXPECT_FALSE(glint.seenFrom(Eigen::Vector3d(10, -10, 1.6), Time{}, sun).has_value());
}

TEST(HotObjects, AnExhaustDrivesBackAndForth) {
  HotObjectSpec e;
  e.kind = "exhaust";
  e.position = {0, 0, 0.4};
  e.path_to = {10, 0, 0.4};
  e.speed_m_s = 0.5;
  const HotObject exhaust(e, 35.0);
  EXPECT_NEAR((exhaust.positionAt(Time::fromSeconds(4)) - Eigen::Vector3d(2, 0, 0.4)).norm(), 0, 1e-9);
  EXPECT_NEAR((exhaust.positionAt(Time::fromSeconds(24)) - Eigen::Vector3d(8, 0, 0.4)).norm(), 0, 1e-9);  // on its way back
  const auto spot = exhaust.seenFrom(Eigen::Vector3d(0, -5, 1), Time::fromSeconds(4), SunSpec{});
  ASSERT_TRUE(spot.has_value());
  EXPECT_EQ(spot->shape, HotSpot::Shape::Sphere);
}

TEST(HotObjects, TheCameraRendersThemButTheyAreNotScoredNorInThePriorMap) {
  World world;
  world.ambient_celsius = 30;
  const auto concrete = world.addMaterial({"concrete", 34.0, 1.0});
  world.addSolidBox({-20, -20, -0.1}, {20, 20, 0}, world.addSurface({"ground", concrete, true}));
  world.addSolidBox({5, -5, 0}, {5.2, 5, 4}, world.addSurface({"wall", concrete, true}));
  const RayCaster caster(world.mesh);
  ThermalCameraParams p;
  p.noise_celsius = 0;
  p.dead_pixel_fraction = 0;
  const ThermalCamera cam(p, RandomStream(1));
  HotSpot sheet;  // an 80 deg C metal sheet on the wall, 1 x 1 m
  sheet.centre = {4.99, 0, 1.5};
  sheet.normal = {-1, 0, 0};
  sheet.u_axis = {0, -1, 0};
  sheet.v_axis = {0, 0, 1};
  sheet.celsius = 80;
  HotSpot exhaust;  // a 0.1 m sphere in front of the wall, at 300 deg C
  exhaust.shape = HotSpot::Shape::Sphere;
  exhaust.centre = {3.0, 0.6, 1.9};
  exhaust.radius = 0.1;
  exhaust.celsius = 300;
  HotSpot hidden = exhaust;  // behind the wall
  hidden.centre = {7.0, -1.5, 1.5};
  const std::vector<HotSpot> spots{sheet, exhaust, hidden};
  const ThermalScene scene{&world, &caster, {}, {}, spots};
  Pose3 pose = Pose3::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 1.5);
  const auto frame = cam.render(scene, pose, Time{}, 0, "cam");
  int warm = 0, very_hot = 0;
  for (float c : frame.image.celsius) warm += std::abs(c - 80.0f) < 0.5f, very_hot += c > 250.0f;
  const double fpx = cam.intrinsics().fx;
  EXPECT_NEAR(warm, std::pow(fpx / 5.0, 2), 0.1 * std::pow(fpx / 5.0, 2));  // 1 m at 5 m
  const double disc = kPi * std::pow(0.1 * fpx / Eigen::Vector3d(3.0, 0.6, 0.4).norm(), 2);
  EXPECT_NEAR(very_hot, disc, 0.35 * disc);  // one sphere; the one behind the wall is hidden

  // In a scenario: loaded from the file, nothing in the world's surfaces, no fire outcome.
  const auto s = loadScenario(kScenarios / "default.yaml");
  EXPECT_GE(s.hot_objects.size(), 4u);
  int kinds[3] = {0, 0, 0};
  for (const auto& h : s.hot_objects) ++kinds[h.spec().kind == "hot_plate" ? 0 : h.spec().kind == "glint" ? 1 : 2];
  EXPECT_GE(kinds[0], 1);
  EXPECT_GE(kinds[1], 1);
  EXPECT_GE(kinds[2], 1);
  EXPECT_EQ(s.fires.size(), 8u);
  for (const auto& surface : s.world.surfaces) EXPECT_EQ(surface.name.find("exhaust"), std::string::npos);
  EXPECT_THAT(loadError("hot_objects:\n  - {name: x, kind: hot_plate, position: [100, 0, 0]}\n"),
              HasSubstr("'hot_objects[0].position': hot object 'x' lies outside the arena"));
  EXPECT_THAT(loadError("hot_objects:\n  - {kind: lava, position: [0, 0, 0]}\n"), HasSubstr("'hot_objects[0].kind'"));
}

/// Largest horizontal excursion of a UAV hovering for 20 s after take-off, in 3 m/s gusts.
double hoverExcursion(const std::string& start) {
  Trial t("wind: {mean: [0, 0, 0], gust_stddev: 3.0}\nfire_placement: fixed\nfires:\n" + kIndoorFire +
          "robots:\n  - {name: uav, profile: robots/m210.yaml, start: " + start + "}\n");
  t.send("uav/flight_mode", msgs::FlightModeCommand{{}, msgs::FlightModeCommand::Action::TakeOff});
  t.runFor(4.0);
  const Eigen::Vector3d origin = t.sim->truth(0).pose.translation();
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    t.runFor(0.1);
    worst = std::max(worst, (t.sim->truth(0).pose.translation() - origin).head<2>().norm());
  }
  EXPECT_TRUE(t.sim->statistics().collisions.empty());
  return worst;
}

TEST(Shelter, GustsAreWeakerUnderASlab) {
  const double open = hoverExcursion("[20.0, 0.0, 0.0]");
  const double indoors = hoverExcursion("[7.5, 3.0, 0.0]");  // the tower's ground floor, slab at 5 m
  EXPECT_GT(open, 0.3);
  EXPECT_LT(indoors, 0.4 * open);
}

TEST(BenchScenarios, LoadWithOneFirePerAttackKindHotObjectsAndSiarsError) {
  for (const char* name : {"fire-calm.yaml", "fire-gusty.yaml"}) {
    SCOPED_TRACE(name);
    const auto s = loadScenario(kScenarios / "bench" / name);
    int facade = 0, indoor_ground = 0, indoor_upper = 0, outdoor = 0;
    for (const auto& f : s.fires) {
      facade += f.kind == msgs::FireKind::Facade;
      indoor_ground += f.kind == msgs::FireKind::Indoor && f.floor == 0;
      indoor_upper += f.kind == msgs::FireKind::Indoor && f.floor > 0;
      outdoor += f.kind == msgs::FireKind::Outdoor;
    }
    EXPECT_EQ(facade, 1);
    EXPECT_EQ(indoor_ground, 1);
    EXPECT_EQ(indoor_upper, 1);
    EXPECT_EQ(outdoor, 1);
    EXPECT_GE(s.hot_objects.size(), 4u);
    ASSERT_EQ(s.spec.mounting_errors.size(), 1u);
    EXPECT_EQ(s.spec.mounting_errors[0].robot, "siar");
    EXPECT_EQ(s.spec.mounting_errors[0].nozzle.pan_deg, 4.0);
    EXPECT_EQ(s.spec.mounting_errors[0].nozzle.tilt_deg, 2.0);
    const bool gusty = std::string(name) == "fire-gusty.yaml";
    EXPECT_EQ(s.spec.wind.gust_stddev, gusty ? 2.7 : 0.0);
    if (!gusty) {
      EXPECT_EQ(s.spec.wind.mean.norm(), 0.0);
    }
  }
}

}  // namespace
}  // namespace brigade::sim
