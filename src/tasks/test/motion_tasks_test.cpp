// GoToGoal with the local planner and collision-free goals: an obstacle the prior map lacks on
// the straight global path is gone around on the rolling grid of the scans; a goal inside
// inflated space is moved to the nearest free point (and says so) instead of being flown into;
// the UAV tracker follows a path's corner instead of cutting it; a straight goal flies through a
// window the planner's inflation closes; a UGV turns in place to a goal's heading.
#include <functional>

#include <gtest/gtest.h>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/core/angles.hpp"
#include "brigade/map/nav_grid.hpp"
#include "brigade/tasks/motion_tasks.hpp"

namespace brigade::tasks {
namespace {

using std::chrono::milliseconds;

/// A UAV that moves exactly as commanded (map-frame velocity), airborne and localized.
struct FlyingRobot : Platform {
  PlatformState s;
  msgs::VelocityCommand last;
  FlyingRobot(const Eigen::Vector3d& at) {
    s.localized = s.airborne = true;
    s.pose.translation() = at;
  }
  bool isUav() const override { return true; }
  PlatformState state() const override { return s; }
  void sendVelocity(const msgs::VelocityCommand& c) override { last = c; }
  void sendFlightMode(msgs::FlightModeCommand::Action) override {}
  void advance(double dt, Time now) {
    s.pose.translation() += last.linear * dt;
    s.stamp = now;
  }
};

/// A 3D prior of 24 x 12 x 6 m at 0.2 m whose cells at x = 12 are a wall where `wall(y, z)` says so.
map::NavGrid airspaceWithWall(double inflation_m, const std::function<bool(int, int)>& wall) {
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(0, 0, 0);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(120, 60, 30);
  std::vector<std::uint8_t> occupied(g.cellCount(), 0);
  for (int z = 0; z < 30; ++z)
    for (int y = 0; y < 60; ++y)
      if (wall(y, z)) occupied[g.indexOf(Eigen::Vector3i(60, y, z))] = 1;
  return map::NavGrid(g, occupied, map::NavGridParams{.inflation_m = inflation_m, .unknown_is_obstacle = false});
}

/// An empty prior, or one with the wall at x = 12 (all heights) `wall_y` wide from y = 0.
map::NavGrid airspace(double inflation_m, double wall_y = 0.0) {
  return airspaceWithWall(inflation_m, [&](int y, int) { return y < static_cast<int>(wall_y / 0.2); });
}

/// LIDAR returns from the faces of a box, in the world frame (the sensor at the origin).
msgs::PointCloud boxFaces(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  msgs::PointCloud c;
  for (float x = lo.x(); x <= hi.x() + 1e-4f; x += 0.1f)
    for (float y = lo.y(); y <= hi.y() + 1e-4f; y += 0.1f)
      for (float z = lo.z(); z <= hi.z() + 1e-4f; z += 0.1f) c.points.emplace_back(x, y, z);
  return c;
}

/// Steps `task` (started at time zero) at 20 Hz with the robot flying its commands until it ends
/// or `steps` pass; `each` sees every position flown. Returns the last step's outcome.
TaskStep flyUntilDone(GoToGoalTask& task, FlyingRobot& robot, int steps, GoToGoalFeedback& f, GoToGoalResult& r,
                      const std::function<void(const Eigen::Vector3d&)>& each) {
  Time now;
  TaskStep s = TaskStep::Running;
  for (int i = 0; i < steps && s == TaskStep::Running; ++i) {
    now += milliseconds(50);
    robot.advance(0.05, now);
    s = task.step(now, f, r);
    each(robot.s.pose.translation());
  }
  return s;
}

TEST(GoToGoal, AUavReachesItsGoalAgainstAGustTheTrackersPullAloneCannotTakeOut) {
  // A steady 1.2 m/s push across the way (0.3 of a 4 m/s gust through the velocity loop): the
  // tracker's P pull back balances it a metre off its path, and it stalls a metre from the goal
  // (trial1 seed 4: an M600 beside its attack point); with the integral of the offset it arrives.
  const map::NavGrid prior = airspace(0.6);
  planning::GlobalPlanner planner(prior, {});
  auto run = [&](double integral_1_s, GoToGoalResult& r) {
    FlyingRobot robot({3, 6, 3});
    control::UavTrackerParams tracker;
    tracker.cross_track_integral_1_s = integral_1_s;
    GoToGoalTask task(robot, planner, tracker);
    GoToGoalGoal goal;
    goal.waypoint = Eigen::Vector3d(9, 6, 3);
    EXPECT_EQ(task.check(goal), "");
    task.start(goal, Time{});
    GoToGoalFeedback f;
    return flyUntilDone(task, robot, 1200, f, r, [&](const Eigen::Vector3d&) { robot.last.linear += Eigen::Vector3d(0, -1.2, 0); });
  };
  GoToGoalResult with, without;
  EXPECT_EQ(run(0.5, with), TaskStep::Succeeded) << with.message;
  EXPECT_EQ(run(0.0, without), TaskStep::Aborted);
  EXPECT_NE(without.message.find("no progress"), std::string::npos) << without.message;
}

TEST(GoToGoalLocal, GoesAroundAnObstacleThePriorMapLacks) {
  const map::NavGrid prior = airspace(0.6);  // nothing in the way on the prior map
  planning::GlobalPlanner planner(prior, {});
  comm::InProcessNetwork net{1};
  comm::Bus bus{net, "uav1"};
  LocalPlanningParams lp;
  lp.planner.inflation_m = 0.6;
  planning::LocalPlanner local(lp.planner, nullptr);
  comm::ComputeStage compute(bus, lp.compute, RandomStream(7));
  // A 1 x 3 x 6 m block (a parked vehicle, a new container) across the straight line y = 6.
  const Eigen::Vector3f lo(11.0f, 4.5f, 0.0f), hi(12.0f, 7.5f, 6.0f);
  const msgs::PointCloud cloud = boxFaces(lo, hi);
  FlyingRobot robot({3, 6, 3});
  GoToGoalTask task(robot, planner);
  task.useLocalPlanner(local, compute, lp);
  GoToGoalGoal goal;
  goal.waypoint = Eigen::Vector3d(21, 6, 3);
  ASSERT_EQ(task.check(goal), "");
  task.start(goal, net.now());
  TaskStep s = TaskStep::Running;
  GoToGoalFeedback f;
  GoToGoalResult r;
  double closest = 1e9;
  for (int i = 0; i < 1200 && s == TaskStep::Running; ++i) {
    if (i % 2 == 0) local.addCloud(cloud, Pose3::Identity());  // a sweep every 0.1 s
    net.runFor(milliseconds(50));
    robot.advance(0.05, net.now());
    s = task.step(net.now(), f, r);
    // Distance from the robot to the block.
    const Eigen::Vector3d q = robot.s.pose.translation();
    const Eigen::Vector3d in = q.cwiseMax(lo.cast<double>()).cwiseMin(hi.cast<double>());
    closest = std::min(closest, (q - in).norm());
  }
  EXPECT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_LT((robot.s.pose.translation() - goal.waypoint).norm(), 0.5);
  // The local grid's 0.6 m margin less a cell diagonal and the tracker's corner allowance.
  EXPECT_GT(closest, 0.3);
  EXPECT_GT(task.localStatistics().found, 10u);
  EXPECT_GT(task.localStatistics().blocked_global_paths, 0u);
}

TEST(GoToGoalLocal, WithoutTheLocalPlannerTheSameFlightHitsTheBlock) {
  // The control: the global path alone goes straight through the block the prior map lacks.
  const map::NavGrid prior = airspace(0.6);
  planning::GlobalPlanner planner(prior, {});
  FlyingRobot robot({3, 6, 3});
  GoToGoalTask task(robot, planner);
  GoToGoalGoal goal;
  goal.waypoint = Eigen::Vector3d(21, 6, 3);
  ASSERT_EQ(task.check(goal), "");
  task.start(goal, Time{});
  bool inside = false;
  GoToGoalFeedback f;
  GoToGoalResult r;
  flyUntilDone(task, robot, 1200, f, r,
               [&](const Eigen::Vector3d& q) { inside = inside || (q.x() > 11 && q.x() < 12 && q.y() > 4.5 && q.y() < 7.5); });
  EXPECT_TRUE(inside);
}

TEST(GoToGoalLocal, AGoalInsideInflatedSpaceMovesToTheNearestFreePoint) {
  // A wall at x = 12 (y from 0 to 10 m); the goal 0.5 m in front of it, inside the 1.0 m margin.
  const map::NavGrid prior = airspace(1.0, 10.0);
  planning::GlobalPlanner planner(prior, {});
  FlyingRobot robot({4, 5, 3});
  GoToGoalTask task(robot, planner);
  GoToGoalGoal goal;
  goal.waypoint = Eigen::Vector3d(11.5, 5, 3);
  ASSERT_EQ(task.check(goal), "");
  task.start(goal, Time{});
  GoToGoalFeedback f;
  GoToGoalResult r;
  double max_x = 0;
  const TaskStep s = flyUntilDone(task, robot, 1200, f, r, [&](const Eigen::Vector3d& q) { max_x = std::max(max_x, q.x()); });
  EXPECT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_TRUE(f.goal_moved);
  // The nearest free cell centre: the first beyond the margin from the wall cell's centre (12.1).
  EXPECT_NEAR(f.goal.x(), 12.1 - 1.2, 0.15);
  EXPECT_NEAR(f.goal.y(), 5.0, 0.2);
  EXPECT_LT(max_x, 12.1 - 1.0 + 0.1);  // it never flew into the margin
  EXPECT_NE(r.message.find("nearest free point"), std::string::npos);
  // A goal deep in a solid block with nothing free near enough is refused.
  MotionTaskParams tight;
  tight.goal_free_radius_m = 0.3;
  GoToGoalTask strict(robot, planner, {}, {}, tight);
  goal.waypoint = Eigen::Vector3d(11.6, 5, 3);
  EXPECT_NE(strict.check(goal).find("no free cell within"), std::string::npos);
}

TEST(GoToGoal, AHeadingIsPartOfTheGoal) {
  // The facade attack's square manoeuvre runs in body axes: GoToGoal with a yaw ends only when the
  // nose points that way (the hop to the attack point is too short for the tracker's turn), and it
  // holds the goal while turning.
  const map::NavGrid prior = airspace(0.6);
  planning::GlobalPlanner planner(prior, {});
  struct TurningRobot : FlyingRobot {
    using FlyingRobot::FlyingRobot;
    double yaw = 0;
    void turn(double dt) {
      yaw += last.yaw_rate * dt;
      s.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
  };
  TurningRobot robot({3, 6, 3});
  robot.yaw = 2.5;  // facing away from the wall
  robot.turn(0);
  GoToGoalTask task(robot, planner);
  GoToGoalGoal goal;
  goal.waypoint = Eigen::Vector3d(4, 6, 3);
  goal.yaw = 0.0;
  ASSERT_EQ(task.check(goal), "");
  task.start(goal, Time{});
  GoToGoalFeedback f;
  GoToGoalResult r;
  Time now;
  TaskStep s = TaskStep::Running;
  double farthest = 0;
  for (int i = 0; i < 400 && s == TaskStep::Running; ++i) {
    now += milliseconds(50);
    robot.advance(0.05, now);
    robot.turn(0.05);
    s = task.step(now, f, r);
    farthest = std::max(farthest, (robot.s.pose.translation() - goal.waypoint).norm());
  }
  ASSERT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_LT(std::abs(angleDifference(0.0, robot.yaw)), MotionTaskParams{}.yaw_tolerance_rad + 1e-9);
  EXPECT_LT((robot.s.pose.translation() - goal.waypoint).norm(), 0.35);
}

/// A wall at x = 12 across the whole airspace with a 2 x 2 m window (y 5..7, z 2..4).
map::NavGrid wallWithWindow(double inflation_m) {
  return airspaceWithWall(inflation_m, [](int y, int z) { return !(y >= 25 && y < 35 && z >= 10 && z < 20); });
}

/// The straight goal through wallWithWindow's window from (9, 6, 3), slowly.
GoToGoalGoal straightThroughWindow() {
  GoToGoalGoal g;
  g.waypoint = Eigen::Vector3d(15, 6, 3);
  g.straight_clearance_m = 0.8;
  g.max_speed_m_s = 0.5;
  return g;
}

TEST(GoToGoal, AStraightGoalFliesThroughAWindowThePlannerCannotUse) {
  // The field's 1.2 m inflation closes a 2 m window: no plan goes through. A straight goal flies
  // the line when it keeps its clearance, holding it against a steady push across it.
  const map::NavGrid prior = wallWithWindow(1.2);
  planning::GlobalPlanner planner(prior, {});
  FlyingRobot robot({9, 6, 3});
  GoToGoalTask task(robot, planner);
  GoToGoalGoal planned;
  planned.waypoint = Eigen::Vector3d(15, 6, 3);
  EXPECT_NE(task.check(planned), "");
  GoToGoalGoal straight = straightThroughWindow();
  straight.yaw = 0.0;
  straight.hold_yaw = true;
  ASSERT_EQ(task.check(straight), "");
  task.start(straight, Time{});
  GoToGoalFeedback f;
  GoToGoalResult r;
  Time now;
  TaskStep s = TaskStep::Running;
  double worst_across = 0;
  for (int i = 0; i < 800 && s == TaskStep::Running; ++i) {
    now += milliseconds(50);
    s = task.step(now, f, r);
    robot.last.linear += Eigen::Vector3d(0, 0.3, -0.2);  // a gust's push through the velocity loop
    robot.advance(0.05, now);
    const Eigen::Vector3d q = robot.s.pose.translation();
    if (std::abs(q.x() - 12) < 1.0) worst_across = std::max(worst_across, Eigen::Vector2d(q.y() - 6, q.z() - 3).norm());
  }
  ASSERT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_LT((robot.s.pose.translation() - straight.waypoint).norm(), 0.4);
  // A P pull of 1 1/s leaves 0.36 m here; the PI servo's integral takes the steady push out.
  EXPECT_LT(worst_across, 0.2);
  // A line that passes the window's frame is refused, with the place it comes too close.
  robot.s.pose.translation() = Eigen::Vector3d(9, 6, 3);
  GoToGoalGoal grazing = straight;
  grazing.waypoint = Eigen::Vector3d(15, 6, 4.0);  // crosses the wall 0.5 m under the lintel
  const std::string why = task.check(grazing);
  EXPECT_NE(why.find("less than its clearance 0.80 m"), std::string::npos) << why;
}

TEST(GoToGoal, AStraightGoalHeldInTheWindowBacksOutTheWayItCameAndGoesOnOnceReleased) {
  // The station holds the UAV half-way through (the guard lets a UAV in a window go on): it flies
  // back to the line's start, no faster than the goal's speed, and holds there; released, it
  // captures the line again and goes through.
  const map::NavGrid prior = wallWithWindow(1.2);
  planning::GlobalPlanner planner(prior, {});
  FlyingRobot robot({9, 6, 3});
  GoToGoalTask task(robot, planner);
  const GoToGoalGoal straight = straightThroughWindow();
  ASSERT_EQ(task.check(straight), "");
  task.start(straight, Time{});
  GoToGoalFeedback f;
  GoToGoalResult r;
  Time now;
  TaskStep s = TaskStep::Running;
  auto fly = [&](double seconds) {
    for (int i = 0; i < static_cast<int>(seconds * 20) && s == TaskStep::Running; ++i) {
      now += milliseconds(50);
      s = task.step(now, f, r);
      robot.advance(0.05, now);
    }
  };
  while (robot.s.pose.translation().x() < 12.0 && s == TaskStep::Running) fly(0.05);
  ASSERT_EQ(s, TaskStep::Running);
  robot.s.held = true;
  fly(1.0);
  EXPECT_LE(robot.last.linear.norm(), 0.5 + 1e-9);
  EXPECT_LT(robot.last.linear.x(), 0.0);  // on its way back
  fly(10.0);
  EXPECT_EQ(s, TaskStep::Running);
  EXPECT_LT((robot.s.pose.translation() - Eigen::Vector3d(9, 6, 3)).norm(), 0.15);
  robot.s.held = false;
  fly(40.0);
  ASSERT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_LT((robot.s.pose.translation() - straight.waypoint).norm(), 0.4);
}

TEST(GoToGoal, AUgvTurnsInPlaceToTheGoalsHeading) {
  // SIAR's camera and hose face the way it points: an inspection point's heading is part of it.
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(0, 0, 0);
  g.resolution = 0.1;
  g.size = Eigen::Vector3i(100, 100, 1);
  const map::NavGrid floor(g, std::vector<std::uint8_t>(g.cellCount(), 0), map::NavGridParams{.inflation_m = 0.3});
  planning::GlobalPlanner planner(floor, {});
  struct Ugv : Platform {
    PlatformState s;
    msgs::VelocityCommand last;
    double yaw = 0;
    Ugv() {
      s.localized = true;
      s.pose.translation() = Eigen::Vector3d(2, 5, 0.05);
    }
    bool isUav() const override { return false; }
    PlatformState state() const override { return s; }
    void sendVelocity(const msgs::VelocityCommand& c) override { last = c; }
    void sendFlightMode(msgs::FlightModeCommand::Action) override {}
    void advance(double dt) {
      yaw += last.yaw_rate * dt;
      s.pose.translation() += Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(last.linear.x(), 0, 0) * dt;
      s.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
  } robot;
  GoToGoalTask task(robot, planner);
  GoToGoalGoal goal;
  goal.waypoint = Eigen::Vector3d(6, 5, 0);
  goal.yaw = kPi;  // drives east, then faces west
  goal.tolerance_m = 0.3;
  ASSERT_EQ(task.check(goal), "");
  task.start(goal, Time{});
  GoToGoalFeedback f;
  GoToGoalResult r;
  Time now;
  TaskStep s = TaskStep::Running;
  for (int i = 0; i < 1000 && s == TaskStep::Running; ++i) {
    now += milliseconds(50);
    s = task.step(now, f, r);
    robot.advance(0.05);
  }
  ASSERT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_LT(std::abs(angleDifference(kPi, robot.yaw)), MotionTaskParams{}.yaw_tolerance_rad + 1e-9);
  EXPECT_LT((robot.s.pose.translation() - Eigen::Vector3d(6, 5, 0.05)).norm(), 0.4);
}

TEST(UavTracker, FollowsACornerInsteadOfCuttingIt) {
  // An L-shaped path: 8 m east, then 8 m north. The corner's inside is where an obstacle would be.
  control::UavTracker tracker;
  tracker.setPath({{0, 0, 3}, {8, 0, 3}, {8, 8, 3}});
  Pose3 pose = Pose3::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 3);
  Time now;
  double worst_cut = 0;  // how far inside the corner (x < 8 and y > 0 beyond the path) it went
  for (int i = 0; i < 600; ++i) {
    now += milliseconds(50);
    const auto out = tracker.compute(pose, 0.05, now);
    if (out.status == control::TrackingStatus::GoalReached) break;
    pose.translation() += out.command.linear * 0.05;
    const Eigen::Vector3d q = pose.translation();
    if (q.x() < 8 && q.y() > 0) worst_cut = std::max(worst_cut, std::min(8 - q.x(), q.y()));
  }
  EXPECT_NEAR((pose.translation() - Eigen::Vector3d(8, 8, 3)).norm(), 0.0, 0.35);
  EXPECT_LT(worst_cut, 0.2);  // max_chord_deviation_m plus the ramp's lag
}

}  // namespace
}  // namespace brigade::tasks
