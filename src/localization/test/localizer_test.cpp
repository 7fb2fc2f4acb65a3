#include "brigade/localization/localizer.hpp"

#include <cmath>
#include <iostream>
#include <numeric>

#include <gtest/gtest.h>

#include "brigade/core/angles.hpp"
#include "brigade/core/error.hpp"
#include "brigade/localization/scan_localization.hpp"
#include "scene.hpp"

namespace brigade::localization {
namespace {

struct Fixture {
  map::VoxelGrid grid = test::room();
  map::LikelihoodGrid likelihood = map::LikelihoodGrid::build(grid, 0.1);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

LocalizerParams defaults() {
  LocalizerParams p;
  p.sigma_m = 0.1;
  return p;
}

double stddev(const std::vector<double>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / (v.size() - 1));
}

// The paper's model: dx drawn with sigma ratio * |dx|, plus N_x; rotated by each particle's yaw.
TEST(Localizer, PredictionSpreadsAsSpecified) {
  const auto& f = fixture();
  auto p = defaults();
  Localizer loc(f.grid, f.likelihood, p, RandomStream(1));
  const std::size_t n = 40000;
  loc.setParticles(std::vector<Pose4>(n, Pose4{5, 4, 1, kPi / 2}));
  loc.predict(2.0, 0.0, 0.5, 0.2);
  std::vector<double> x, y, z, yaw;
  for (std::size_t i = 0; i < n; ++i) {
    const auto q = loc.particle(i);
    x.push_back(q.x), y.push_back(q.y), z.push_back(q.z), yaw.push_back(q.yaw);
  }
  const auto& m = p.motion;
  // Facing +y, a forward increment moves +y; the lateral (x) spread is N_x alone (dy = 0).
  const double mean_y = std::accumulate(y.begin(), y.end(), 0.0) / n;
  EXPECT_NEAR(mean_y, 6.0, 0.005);
  // The forward spread combines the proportional term and N_y; the yaw noise barely adds.
  EXPECT_NEAR(stddev(y), std::hypot(m.translation_ratio * 2.0, m.n_y_m), 0.05 * std::hypot(0.1, 0.03));
  EXPECT_NEAR(stddev(x), m.n_x_m, 0.04 * m.n_x_m);
  EXPECT_NEAR(stddev(z), std::hypot(m.z_ratio * 0.5, m.n_z_m), 0.04 * std::hypot(0.025, 0.03));
  EXPECT_NEAR(stddev(yaw), std::hypot(m.yaw_ratio * 0.2, m.n_yaw_rad), 0.04 * std::hypot(0.01, 0.01));

  // mcl3d has no N_* terms: no increment, no spread.
  auto b = defaults();
  b.baseline = "mcl3d";
  const auto lk = map::LikelihoodGrid::build(f.grid, 0.1, map::LikelihoodModel::Mcl3dSquaredTwice);
  Localizer base(f.grid, lk, b, RandomStream(1));
  base.setParticles(std::vector<Pose4>(100, Pose4{5, 4, 1, 0}));
  base.predict(0, 0, 0, 0);
  for (std::size_t i = 0; i < 100; ++i) EXPECT_EQ(base.particle(i).x, 5.0);
}

TEST(Localizer, UgvModeHasATinyZDispersionAndNoAltimeter) {
  const auto& f = fixture();
  auto p = defaults();
  p.ugv = true;
  Localizer loc(f.grid, f.likelihood, p, RandomStream(12));
  const std::size_t n = 20000;
  loc.setParticles(std::vector<Pose4>(n, Pose4{5, 4, 0.5, 0}));
  loc.predict(1.0, 0.0, 0.1, 0.0);
  std::vector<double> z;
  for (std::size_t i = 0; i < n; ++i) z.push_back(loc.particle(i).z);
  EXPECT_NEAR(std::accumulate(z.begin(), z.end(), 0.0) / n, 0.6, 1e-4);
  EXPECT_NEAR(stddev(z), p.ugv_n_z_m, 0.05 * p.ugv_n_z_m);
  loc.resample(0, 3.0);  // an altimeter reading is ignored on the ground robot
  EXPECT_NEAR(loc.estimate().pose.z, 0.6, 1e-3);
}

TEST(Localizer, TheTruePoseScoresHighAndAParticleInsideAWallLow) {
  const auto& f = fixture();
  Localizer loc(f.grid, f.likelihood, defaults(), RandomStream(2));
  const auto cloud = test::scanFrom(f.grid, 2.0, 3.0, 1.5, 0.3);
  const auto scan = prepareScan(cloud, 0, 0, defaults());
  loc.setParticles({{2.0, 3.0, 1.5, 0.3}, {3.2, 2.2, 1.5, 0.3}, {2.6, 3.0, 1.5, 0.3}, {2.0, 3.0, 1.5, 0.6}});
  const auto& s = loc.weigh(scan);
  EXPECT_GT(s[0], 0.7);
  EXPECT_EQ(s[1], 0.0) << "inside the pillar";
  EXPECT_LT(s[2], 0.7 * s[0]);
  EXPECT_LT(s[3], 0.7 * s[0]);
  EXPECT_NEAR(loc.score({2.0, 3.0, 1.5, 0.3}, scan), s[0], 1e-12);
}

// A robot's base_link on the floor lies in the floor's top cell: not "inside a wall" for it.
TEST(Localizer, ARobotOnTheFloorIsNotInsideIt) {
  const auto& f = fixture();
  auto cloud = test::scanFrom(f.grid, 2.0, 3.0, 0.65, 0.3);  // the sensor 0.7 m above base_link
  for (auto& q : cloud.points) q.z() += 0.7f;
  const Pose4 on_floor{2.0, 3.0, -0.05, 0.3};
  ASSERT_EQ(f.grid.atWorld(Eigen::Vector3d(2.0, 3.0, -0.05)), map::CellState::Occupied);
  auto p = defaults();
  p.ugv = true;
  Localizer ugv(f.grid, f.likelihood, p, RandomStream(2));
  ugv.setParticles({on_floor});
  EXPECT_GT(ugv.weigh(prepareScan(cloud, 0, 0, p))[0], 0.7);
  p.body_check_height_m = 0.0;  // the body at base_link: inside the floor
  Localizer inside(f.grid, f.likelihood, p, RandomStream(2));
  inside.setParticles({on_floor});
  EXPECT_EQ(inside.weigh(prepareScan(cloud, 0, 0, p))[0], 0.0);
}

TEST(Localizer, WeightingDoesNotDependOnTheThreadCount) {
  const auto& f = fixture();
  const auto cloud = test::scanFrom(f.grid, 2.0, 3.0, 1.5, 0.3);
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2, 0}) {
    auto p = defaults();
    p.threads = threads;
    Localizer loc(f.grid, f.likelihood, p, RandomStream(3));
    loc.initialize({2, 3, 1.5, 0.3}, {0.5, 0.5, 0.2, 0.2});
    results.push_back(loc.weigh(prepareScan(cloud, 0, 0, p)));
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

TEST(Localizer, LowVarianceResamplingKeepsTheDistribution) {
  const auto& f = fixture();
  Localizer loc(f.grid, f.likelihood, defaults(), RandomStream(4));
  const std::size_t n = 1000;
  std::vector<Pose4> particles(n);
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    particles[i] = {static_cast<double>(i), 0, 0, 0};
    w[i] = static_cast<double>(i % 7 + 1) * (i < 500 ? 1.0 : 3.0);
  }
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  loc.setParticles(particles);
  loc.setWeights(w);
  const std::size_t out = 5000;
  loc.resample(static_cast<int>(out));
  ASSERT_EQ(loc.size(), out);
  std::vector<int> copies(n, 0);
  for (std::size_t m = 0; m < out; ++m) ++copies[static_cast<std::size_t>(loc.particle(m).x)];
  // Systematic resampling: every particle gets floor or ceil of its expected count.
  for (std::size_t i = 0; i < n; ++i) {
    const double expected = out * w[i] / total;
    EXPECT_GE(copies[i], std::floor(expected) - 1e-9) << i;
    EXPECT_LE(copies[i], std::ceil(expected) + 1e-9) << i;
  }
  EXPECT_NEAR(loc.weight(0), 1.0 / out, 1e-15);
}

TEST(Localizer, YawMeanWrapsAroundPi) {
  const auto& f = fixture();
  Localizer loc(f.grid, f.likelihood, defaults(), RandomStream(5));
  loc.setParticles({{5, 4, 1, kPi - 0.02}, {5, 4, 1, -kPi + 0.02}, {5, 4, 1, kPi - 0.01}, {5, 4, 1, -kPi + 0.01}});
  const auto e = loc.estimate();
  EXPECT_NEAR(std::abs(e.pose.yaw), kPi, 1e-9);
  EXPECT_NEAR(e.yaw_spread_rad, std::sqrt((0.02 * 0.02 * 2 + 0.01 * 0.01 * 2) / 4), 1e-9);
}

// The altimeter measures the range to whatever is below: over the slab (top at 2 m) it reads
// 3 m for a UAV at 5 m... in this 4 m room: 1.5 m over the slab for a UAV at 3.5 m, 3.5 m over
// the floor. z must stay at 3.5 on both sides of the edge (x = 8).
TEST(Localizer, ZFollowsTheSurfaceUnderEachParticleAcrossASlabEdge) {
  const auto& f = fixture();
  auto p = defaults();
  p.altimeter_redraw_fraction = 1.0;  // the paper: every particle (the default redraws a fifth)
  Localizer loc(f.grid, f.likelihood, p, RandomStream(6));
  // A surface whose top cell alone is occupied lies somewhere in that cell: its middle is the
  // estimate, within half a cell of the truth (the room's faces are on cell boundaries).
  const double half_cell = 0.5 * f.grid.geometry().resolution;
  for (const auto& [x, altitude] : {std::pair{7.0, 3.5}, std::pair{9.0, 1.5}}) {
    loc.initialize({x, 2.5, 3.3, 0}, {0.2, 0.2, 0.3, 0.05});
    loc.resample(0, altitude);
    const auto e = loc.estimate();
    EXPECT_NEAR(e.pose.z, 3.5, half_cell + 0.02) << "x " << x;
    EXPECT_NEAR(std::sqrt(e.covariance(2, 2)), defaults().altimeter_sigma_m, 0.01);
  }
  // Particles straddling the edge: each one follows its own surface.
  loc.setParticles({{7.9, 2.5, 3.4, 0}, {8.1, 2.5, 3.4, 0}});
  loc.resample(0, 1.5);
  std::vector<double> z;
  for (std::size_t i = 0; i < loc.size(); ++i) z.push_back(loc.particle(i).z);
  std::sort(z.begin(), z.end());
  EXPECT_NEAR(z.front(), 1.5, 0.25);  // over the floor: 0 + 1.5
  EXPECT_NEAR(z.back(), 3.5, 0.25);   // over the slab: 2 + 1.5
  EXPECT_NEAR(*loc.surfaceBelow(9, 4, 3.0), 2.0, half_cell + 1e-9);
  EXPECT_NEAR(*loc.surfaceBelow(9, 4, 1.0), 0.0, half_cell + 1e-9);
}

double zAfterAnEdgeReading(double altimeter_step_m) {
  // A converged cloud 1.5 m over the floor; then one reading of 0.2 m, as over a window's sill
  // that the sensor passes and the map's floor under the particles does not have.
  const auto& f = fixture();
  auto p = defaults();
  p.altimeter_step_m = altimeter_step_m;
  Localizer loc(f.grid, f.likelihood, p, RandomStream(9));
  loc.initialize({2, 1.5, 1.5, 0}, {0.05, 0.05, 0.02, 0.01});
  for (int k = 0; k < 31; ++k) {
    const double x = k % 2 == 0 ? 2.0 : 2.5;  // past the update threshold at every step
    StepInput in;
    in.odom = makePose(x, 1.5, 1.5, 0, 0, 0);
    const auto cloud = test::scanFrom(f.grid, x, 1.5, 1.5, 0, 128);
    in.scan = &cloud;
    in.time_s = k;
    in.altitude_m = k == 30 ? 0.2 : 1.5;
    loc.step(in);
  }
  EXPECT_EQ(loc.health(), msgs::LocalizationHealth::Converged);
  return loc.estimate().pose.z;
}

TEST(Localizer, AnAltimeterReadingAcrossAnEdgeIsSkipped) {
  // The surface under the sensor jumps by 1.3 m between two readings: an edge part of the cloud
  // stands on the other side of. Skipped, the cloud keeps its height; used, a fifth of it is
  // redrawn 1.3 m low (a window passage's estimate sank 2 m this way and the UAV climbed into
  // the roof).
  const double skipped = zAfterAnEdgeReading(LocalizerParams{}.altimeter_step_m);
  const double used = zAfterAnEdgeReading(100.0);
  EXPECT_NEAR(skipped, 1.5, 0.1);
  EXPECT_LT(used, skipped - 0.15);
}

TEST(Localizer, GpsGateRejectsAJumpAndGatingOffFollowsIt) {
  const auto& f = fixture();
  for (bool gating : {true, false}) {
    auto p = defaults();
    p.gps.gating = gating;
    p.gps.alpha = 0.5;
    Localizer loc(f.grid, f.likelihood, p, RandomStream(7));
    loc.initialize({5, 3, 1.5, 0.1}, {0.05, 0.05, 0.02, 0.01});
    const auto scan = prepareScan(test::scanFrom(f.grid, 5, 3, 1.5, 0.1), 0, 0, p);
    loc.weigh(scan);
    bool rejected = true;
    EXPECT_TRUE(loc.combineWeights(Eigen::Vector2d(5.2, 3.1), 0.5, 0.0, &rejected));
    EXPECT_FALSE(rejected);
    loc.weigh(scan);
    const bool used = loc.combineWeights(Eigen::Vector2d(5.2, 3.1 + 15), 0.5, 1.0, &rejected);
    EXPECT_EQ(used, !gating);
    EXPECT_EQ(rejected, gating);
  }
}

// A run around the room with perfect odometry and a GPS that drifts 0.05 m per update: the gate
// (its innovation mean) refuses the drift, and without it the estimate is pulled along.
double finalErrorWithDrift(bool gating) {
  const auto& f = fixture();
  auto p = defaults();
  p.gps.gating = gating;
  p.gps.alpha = 0.5;
  p.gps.sigma_m = 0.3;
  p.max_scan_points = 600;
  Localizer loc(f.grid, f.likelihood, p, RandomStream(8));
  loc.initialize({2, 1.5, 1.5, 0}, {0.05, 0.05, 0.02, 0.01});
  double err = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = 0.1 * k;
    const double x = 2 + 3 * std::sin(t), y = 1.5 + 0.3 * k / 80.0, yaw = 0.2 * std::sin(t);
    StepInput in;
    in.odom = makePose(x, y, 1.5, 0, 0, yaw);
    const auto cloud = test::scanFrom(f.grid, x, y, 1.5, yaw, 128);
    in.scan = &cloud;
    in.time_s = k;
    in.altitude_m = 1.5;
    in.gps_xy = Eigen::Vector2d(x, y + 0.05 * k);
    loc.step(in);
    const auto e = loc.estimate();
    err = std::max(err, std::hypot(e.pose.x - x, e.pose.y - y));
  }
  return err;
}

