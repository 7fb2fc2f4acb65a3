#include <cmath>

#include <gtest/gtest.h>

#include "brigade/control/pure_pursuit.hpp"
#include "brigade/control/uav_tracker.hpp"

namespace brigade::control {
namespace {

std::vector<Eigen::Vector3d> arc(double radius, double from, double to, int n) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= n; ++i) {
    const double a = from + (to - from) * i / n;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.0);
  }
  return p;
}

/// Drives a unicycle with the tracker's commands; returns the worst cross-track error after
/// `settle_m` of travel, and whether the goal was reached.
struct UgvRun {
  double worst_after_settling = 0;
  bool reached = false;
  double max_speed = 0, max_yaw_rate = 0;
};
UgvRun driveUgv(PurePursuit& pp, Pose3 pose, double settle_m, double seconds) {
  UgvRun r;
  const double dt = 0.05;
  double travelled = 0;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const auto out = pp.compute(pose, Time::fromSeconds(k * dt));
    if (out.status == TrackingStatus::GoalReached) {
      r.reached = true;
      break;
    }
    const double v = out.command.linear.x(), w = out.command.yaw_rate;
    r.max_speed = std::max(r.max_speed, std::abs(v));
    r.max_yaw_rate = std::max(r.max_yaw_rate, std::abs(w));
    const double yaw = yawOf(pose) + w * dt;
    pose = makePose(pose.translation().x() + v * dt * std::cos(yaw), pose.translation().y() + v * dt * std::sin(yaw), 0, 0, 0, yaw);
    travelled += v * dt;
    if (travelled > settle_m) r.worst_after_settling = std::max(r.worst_after_settling, out.cross_track_m);
  }
  return r;
}

TEST(PurePursuit, ConvergesOnAStraightPathAndStopsAtTheGoal) {
  PurePursuit pp;
  pp.setPath({{0, 0, 0}, {10, 0, 0}});
  const auto r = driveUgv(pp, makePose(0, 1.0, 0, 0, 0, 0.6), 4.0, 60);
  EXPECT_TRUE(r.reached);
  EXPECT_LT(r.worst_after_settling, 0.05);
  EXPECT_LE(r.max_speed, 0.7 + 1e-12);
  EXPECT_LE(r.max_yaw_rate, 1.0 + 1e-12);
}

TEST(PurePursuit, FollowsACurveAndTurnsInPlaceWhenFacingAway) {
  PurePursuit pp;
  pp.setPath(arc(3.0, 0.0, kPi, 60));
  // Starting on the arc but facing backwards: it turns in place first.
  const auto first = pp.compute(makePose(3, 0, 0, 0, 0, -kPi / 2), Time{});
  EXPECT_EQ(first.command.linear.x(), 0.0);
  EXPECT_NEAR(std::abs(first.command.yaw_rate), 1.0, 1e-12);  // at its limit, whichever way is shorter
  const auto r = driveUgv(pp, makePose(3, 0, 0, 0, 0, -kPi / 2), 1.5, 60);
  EXPECT_TRUE(r.reached);
  EXPECT_LT(r.worst_after_settling, 0.12);  // look-ahead pure pursuit cuts inside a 3 m arc a little
}

TEST(PurePursuit, NoPathMeansStop) {
  PurePursuit pp;
  const auto out = pp.compute(Pose3::Identity(), Time{});
  EXPECT_EQ(out.status, TrackingStatus::NoPath);
  EXPECT_EQ(out.command.linear.norm(), 0.0);
}

struct UavRun {
  bool reached = false;
  double worst_after_settling = 0, max_h = 0, max_v = 0, max_dv = 0;
  Pose3 final_pose = Pose3::Identity();
};
UavRun fly(UavTracker& t, Pose3 pose, double settle_s, double seconds) {
  UavRun r;
  const double dt = 0.02;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const auto out = t.compute(pose, dt, Time::fromSeconds(k * dt));
    if (out.status == TrackingStatus::GoalReached) {
      r.reached = true;
      break;
    }
    const Eigen::Vector3d v = out.command.linear;
    r.max_h = std::max({r.max_h, std::abs(v.x()), std::abs(v.y())});
    r.max_v = std::max(r.max_v, std::abs(v.z()));
    r.max_dv = std::max(r.max_dv, (v - last).cwiseAbs().maxCoeff() / dt);
    last = v;
    const double yaw = yawOf(pose) + out.command.yaw_rate * dt;
    const Eigen::Vector3d p = pose.translation() + v * dt;
    pose = makePose(p.x(), p.y(), p.z(), 0, 0, yaw);
    if (k * dt > settle_s) r.worst_after_settling = std::max(r.worst_after_settling, out.cross_track_m);
  }
  r.final_pose = pose;
  return r;
}

