#include "brigade/perception/fire_tracker.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "brigade/core/random.hpp"

namespace brigade::perception {
namespace {

double maxStd(const Eigen::Matrix3d& P) {
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues().maxCoeff());
}

// A measurement of `truth` from `camera`: the covariance measureBlob would give (range sigma
// along the ray, angle times range across it), and a draw from exactly that distribution.
FireMeasurement measure(const Eigen::Vector3d& truth, const Eigen::Vector3d& camera, double range_sigma,
                        CounterRng& rng, double peak = 150.0) {
  Viewpoint view;
  view.position_covariance = Eigen::Matrix3d::Identity() * 0.0025;
  const Eigen::Vector3d ray = truth - camera;
  FireMeasurement m;
  m.camera_position = camera;
  m.range_m = ray.norm();
  m.covariance = measurementCovariance(ray, ray.norm(), range_sigma, 0.005, view);
  const Eigen::Matrix3d L = m.covariance.llt().matrixL();
  m.position = truth + L * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  m.peak_celsius = peak;
  return m;
}

TEST(FireTracker, InformationFilterConvergesFromThreeViewpoints) {
  // Ranges from the prior map only (0.8 m along the ray): each viewpoint alone is poor along its
  // ray, three viewpoints 60 degrees apart triangulate the fire.
  const Eigen::Vector3d fire(10.0, 5.0, 3.0);
  const std::vector<Eigen::Vector3d> cameras = {{0.0, 5.0, 4.0}, {5.0, -3.7, 4.0}, {15.0, -3.7, 4.0}};
  FireTracker tracker;
  auto rng = RandomStream(7).child("tracker_test").at(0);
  std::int64_t t = 0;
  double previous_std = 1e9;
  for (const auto& cam : cameras) {
    for (int k = 0; k < 5; ++k) tracker.update({measure(fire, cam, 0.8, rng)}, Time::fromNanoseconds(t += 100'000'000));
    ASSERT_EQ(tracker.tracks().size(), 1u);
    // The filter's own covariance (the reported one has a 0.05 m floor).
    const double s = maxStd(tracker.tracks()[0].information.inverse());
    EXPECT_LT(s, previous_std);  // every new viewpoint shrinks the largest axis
    previous_std = s;
  }
  const auto& tr = tracker.tracks()[0];
  EXPECT_TRUE(tr.confirmed);
  EXPECT_EQ(tr.observations, 15u);
  EXPECT_LT(previous_std, 0.15);
  const Eigen::Vector3d e = tr.position() - fire;
  EXPECT_LT(e.norm(), 0.3);
  EXPECT_LT(e.dot(tr.information * e), 16.27);  // chi-square 3 dof, 99.9 %
  const auto det = tracker.detections("m600_1");
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].robot, "m600_1");
  EXPECT_EQ(det[0].header.frame_id, "map");
  EXPECT_EQ(det[0].observations, 15u);
  EXPECT_GT(det[0].confidence, 0.7);
  EXPECT_LE(det[0].confidence, 1.0);
}

TEST(FireTracker, TriangulatesWithoutAnyRange) {
  // No LIDAR point, no map, no ground: each measurement is a point 10 m along the ray with 10 m
  // of range uncertainty. Rays from three places 18-25 m away fix the fire.
  const Eigen::Vector3d fire(20.0, 0.0, 2.0);
  const std::vector<Eigen::Vector3d> cameras = {{0.0, 0.0, 3.0}, {5.0, -12.0, 3.0}, {5.0, 12.0, 3.0}};
  FireTracker tracker;
  auto rng = RandomStream(23).at(0);
  std::int64_t t = 0;
  for (const auto& cam : cameras) {
    for (int k = 0; k < 6; ++k) {
      Viewpoint view;
      view.position_covariance = Eigen::Matrix3d::Identity() * 0.0025;
      const Eigen::Vector3d dir = (fire - cam).normalized();
      FireMeasurement m;
      m.camera_position = cam;
      m.range_m = 10.0;
      m.covariance = measurementCovariance(dir, 10.0, 10.0, 0.005, view);
      // Noise across the ray only (the range is not measured at all).
      const Eigen::Vector3d across = dir.cross(Eigen::Vector3d::UnitZ()).normalized();
      m.position = cam + 10.0 * dir + 0.07 * (rng.normal() * across + rng.normal() * dir.cross(across));
      m.peak_celsius = 120;
      tracker.update({m}, Time::fromNanoseconds(t += 100'000'000));
    }
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_LT((tracker.tracks()[0].position() - fire).norm(), 1.0);
}

TEST(FireTracker, TwoNearbyFiresStayApart) {
  // Two fires 0.8 m apart on a facade, both in every frame, LIDAR ranges (0.1 m).
  const Eigen::Vector3d a(10.0, 0.0, 3.0), b(10.0, 0.8, 3.0);
  FireTracker tracker;
  auto rng = RandomStream(3).at(0);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d cam(2.0, -3.0 + 0.3 * k, 3.5);
    // The order in the frame alternates: association must not depend on it.
    std::vector<FireMeasurement> frame = {measure(a, cam, 0.1, rng), measure(b, cam, 0.1, rng)};
    if (k % 2) std::swap(frame[0], frame[1]);
    tracker.update(frame, Time::fromNanoseconds(k * std::int64_t{100000000}));
  }
  ASSERT_EQ(tracker.tracks().size(), 2u);
  const auto det = tracker.detections("m210");
  ASSERT_EQ(det.size(), 2u);
  const bool first_is_a = (det[0].position - a).norm() < (det[0].position - b).norm();
  EXPECT_LT((det[0].position - (first_is_a ? a : b)).norm(), 0.15);
  EXPECT_LT((det[1].position - (first_is_a ? b : a)).norm(), 0.15);
  EXPECT_EQ(det[0].observations, 20u);
  EXPECT_EQ(det[1].observations, 20u);
}