TEST(Localizer, GpsGateHoldsAgainstASlowDriftThatPullsAnUngatedFilter) {
  const double gated = finalErrorWithDrift(true);
  const double ungated = finalErrorWithDrift(false);
  std::cout << "final error with the gate " << gated << " m, without " << ungated << " m\n";
  // The largest error along the run: the weak (linear, as in the paper) LIDAR weight leaves about
  // 0.2 m of lag on the fast legs, and the gate lets the drift pull until the mean innovation
  // clears what the GPS noise explains (0.55 m here); the drift reaches 4 m.
  EXPECT_LT(gated, 0.5);
  EXPECT_GT(ungated, 1.0);
}

TEST(Localizer, KidnappedRobotIsDetectedAsLostAndRecovers) {
  const auto& f = fixture();
  auto p = defaults();
  p.max_scan_points = 500;
  p.global_particles = 20000;
  Localizer loc(f.grid, f.likelihood, p, RandomStream(9));
  loc.initialize({2, 2, 1.5, 0.2}, {0.1, 0.1, 0.05, 0.05});
  auto run = [&](double x, double y, double yaw, double odom_x, int k) {
    StepInput in;
    in.odom = makePose(odom_x, 0, 1.5, 0, 0, 0.05 * k);
    const auto cloud = test::scanFrom(f.grid, x, y, 1.5, yaw + 0.05 * k, 128);
    in.scan = &cloud;
    in.altitude_m = 1.5;
    in.compass_yaw = yaw + 0.05 * k + 0.03;  // a distorted compass
    return loc.step(in);
  };
  // Odometry turns on the spot, 0.05 rad per step; the truth turns with it.
  for (int k = 0; k < 10; ++k) run(2, 2, 0.2, 0, k);
  ASSERT_EQ(loc.health(), msgs::LocalizationHealth::Converged);
  // Kidnapped: carried to (9.5, 6) without the odometry seeing it.
  bool relocalized = false;
  int lost_at = -1;
  for (int k = 10; k < 60; ++k) {
    const auto r = run(9.5, 6.0, 0.2, 0, k);
    if (r.relocalized && !relocalized) lost_at = k;
    relocalized |= r.relocalized;
  }
  EXPECT_TRUE(relocalized);
  EXPECT_LE(lost_at, 10 + p.lost_updates + 1);
  const auto e = loc.estimate();
  EXPECT_EQ(e.health, msgs::LocalizationHealth::Converged);
  EXPECT_NEAR(e.pose.x, 9.5, 0.15);
  EXPECT_NEAR(e.pose.y, 6.0, 0.15);
  EXPECT_NEAR(angleDifference(e.pose.yaw, 0.2 + 0.05 * 59), 0, 0.05);
}