TEST(UavTracker, FollowsA3DPathWithinItsLimitsAndStops) {
  UavTracker t;
  t.setPath({{0, 0, 2}, {10, 0, 2}, {10, 8, 6}, {0, 8, 6}});
  const auto r = fly(t, makePose(0.5, -1.0, 1.5, 0, 0, 0), 6.0, 90);
  EXPECT_TRUE(r.reached);
  EXPECT_LE(r.max_h, 2.0 + 1e-9);
  EXPECT_LE(r.max_v, 1.0 + 1e-9);
  EXPECT_LE(r.max_dv, 3.0 + 1e-6);  // ramps up at 1.5 m/s^2, slows down and turns at up to 3
  EXPECT_LT(r.worst_after_settling, 0.6);  // the carrot cuts the two corners
  EXPECT_NEAR((r.final_pose.translation() - Eigen::Vector3d(0, 8, 6)).norm(), 0.0, 0.3 + 1e-9);
}

TEST(UavTracker, HoldsASlowSweepNextToAWallInACrossGust) {
  // Trial 1's west-facade sweep: 0.6 m/s along a path 2.8 m from the wall, a gust pushing towards
  // the wall at 0.6 m/s through the velocity loop (0.3 of a 2 m/s gust, 1.3 sigma) for the whole
  // sweep (calm for the stop), the autopilot's velocity lag 0.4 s. The M600 touches the wall 0.77 m from it, so the
  // drift must stay well under 2 m; the gust alone is half a metre of error at the cross-track
  // gain. (Scaling the whole command to the sweep speed left 0.6 m/s for everything: the gust won
  // and the UAV flew into tower_west.)
  UavTracker t;
  t.setPath({{0, 0, 7.5}, {20, 0, 7.5}}, 0.0, true);
  t.setSpeedLimit(0.6);
  const double dt = 0.02, tau = 0.4;
  const Eigen::Vector3d gust(0, 0.6, 0);  // towards the wall at y = 2.8
  Eigen::Vector3d p(0, 0, 7.5), v = Eigen::Vector3d::Zero();
  double worst = 0;
  bool reached = false;
  for (int k = 0; k < static_cast<int>(80 / dt) && !reached; ++k) {
    const auto out = t.compute(makePose(p.x(), p.y(), p.z(), 0, 0, 0), dt, Time::fromSeconds(k * dt));
    reached = out.status == TrackingStatus::GoalReached;
    v += (out.command.linear - v) * (1.0 - std::exp(-dt / tau));
    p += (v + (p.x() < 18 ? gust : Eigen::Vector3d::Zero())) * dt;  // calm for the stop (a steady push stays off by half a metre)
    worst = std::max(worst, std::abs(p.y()));
    if (out.status == TrackingStatus::Tracking) {
      EXPECT_LE(std::abs(out.command.linear.x()), 0.6 + 1e-9);  // the sweep speed holds
    }
  }
  EXPECT_TRUE(reached);
  EXPECT_LT(worst, 0.7);
  EXPECT_GT(2.8 - worst, 0.77 + 1.0);  // a metre to spare before contact
}

TEST(PurePursuit, TurnsAtTheCornerAfterADoorInsteadOfCuttingIt) {
  // Through a door (x = 0) and a 90-degree turn 0.5 m after it: the look-ahead point is pulled back
  // to the corner, so the robot does not swing inside the turn into the jamb.
  PurePursuit pp;
  pp.setPath({{-3, 0, 0}, {0.5, 0, 0}, {0.5, -4, 0}});
  Pose3 pose = makePose(-3, 0, 0, 0, 0, 0);
  double worst_inside = 0;  // how far it came towards the jamb's side (y < 0) before the corner (x < 0.5)
  for (int k = 0; k < 2000; ++k) {
    const auto out = pp.compute(pose, Time::fromSeconds(k * 0.02));
    if (out.status == TrackingStatus::GoalReached) break;
    const double yaw = yawOf(pose) + out.command.yaw_rate * 0.02;
    const double vx = out.command.linear.x();
    pose = makePose(pose.translation().x() + vx * 0.02 * std::cos(yaw), pose.translation().y() + vx * 0.02 * std::sin(yaw), 0, 0, 0, yaw);
    if (pose.translation().x() < 0.3) worst_inside = std::max(worst_inside, -pose.translation().y());
  }
  EXPECT_LT(worst_inside, 0.12);
  EXPECT_NEAR((pose.translation() - Eigen::Vector3d(0.5, -4, 0)).norm(), 0.0, 0.2 + 1e-9);
}

TEST(UavTracker, FacesTheRequestedHeadingAtTheGoal) {
  UavTrackerParams p;
  p.face_travel = false;
  UavTracker t(p);
  t.setPath({{0, 0, 3}, {5, 0, 3}}, kPi / 2);
  Pose3 pose = makePose(0, 0, 3, 0, 0, 0);
  double yaw = 0;
  for (int k = 0; k < 1000; ++k) {
    const auto out = t.compute(pose, 0.02, Time{});
    yaw += out.command.yaw_rate * 0.02;
    const Eigen::Vector3d q = pose.translation() + out.command.linear * 0.02;
    pose = makePose(q.x(), q.y(), q.z(), 0, 0, yaw);
  }
  EXPECT_NEAR(yaw, kPi / 2, 0.02);
}

}  // namespace
}  // namespace brigade::control