// The annex of the default arena, as the prior map has it: its south wall (y 0.6..0.8, up to
// 3 m) with a window (x -3.8..-2.6, z 1.0..2.2), and the north wall the indoor fire is on.
map::VoxelGrid annexWalls(bool window) {
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(-8, -14, 0);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(50, 130, 30);
  map::VoxelGrid grid(g, map::CellState::Free);
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Eigen::Vector3d c = g.centerOf({x, y, z});
        const bool south = c.y() > 0.6 && c.y() < 0.8 && c.z() < 3.0;
        const bool opening = window && c.x() > -3.8 && c.x() < -2.6 && c.z() > 1.0 && c.z() < 2.2;
        if ((south && !opening) || (c.y() > 10.5 && c.y() < 10.7 && c.z() < 3.0)) grid.set({x, y, z}, map::CellState::Occupied);
      }
  return grid;
}

TEST(FireTracker, ABlobRangedOnAWindowFrameInFrontOfAKnownFireIsThatFire) {
  // Default seed 8: a UAV climbing 12 m south of the annex saw its indoor fire (22 m off) through
  // the south window; when the blob's centroid came to the jamb, the LIDAR and the map ranged the
  // frame, and a second "fire" on the outside wall was confirmed and offered to the M600.
  const Eigen::Vector3d fire(-3.0, 10.4, 1.0);
  for (const bool window : {true, false}) {
    const map::VoxelGrid walls = annexWalls(window);
    FireTracker tracker({}, &walls);
    auto rng = RandomStream(31).at(0);
    std::int64_t t = 0;
    auto ranged = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& cam) {
      FireMeasurement m = measure(p, cam, 0.1, rng);
      m.source = RangeSource::Lidar;
      m.area_m2 = 0.3;
      return m;
    };
    // The fire first (through the window or, without one, as if it were seen elsewhere).
    for (int k = 0; k < 12; ++k) {
      const Eigen::Vector3d cam(-4.2, -11.9, 1.0 + 0.1 * k);
      tracker.update({ranged(fire, cam)}, Time::fromNanoseconds(t += 100'000'000));
    }
    ASSERT_EQ(tracker.tracks().size(), 1u);
    ASSERT_TRUE(tracker.tracks()[0].confirmed);
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector3d cam(-4.2 + 0.02 * k, -11.9, 2.2 + 0.05 * k);
      // Where the ray to the fire crosses the wall's face at y = 0.6.
      const Eigen::Vector3d on_frame = cam + (fire - cam) * ((0.6 - cam.y()) / (fire.y() - cam.y()));
      tracker.update({ranged(on_frame, cam)}, Time::fromNanoseconds(t += 100'000'000));
    }
    if (window) {
      ASSERT_EQ(tracker.tracks().size(), 1u);
      EXPECT_EQ(tracker.tracks()[0].observations, 42u);  // the frame's sightings are the fire's
      EXPECT_LT((tracker.tracks()[0].position() - fire).norm(), 0.3);  // and its range is not fused
    } else {
      // A solid wall hides the far fire: what shows on it is not the fire's (it starts tracks of
      // its own).
      EXPECT_EQ(tracker.tracks()[0].observations, 12u);
      EXPECT_GE(tracker.tracks().size(), 2u);
      continue;
    }
    // A blob as near but off the fire's bearing (2 m to its side at 12 m) is a fire of its own.
    for (int k = 0; k < 12; ++k) {
      const Eigen::Vector3d cam(-2.7 + 0.05 * k, -11.9, 5.2);
      tracker.update({ranged(Eigen::Vector3d(-1.0, 0.6, 2.0), cam)}, Time::fromNanoseconds(t += 100'000'000));
    }
    ASSERT_EQ(tracker.tracks().size(), 2u);
    EXPECT_TRUE(tracker.tracks()[1].confirmed);
  }
}