TEST(Localizer, SingleScanConvergesFromAnOffsetGuess) {
  const auto& f = fixture();
  auto p = defaults();
  Localizer loc(f.grid, f.likelihood, p, RandomStream(10));
  const auto scan = prepareScan(test::scanFrom(f.grid, 5.5, 2.5, 1.2, -0.4), 0, 0, p);
  ScanLocalizationOptions o;
  o.init = {6.3, 3.1, 1.2, -0.1};
  const auto r = localizeScan(loc, scan, o);
  EXPECT_NEAR(r.pose.x, 5.5, 0.1);
  EXPECT_NEAR(r.pose.y, 2.5, 0.1);
  EXPECT_NEAR(r.pose.z, 1.2, 0.1);
  EXPECT_NEAR(r.pose.yaw, -0.4, 0.03);
  EXPECT_GT(r.score, 0.7);
}

TEST(Localizer, RefusesBadInput) {
  const auto& f = fixture();
  auto p = defaults();
  auto cloud = test::scanFrom(f.grid, 5, 3, 1.5, 0);
  cloud.header.frame_id = "map";
  EXPECT_THROW(prepareScan(cloud, 0, 0, p), Error);
  cloud.header.frame_id = "m210_1/base_link";
  EXPECT_NO_THROW(prepareScan(cloud, 0, 0, p));
  cloud.header.frame_id = "m210_1/lidar";
  EXPECT_THROW(prepareScan(cloud, 0, 0, p), Error);
  cloud.header.frame_id = "";
  cloud.points[3].x() = std::nanf("");
  EXPECT_THROW(prepareScan(cloud, 0, 0, p), Error);
  EXPECT_THROW(prepareScan(msgs::PointCloud{}, 0, 0, p), Error);

  Localizer loc(f.grid, f.likelihood, p, RandomStream(11));
  EXPECT_THROW(loc.initialize({std::nan(""), 0, 0, 0}, {1, 1, 1, 1}), Error);
  EXPECT_THROW(loc.estimate(), Error) << "not initialised";
  EXPECT_THROW(loc.initializeGlobal(Eigen::AlignedBox3d(Eigen::Vector3d(50, 50, 50), Eigen::Vector3d(51, 51, 51))), Error);

  map::VoxelGrid empty(f.grid.geometry(), map::CellState::Free);
  EXPECT_THROW(Localizer(empty, f.likelihood, p, RandomStream(1)), Error);
  auto q = p;
  q.sigma_m = 0.2;
  EXPECT_THROW(Localizer(f.grid, f.likelihood, q, RandomStream(1)), Error) << "grid of another sigma";
  q = p;
  q.baseline = "mcl3d";
  EXPECT_THROW(Localizer(f.grid, f.likelihood, q, RandomStream(1)), Error) << "mcl3d needs its own grid";
}

