// FireDetection3D confirms a track by its covariance and observations, of the requested kind, or
// gives up when the time is up; FireExtinguish dispatches by variant and refuses unknown ones.
#include <gtest/gtest.h>

#include "brigade/tasks/fire_tasks.hpp"

namespace brigade::tasks {
namespace {

struct FakeTracks : FireTrackSource {
  std::vector<msgs::FireDetection> fires;
  bool active = false;
  std::vector<msgs::FireDetection> tracks() const override { return fires; }
  void setActive(bool on) override { active = on; }
};

msgs::FireDetection fire(msgs::FireKind kind, double std_m, std::uint32_t obs, Eigen::Vector3d at) {
  msgs::FireDetection f;
  f.kind = kind;
  f.covariance = Eigen::Matrix3d::Identity() * std_m * std_m;
  f.observations = obs;
  f.position = at;
  return f;
}

TEST(FireDetection3D, ConfirmsTheRightKindOrGivesUpInTime) {
  FakeTracks src;
  FireDetection3DTask task(src);
  FireDetection3DGoal goal;
  goal.duration_s = 10.0;
  goal.kind = msgs::FireKind::Facade;
  ASSERT_EQ(task.check(goal), "");
  Time now;
  task.start(goal, now);
  EXPECT_TRUE(src.active);
  FireDetection3DFeedback f;
  FireDetection3DResult r;
  src.fires = {fire(msgs::FireKind::Outdoor, 0.1, 50, {1, 1, 0}), fire(msgs::FireKind::Facade, 2.0, 50, {2, 0.6, 2.5})};
  EXPECT_EQ(task.step(now + secondsToDuration(1), f, r), TaskStep::Running);  // the facade track is too uncertain
  EXPECT_EQ(f.candidates, 1u);
  src.fires[1].covariance = Eigen::Matrix3d::Identity() * 0.04;
  EXPECT_EQ(task.step(now + secondsToDuration(2), f, r), TaskStep::Succeeded);
  EXPECT_TRUE(r.found);
  EXPECT_TRUE(r.fire.position.isApprox(Eigen::Vector3d(2, 0.6, 2.5)));
  EXPECT_FALSE(src.active);

  src.fires.clear();
  task.start(goal, now);
  FireDetection3DResult none;
  EXPECT_EQ(task.step(now + secondsToDuration(9.9), f, none), TaskStep::Running);
  EXPECT_EQ(task.step(now + secondsToDuration(10), f, none), TaskStep::Succeeded);
  EXPECT_FALSE(none.found);
  FireDetection3DGoal no_time;
  no_time.duration_s = 0.0;
  EXPECT_NE(task.check(no_time), "");
}

struct CountingBehaviour : ExtinguishBehaviour {
  int steps = 0;
  std::string refuse;
  std::string check(const FireExtinguishGoal&) override { return refuse; }
  void start(const FireExtinguishGoal&, Time) override { steps = 0; }
  TaskStep step(Time, FireExtinguishFeedback& f, FireExtinguishResult& r) override {
    f.water_used_l = r.water_used_l = 0.1 * ++steps;
    return steps < 3 ? TaskStep::Running : TaskStep::Succeeded;
  }
  void stop(FireExtinguishResult&) override {}
};

TEST(FireExtinguish, DispatchesByVariant) {
  FireExtinguishTask task;
  CountingBehaviour hose;
  task.add(ExtinguishVariant::UgvWater, hose);
  FireExtinguishGoal g{ExtinguishVariant::UavBlanket, {1, 2, 0}};
  EXPECT_NE(task.check(g).find("no uav_blanket behaviour"), std::string::npos);
  g.variant = ExtinguishVariant::UgvWater;
  hose.refuse = "tank empty";
  EXPECT_EQ(task.check(g), "tank empty");
  hose.refuse.clear();
  ASSERT_EQ(task.check(g), "");
  task.start(g, {});
  FireExtinguishFeedback f;
  FireExtinguishResult r;
  EXPECT_EQ(task.step({}, f, r), TaskStep::Running);
  EXPECT_EQ(task.step({}, f, r), TaskStep::Running);
  EXPECT_EQ(task.step({}, f, r), TaskStep::Succeeded);
  EXPECT_NEAR(r.water_used_l, 0.3, 1e-12);
}

}  // namespace
}  // namespace brigade::tasks