TEST(FireTracker, TransientsAndViewpointBoundGlintsDoNotConfirm) {
  FireTracker tracker;
  auto rng = RandomStream(11).at(0);
  const Eigen::Vector3d fire(8.0, 2.0, 0.0);
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d cam(0.0, 0.4 * k, 6.0);
    std::vector<FireMeasurement> frame = {measure(fire, cam, 0.1, rng)};
    // A glint on a window: always seen 10 m ahead of the moving camera, so it slides along the
    // facade with the viewpoint (0.4 m a frame), never at one place.
    frame.push_back(measure(Eigen::Vector3d(10.0, 0.4 * k - 3.0, 4.0), cam, 0.1, rng));
    // A transient (a reflection, a passing exhaust puff): two frames only.
    if (k == 3 || k == 4) frame.push_back(measure(Eigen::Vector3d(5.0, -4.0, 0.5), cam, 0.1, rng));
    tracker.update(frame, Time::fromNanoseconds(k * std::int64_t{100000000}));
  }
  const auto det = tracker.detections("m600");
  ASSERT_EQ(det.size(), 1u);
  EXPECT_LT((det[0].position - fire).norm(), 0.15);
  // Later frames without the transient: its tentative track is dropped.
  for (int k = 12; k < 40; ++k) {
    tracker.update({measure(fire, Eigen::Vector3d(0.0, 2.0, 6.0), 0.1, rng)}, Time::fromNanoseconds(k * std::int64_t{100000000}));
  }
  for (const auto& t : tracker.tracks()) EXPECT_TRUE(t.confirmed) << "track " << t.id << " at " << t.position().transpose();
}

TEST(FireTracker, SlowlySlidingHotSpotDoesNotConfirm) {
  // Exhaust on a vehicle driving at 1.2 m/s (0.12 m a frame) stays inside the gate of its own
  // track, but its measurements do not agree with one point: the residual test keeps it out.
  FireTracker tracker;
  auto rng = RandomStream(13).at(0);
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d cam(0.0, 0.3 * k, 6.0);
    tracker.update({measure(Eigen::Vector3d(10.0, 0.12 * k, 4.0), cam, 0.1, rng)},
                   Time::fromNanoseconds(k * std::int64_t{100000000}));
  }
  EXPECT_TRUE(tracker.detections("m600").empty());
  double max_obs = 0;
  for (const auto& t : tracker.tracks()) max_obs = std::max<double>(max_obs, t.observations);
  EXPECT_GE(max_obs, 2) << "the glint should have associated with its own track at least once";
}

TEST(FireTracker, EarlyMeasurementsFromFarOffDoNotKeepAFireUnconfirmedForGood) {
  // grand seed 4: seen first from the south during the approach, its range from the map 0.8 m
  // long; seconds later the sweep passes 2.6 m west of it. Judged over the whole track, the few
  // early measurements failed the still-fire tests for good (the long lever arm in time makes
  // their offset a velocity); over the last consistency_window_s, the fire confirms once they
  // are older than that.
  const Eigen::Vector3d fire(-10.4, 8.0, 2.0);
  auto run = [&](double window_s) {
    FireTrackerParams params;
    params.consistency_window_s = window_s;
    FireTracker tracker(params);
    auto rng = RandomStream(23).at(0);
    std::int64_t t = 0;
    for (int k = 0; k < 6; ++k) {
      // The offset grows as the camera closes in (its range bias shrinking with the distance).
      auto m = measure(fire, Eigen::Vector3d(-13.0, 1.0 + 0.1 * k, 3.0), 1.0, rng);
      m.position.y() += 0.4 + 0.1 * k;
      tracker.update({m}, Time::fromNanoseconds(t += 100'000'000));
    }
    t += 12'000'000'000;
    for (int k = 0; k < 40; ++k)
      tracker.update({measure(fire, Eigen::Vector3d(-13.0, 7.0 + 0.05 * k, 2.6), 0.1, rng)}, Time::fromNanoseconds(t += 100'000'000));
    EXPECT_EQ(tracker.tracks().size(), 1u);
    return tracker.tracks().empty() ? false : tracker.tracks()[0].confirmed;
  };
  EXPECT_FALSE(run(1e9));
  EXPECT_TRUE(run(5.0));
}