TEST(Localizer, AScanWithNothingInRangeOnlyPredicts) {
  // A LIDAR that sees nothing between min and max range (on the ground, or open sky): the file
  // tools refuse such a scan; the filter's step predicts, reports it, and goes on.
  const auto& f = fixture();
  auto p = defaults();
  Localizer loc(f.grid, f.likelihood, p, RandomStream(12));
  loc.initialize({2, 2, 1.5, 0.2}, {0.1, 0.1, 0.05, 0.05});
  msgs::PointCloud close;
  close.header.frame_id = "base_link";
  close.points.assign(50, Eigen::Vector3f(0.1f, 0.0f, 0.0f));  // inside min_range_m
  EXPECT_THROW(prepareScan(close, 0, 0, p), Error);
  StepInput in;
  in.odom = makePose(0, 0, 1.5, 0, 0, 0);
  in.scan = &close;
  StepReport r;
  EXPECT_NO_THROW(r = loc.step(in));
  EXPECT_TRUE(r.scan_empty);
  EXPECT_FALSE(r.updated);
  in.odom = makePose(0.5, 0, 1.5, 0, 0, 0);
  const msgs::PointCloud none{{{}, "base_link"}, {}};
  in.scan = &none;
  EXPECT_NO_THROW(r = loc.step(in));
  EXPECT_TRUE(r.scan_empty);
  EXPECT_NEAR(loc.estimate().pose.x, 2.5, 0.2);  // the odometry's 0.5 m, predicted
}

TEST(Localizer, ParametersLoadWithRanges) {
  const auto ok = readParams<LocalizerParams>(parseYamlText("particles: 500\ngps:\n  alpha: 0.3\n", "loc.yaml"), "loc.yaml");
  EXPECT_EQ(ok.particles, 500);
  EXPECT_EQ(ok.gps.alpha, 0.3);
  EXPECT_THROW(readParams<LocalizerParams>(parseYamlText("gps:\n  alpha: 1.5\n", "loc.yaml"), "loc.yaml"), ParamError);
  EXPECT_THROW(readParams<LocalizerParams>(parseYamlText("baseline: amcl\n", "loc.yaml"), "loc.yaml"), ParamError);
  EXPECT_THROW(readParams<LocalizerParams>(parseYamlText("partcles: 5\n", "loc.yaml"), "loc.yaml"), ParamError);
}

}  // namespace
}  // namespace brigade::localization