TEST(FireTracker, HotSpotDrivingPastForLongDoesNotConfirm) {
  // The service vehicle's exhaust at 0.5 m/s, watched for 12 s: the window judges 5 s of it,
  // 2.5 m of drift.
  FireTracker tracker;
  auto rng = RandomStream(29).at(0);
  for (int k = 0; k < 120; ++k) {
    const Eigen::Vector3d cam(0.0, 0.05 * k, 6.0);
    tracker.update({measure(Eigen::Vector3d(10.0, 0.05 * k, 0.4), cam, 0.1, rng)}, Time::fromNanoseconds(k * std::int64_t{100000000}));
  }
  EXPECT_TRUE(tracker.detections("m210_1").empty());
}

TEST(FireTracker, ConfirmationNeedsABaselineUnlessTurnedOff) {
  // From one place a glint looks like a fire: the tracker waits for the camera to move.
  auto rng = RandomStream(17).at(0);
  FireTracker moving_needed;
  FireTrackerParams still;
  still.min_baseline_m = 0;
  FireTracker stationary(still);
  for (int k = 0; k < 12; ++k) {
    const auto m = measure({6, 1, 0.5}, {0, 0, 1}, 0.1, rng);
    moving_needed.update({m}, Time::fromSeconds(0.1 * k));
    stationary.update({m}, Time::fromSeconds(0.1 * k));
    // Not before min_track_seconds (1 s) of measurements, however many frames.
    if (k < 10) {
      EXPECT_TRUE(stationary.detections("siar").empty()) << k;
    }
  }
  EXPECT_TRUE(moving_needed.detections("siar").empty());
  ASSERT_EQ(stationary.detections("siar").size(), 1u);
  EXPECT_EQ(stationary.tracks()[0].observations, 12u);
}

TEST(FireTracker, SmallHotSpotsWithARangeAreNotFires) {
  FireTrackerParams p;
  p.min_baseline_m = 0;
  p.min_track_seconds = 0;
  p.confirm_frames = 1;
  FireTracker tracker(p);
  auto rng = RandomStream(19).at(0);
  auto exhaust = measure({6, 1, 0.5}, {0, 0, 1}, 0.1, rng);
  exhaust.source = RangeSource::Lidar;
  exhaust.area_m2 = 0.01;  // a 10 cm pipe
  tracker.update({exhaust}, Time{});
  EXPECT_TRUE(tracker.tracks().empty());
  exhaust.area_m2 = 0.3;  // a plate
  tracker.update({exhaust}, Time{});
  EXPECT_EQ(tracker.detections("m210").size(), 1u);
}

TEST(FireTracker, CovarianceHasAFloor) {
  // 200 LIDAR-grade fixes from one hover: the raw information would claim millimetres.
  FireTracker tracker;
  auto rng = RandomStream(29).at(0);
  for (int k = 0; k < 200; ++k) tracker.update({measure({6, 1, 0.5}, {0, 0, 1}, 0.05, rng)}, Time::fromSeconds(0.1 * k));
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tracker.tracks()[0].covariance()).eigenvalues();
  EXPECT_NEAR(ev.minCoeff(), 0.05 * 0.05, 1e-9);
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tracker.tracks()[0].information.inverse()).eigenvalues().minCoeff(), 1e-4);
}

TEST(FireTracker, CovarianceFloorIsTheSmallestSharedErrorOfItsMeasurements) {
  // Every frame from one viewpoint shares the pose's yaw error (FireMeasurement::shared_sigma_m,
  // 0.56 m from 28 m): 200 of them are no better than one, which keeps them from confirming a
  // detection (its limit is 0.3 m) until seen from nearer.
  FireTracker tracker;
  auto rng = RandomStream(31).at(0);
  auto fix = [&](const Eigen::Vector3d& camera, double shared) {
    auto m = measure({28, 1, 0.5}, camera, 0.05, rng);
    m.source = RangeSource::Lidar;
    m.area_m2 = 0.36;
    m.shared_sigma_m = shared;
    return m;
  };
  for (int k = 0; k < 200; ++k) tracker.update({fix({0, 0, 4}, 0.56)}, Time::fromSeconds(0.1 * k));
  ASSERT_EQ(tracker.tracks().size(), 1u);
  auto smallest = [&] { return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tracker.tracks()[0].covariance()).eigenvalues().minCoeff()); };
  EXPECT_NEAR(smallest(), 0.56, 1e-6);
  tracker.update({fix({25.2, 0.5, 1.5}, 0.06)}, Time::fromSeconds(20.1));  // once from 3 m
  EXPECT_NEAR(smallest(), 0.06, 1e-6);
}

TEST(FireTracker, ChiSquareQuantile) {
  EXPECT_NEAR(FireTracker::chi2Quantile99(3), 11.34, 0.1);
  EXPECT_NEAR(FireTracker::chi2Quantile99(12), 26.22, 0.1);
  EXPECT_NEAR(FireTracker::chi2Quantile99(30), 50.89, 0.1);
}

TEST(FireTracker, ColdBlobsAreIgnoredAndOutOfViewTracksDoNotAge) {
  FireTrackerParams p;
  p.min_temperature_celsius = 90;
  p.drop_after_misses = 3;
  FireTracker tracker(p);
  auto rng = RandomStream(5).at(0);
  tracker.update({measure({5, 0, 0}, {0, 0, 2}, 0.1, rng, 80.0)}, Time{});
  EXPECT_TRUE(tracker.tracks().empty());
  tracker.update({measure({5, 0, 0}, {0, 0, 2}, 0.1, rng)}, Time{});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  for (int k = 0; k < 10; ++k) tracker.update({}, Time{}, [](const Eigen::Vector3d&) { return false; });
  EXPECT_EQ(tracker.tracks().size(), 1u);  // never in view: not a miss
  for (int k = 0; k < 3; ++k) tracker.update({}, Time{});
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(FireTracker, KindFromThePositionAgainstTheMap) {
  // Ground at z in [-0.2, 0), a closed room (walls and a roof) from x 0 to 6, and a facade
  // wall at y in [10, 10.2) up to 8 m.
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(-10, -10, -0.2);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(100, 120, 50);
  map::VoxelGrid grid(g, map::CellState::Free);
  auto occupy = [&](Eigen::Vector3d lo, Eigen::Vector3d hi) {
    for (int z = 0; z < g.size.z(); ++z)
      for (int y = 0; y < g.size.y(); ++y)
        for (int x = 0; x < g.size.x(); ++x) {
          const Eigen::Vector3d c = g.centerOf({x, y, z});
          if ((c.array() >= lo.array()).all() && (c.array() < hi.array()).all()) grid.set({x, y, z}, map::CellState::Occupied);
        }
  };
  occupy({-10, -10, -0.2}, {10, 14, 0});   // ground
  occupy({0, 0, 0}, {0.2, 6, 3});          // room walls
  occupy({5.8, 0, 0}, {6, 6, 3});
  occupy({0, 0, 0}, {6, 0.2, 3});
  occupy({0, 5.8, 0}, {6, 6, 3});
  occupy({0, 0, 3}, {6, 6, 3.2});          // roof
  occupy({-10, 10, 0}, {10, 10.2, 8});     // facade
  FireTracker tracker({}, &grid);
  EXPECT_EQ(tracker.kindAt({3, 3, 0.1}, {2, 2, 1.5}), msgs::FireKind::Indoor);
  EXPECT_EQ(tracker.kindAt({-5, 9.9, 4.0}, {-5, 5, 4}), msgs::FireKind::Facade);
  EXPECT_EQ(tracker.kindAt({-5, -5, 0.05}, {-5, -10, 5}), msgs::FireKind::Outdoor);
  // Placed in the ground's cells and seen at a shallow angle (from 11 m off, 2.5 m up), two cells
  // towards the camera are still in the ground, where every ray hits at once: not a room.
  EXPECT_EQ(tracker.kindAt({-5, -5, -0.15}, {6, -7, 2.5}), msgs::FireKind::Outdoor);
  EXPECT_EQ(tracker.kindAt({-5, 0, 5}, {-5, -5, 5}), msgs::FireKind::Unknown);
  FireTracker no_map;
  EXPECT_EQ(no_map.kindAt({-5, -5, 0.05}, {0, 0, 5}), msgs::FireKind::Outdoor);
}

}  // namespace
}  // namespace brigade::perception
