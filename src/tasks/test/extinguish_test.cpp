// The extinguishing behaviours against a small geometric world: a fire point, a kinematic UAV or
// UGV, pinhole thermal cameras (320 x 240, 32 deg) and an extinguisher that spends water.
#include <gtest/gtest.h>

#include <cmath>

#include "brigade/core/angles.hpp"
#include "brigade/tasks/extinguish_behaviours.hpp"

namespace brigade::tasks {
namespace {

constexpr double kFocal = 160.0 / 0.28674538575880794;  // cx / tan(16 deg)

struct World : Platform, ThermalFireView, Extinguisher {
  bool uav = true;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0;
  Eigen::Vector3d fire_at = Eigen::Vector3d::Zero();
  msgs::VelocityCommand cmd;
  bool pump_on = false;
  double water = 1.0;  ///< litres
  std::vector<std::string> magnet_log;
  std::vector<Eigen::Vector3d> magnet_positions;
  double pan = 0, tilt = 0;
  msgs::PanTiltCommand pt;
  Time now;
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();  ///< a steady gust the autopilot lets through [m/s]
  std::optional<Eigen::Vector3d> wind;               ///< the station's mean wind, when it has one
  bool held = false;  ///< a guard's hold: the behaviour's commands are not flown

  // Platform
  bool isUav() const override { return uav; }
  PlatformState state() const override {
    PlatformState s;
    s.pose = makePose(position.x(), position.y(), position.z(), 0, 0, yaw);
    s.localized = true;
    s.airborne = uav;
    s.stamp = now;
    s.wind = wind;
    s.held = s.overridden = held;
    return s;
  }
  void sendVelocity(const msgs::VelocityCommand& c) override { cmd = c; }
  void sendFlightMode(msgs::FlightModeCommand::Action) override {}

  // ThermalFireView: project the fire through the named camera.
  LockOnZone zone{{160, 120}, {12, 10}};  ///< where this world's jet hits (the robot computes it)
  // The UGV's hose: thrown `lob` above the fire's direction, off by `hose_error` (pan, tilt) from
  // what the robot believes until a wet spot teaches it `correction`.
  Eigen::Vector2d lob{0.0, -0.3}, hose_error{0.07, 0.035}, correction{0, 0};
  Eigen::Vector2d fireJoints() const {
    const Eigen::Vector3d rel = fire_at - position;
    return {std::atan2(rel.y(), rel.x()), -std::atan2(rel.z(), rel.head<2>().norm())};
  }
  /// Whether the water lands in the opening with the unit where it is now.
  bool hoseOnTarget() const { return (Eigen::Vector2d(pan, tilt) + hose_error - (fireJoints() + lob)).cwiseAbs().maxCoeff() < 0.03; }
  std::optional<Eigen::Vector2d> aimJoints(const std::string&, const Eigen::Vector3d&) const override {
    return fireJoints() + lob + correction;
  }
  bool dry_kept = false;
  void rememberDryPlate(const std::string&, const Eigen::Vector3d&) override { dry_kept = true; }
  bool learnFromWetSpot(const std::string&, const Eigen::Vector3d&) override {
    if (!dry_kept || (correction + hose_error).norm() < 1e-9) return false;  // it hit: no wet spot
    correction = -hose_error;
    return true;
  }
  bool reachable = true;
  bool blind = false;  ///< the camera sees nothing (the fire is lost)
  std::optional<LockOnZone> lockOnZone(const std::string&, const Eigen::Vector3d&) const override {
    return reachable ? std::optional<LockOnZone>(zone) : std::nullopt;
  }
  std::optional<FireInImage> fire(const std::string& camera, const std::optional<Eigen::Vector3d>&) const override {
    if (blind) return std::nullopt;
    const Eigen::Matrix3d body = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d rel = body.transpose() * (fire_at - position);  // in body axes
    double depth = 0, right = 0, down = 0;
    if (camera == "front") {
      depth = rel.x(), right = -rel.y(), down = -rel.z();
    } else if (camera == "nadir") {
      depth = -rel.z(), right = -rel.y(), down = -rel.x();
    } else if (camera == "pan_tilt") {
      const Eigen::Matrix3d joint = (Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY())).toRotationMatrix();
      const Eigen::Vector3d c = joint.transpose() * rel;
      depth = c.x(), right = -c.y(), down = -c.z();
    } else {
      return std::nullopt;
    }
    if (depth <= 0.1) return std::nullopt;
    const Eigen::Vector2d px(160 + kFocal * right / depth, 120 + kFocal * down / depth);
    if (px.x() < 0 || px.x() >= 320 || px.y() < 0 || px.y() >= 240) return std::nullopt;
    return FireInImage{px, 40, now};
  }

  // Extinguisher
  void pump(bool on) override { pump_on = on; }
  void panTilt(const msgs::PanTiltCommand& c) override { pt = c; }
  void magnets(msgs::MagnetCommand::Group g, bool energized) override {
    if (!energized) {
      magnet_log.push_back(g == msgs::MagnetCommand::Group::Rolling ? "rolling" : "dropping");
      magnet_positions.push_back(position);
    }
  }
  std::optional<msgs::PanTiltState> panTiltState() const override {
    if (uav) return std::nullopt;
    msgs::PanTiltState s;
    s.pan = pan;
    s.tilt = tilt;
    return s;
  }
  double waterLitres() const override { return water; }

  void advance(double dt) {
    now += secondsToDuration(dt);
    Eigen::Vector3d v = cmd.linear;
    if (cmd.header.frame_id == "base_link") v = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * v;
    if (uav) position += ((held ? Eigen::Vector3d::Zero() : v) + drift) * dt;
    yaw += cmd.yaw_rate * dt;
    if (pt.mode == msgs::PanTiltCommand::Mode::Velocity) {
      pan += pt.pan * dt;
      tilt += pt.tilt * dt;
    } else {
      pan += std::clamp(pt.pan - pan, -1.0 * dt, 1.0 * dt);
      tilt += std::clamp(pt.tilt - tilt, -1.0 * dt, 1.0 * dt);
    }
    if (pump_on) water = std::max(0.0, water - 0.017 * dt);
  }
};

TaskStep run(ExtinguishBehaviour& b, World& w, const FireExtinguishGoal& goal, double seconds, FireExtinguishResult& r, const std::function<void()>& each = {}) {
  EXPECT_EQ(b.check(goal), "");
  b.start(goal, w.now);
  TaskStep s = TaskStep::Running;
  FireExtinguishFeedback f;
  for (int i = 0; i < static_cast<int>(seconds * 20) && s == TaskStep::Running; ++i) {
    w.advance(0.05);
    s = b.step(w.now, f, r);
    if (each) each();
  }
  return s;
}

TEST(Extinguish, FacadeWaterServoesInBodyYZAndPumps) {
  World w;
  w.fire_at = Eigen::Vector3d(2.5, 0.8, 3.4);  // on a wall at x = 2.5, up and to the left of the nose
  w.position = Eigen::Vector3d(0, 0, 3.0);
  UavServoParams p;
  p.eject_s = 20;
  UavWaterBehaviour b(w, w, w, p);
  FireExtinguishResult r;
  int pumping_outside_zone = 0;
  const TaskStep s = run(b, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 60, r, [&] {
    const auto f = w.fire("front", w.fire_at);
    if (w.pump_on && f && !w.zone.contains(f->pixel)) ++pumping_outside_zone;
  });
  EXPECT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_NEAR(r.water_used_l, 0.017 * 20, 0.02);
  EXPECT_EQ(pumping_outside_zone, 0);
  EXPECT_NEAR(w.position.y(), 0.8, 0.05);  // moved left and up until the fire sat in the zone
  EXPECT_NEAR(w.position.z(), 3.4, 0.05);
  EXPECT_FALSE(w.pump_on);
}

TEST(Extinguish, FacadeWaterConfirmsWithASquareWhenTheFireIsNotInView) {
  World w;
  w.fire_at = Eigen::Vector3d(2.5, 1.1, 3.0);  // outside the 32 deg view (0.72 m each side at 2.5 m) at first
  w.position = Eigen::Vector3d(0, 0, 3.0);
  ASSERT_FALSE(w.fire("front", w.fire_at));
  UavServoParams p;
  p.eject_s = 5;
  p.confirm_leg_s = 4;
  UavWaterBehaviour b(w, w, w, p);
  FireExtinguishResult r;
  EXPECT_EQ(run(b, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 80, r), TaskStep::Succeeded) << r.message;
  w.fire_at = Eigen::Vector3d(2.5, 30, 3.0);  // nowhere near: the square ends without it
  UavWaterBehaviour b2(w, w, w, p);
  FireExtinguishResult r2;
  EXPECT_EQ(run(b2, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 80, r2), TaskStep::Aborted);
  EXPECT_NE(r2.message.find("square"), std::string::npos);
}

TEST(Extinguish, IndoorWaterTurnsInPlace) {
  World w;
  w.fire_at = Eigen::Vector3d(3.0, 1.0, 2.0);
  w.position = Eigen::Vector3d(0, 0, 2.0);
  UavIndoorParams p;
  p.eject_s = 10;
  UavWaterBehaviour b(w, w, w, p);
  FireExtinguishResult r;
  EXPECT_EQ(run(b, w, {ExtinguishVariant::UavIndoorWater, w.fire_at}, 60, r), TaskStep::Succeeded) << r.message;
  EXPECT_NEAR(w.yaw, std::atan2(1.0, 3.0), 0.03);
  EXPECT_TRUE(w.position.isApprox(Eigen::Vector3d(0, 0, 2.0)));  // yaw only
}

TEST(Extinguish, BlanketUnrollsBehindAndDropsPastTheFire) {
  World w;
  w.fire_at = Eigen::Vector3d(1.0, -0.5, 0.0);
  w.position = Eigen::Vector3d(0, 0, 4.0);
  UavBlanketBehaviour b(w, w, w);
  FireExtinguishResult r;
  EXPECT_EQ(run(b, w, {ExtinguishVariant::UavBlanket, w.fire_at}, 120, r), TaskStep::Succeeded) << r.message;
  ASSERT_EQ(w.magnet_log, (std::vector<std::string>{"rolling", "dropping"}));
  EXPECT_NEAR(w.magnet_positions[0].z(), 2.0, 0.2);         // released at the release height
  // The fire leaves a 24 deg (vertical) nadir view 0.43 m ahead or behind at 2 m: the rolling
  // magnets let go behind the fire, the dropping ones past it.
  EXPECT_LT(w.magnet_positions[0].x(), w.fire_at.x() - 0.4);
  EXPECT_GT(w.magnet_positions[1].x(), w.fire_at.x() + 0.4);
  EXPECT_NEAR(w.magnet_positions[1].y(), w.fire_at.y(), 0.1);
  EXPECT_GT(w.position.z(), 4.5 - 1.5);  // climbed away
}

// A view that places its frames in the map (as the robot's perception does), with the image
// border cutting the blob and pulling its centroid inwards.
struct PlacingWorld : World {
  double clip_bias_m = 0.0;  ///< how far a clipped blob's centroid places the fire towards the UAV
  std::optional<FireInImage> fire(const std::string& camera, const std::optional<Eigen::Vector3d>& target) const override {
    auto f = World::fire(camera, target);
    if (f) {
      f->cut_left = f->pixel.x() < 160 - 90;
      f->cut_right = f->pixel.x() > 160 + 90;
      f->cut_top = f->pixel.y() < 120 - 90;
      f->cut_bottom = f->pixel.y() > 120 + 90;
    }
    return f;
  }
  std::optional<Eigen::Vector3d> fireSeenInMap(const std::string& camera, const Eigen::Vector3d& target) const override {
    const auto f = fire(camera, target);
    if (!f) return std::nullopt;
    if (!f->clipped()) return fire_at;
    // Nadir view, yaw 0: u runs along y, v along x; the bias is along the cut axes only.
    Eigen::Vector3d towards = position - fire_at;
    towards.z() = 0;
    towards = clip_bias_m * towards.normalized();
    if (!f->cut_left && !f->cut_right) towards.y() = 0;
    if (!f->cut_top && !f->cut_bottom) towards.x() = 0;
    return fire_at + towards;
  }
};

TEST(Extinguish, BlanketFollowsTheFireItSeesNotTheGoalsEstimateNorClippedBlobs) {
  // The goal's estimate is 0.8 m off, more than the nadir view's half-width at the release
  // height; blobs at the image border place the fire 0.4 m towards the UAV.
  PlacingWorld w;
  w.fire_at = Eigen::Vector3d(1.0, -0.5, 0.0);
  w.position = Eigen::Vector3d(0.8, -0.6, 3.5);
  w.clip_bias_m = 0.4;
  UavBlanketBehaviour b(w, w, w);
  FireExtinguishResult r;
  const Eigen::Vector3d estimate = w.fire_at + Eigen::Vector3d(-0.6, 0.5, 0.0);
  EXPECT_EQ(run(b, w, {ExtinguishVariant::UavBlanket, estimate}, 120, r), TaskStep::Succeeded) << r.message;
  ASSERT_EQ(w.magnet_log, (std::vector<std::string>{"rolling", "dropping"}));
  // Released over the fire it saw, drop_ahead_m short of it along the pass (body x = world x).
  const BlanketParams p;
  EXPECT_NEAR(w.magnet_positions[1].x(), w.fire_at.x() - p.drop_ahead_m, 0.1);
  EXPECT_NEAR(w.magnet_positions[1].y(), w.fire_at.y(), p.drop_tolerance_m);
  // A gripper 0.3 m aft: the sheet, not the body, is drop_ahead_m short of the fire at the drop.
  PlacingWorld aft;
  aft.fire_at = w.fire_at;
  aft.position = Eigen::Vector3d(0.8, -0.6, 3.5);
  aft.clip_bias_m = 0.4;
  BlanketParams mounted;
  mounted.gripper_offset = Eigen::Vector3d(-0.3, 0.0, -0.4);
  UavBlanketBehaviour b2(aft, aft, aft, mounted);
  EXPECT_EQ(run(b2, aft, {ExtinguishVariant::UavBlanket, estimate}, 120, r), TaskStep::Succeeded) << r.message;
  ASSERT_EQ(aft.magnet_log.size(), 2u);
  EXPECT_NEAR(aft.magnet_positions[1].x() + mounted.gripper_offset.x(), aft.fire_at.x() - p.drop_ahead_m, 0.1);
}

TEST(Extinguish, BlanketPassKeepsItsScheduleAgainstAGustStrongerThanThePassSpeed) {
  // 0.6 m/s against the pass (trial1 seed 6: an open-loop 0.5 m/s pass went backwards for 20 s
  // and dropped the sheet 1.7 m off) and 0.2 m/s across it.
  PlacingWorld w;
  w.fire_at = Eigen::Vector3d(1.0, -0.5, 0.0);
  w.position = Eigen::Vector3d(0.8, -0.6, 3.5);
  w.drift = Eigen::Vector3d(-0.6, 0.2, 0.0);
  UavBlanketBehaviour b(w, w, w);
  FireExtinguishResult r;
  EXPECT_EQ(run(b, w, {ExtinguishVariant::UavBlanket, w.fire_at}, 120, r), TaskStep::Succeeded) << r.message;
  ASSERT_EQ(w.magnet_log.size(), 2u);
  const BlanketParams p;
  EXPECT_NEAR(w.magnet_positions[1].x(), w.fire_at.x() - p.drop_ahead_m, 0.1);
  EXPECT_NEAR(w.magnet_positions[1].y(), w.fire_at.y(), p.drop_tolerance_m);
  EXPECT_EQ(r.message.find("dropped anyway"), std::string::npos) << r.message;
}

TEST(Extinguish, BlanketIsReleasedUpwindByTheDriftTheStationsWindPredicts) {
  // 2 m/s east, 1 m/s north: with wind_drift_s 0.2 the sheet leaves 0.4 m west and 0.2 m south
  // of where it would in still air; without the station's wind, where it would.
  auto drop_at = [](std::optional<Eigen::Vector3d> wind) {
    PlacingWorld w;
    w.fire_at = Eigen::Vector3d(1.0, -0.5, 0.0);
    w.position = Eigen::Vector3d(0.8, -0.6, 3.5);
    w.wind = wind;
    BlanketParams p;
    p.wind_drift_s = 0.2;
    UavBlanketBehaviour b(w, w, w, p);
    FireExtinguishResult r;
    EXPECT_EQ(run(b, w, {ExtinguishVariant::UavBlanket, w.fire_at}, 120, r), TaskStep::Succeeded) << r.message;
    EXPECT_EQ(w.magnet_positions.size(), 2u);
    return w.magnet_positions.size() == 2 ? w.magnet_positions[1] : Eigen::Vector3d::Zero();
  };
  const Eigen::Vector3d calm = drop_at(std::nullopt), windy = drop_at(Eigen::Vector3d(2.0, 1.0, 0.0));
  const BlanketParams p;
  EXPECT_NEAR(calm.x(), 1.0 - p.drop_ahead_m, 0.1);
  EXPECT_NEAR(windy.x() - calm.x(), -0.4, 0.1);
  EXPECT_NEAR(windy.y() - calm.y(), -0.2, p.drop_tolerance_m);
}

TEST(Extinguish, UgvSightsAimsCalibratesOnTheWetSpotAndPumpsItsAllotment) {
  World w;
  w.uav = false;
  w.water = 3.0;  // SIAR's tank: three fires' worth
  w.fire_at = Eigen::Vector3d(2.0, 0.8, 1.0);
  w.position = Eigen::Vector3d(0, 0, 0.9);
  UgvWaterParams p;
  UgvWaterBehaviour b(w, w, p);
  FireExtinguishResult r;
  double on_target_l = 0, pumped_off_aim = 0;
  const TaskStep s = run(b, w, {ExtinguishVariant::UgvWater, w.fire_at}, 150, r, [&] {
    if (!w.pump_on) return;
    if (w.hoseOnTarget()) on_target_l += 0.017 * 0.05;
    const auto aim = w.aimJoints("pan_tilt", w.fire_at);
    if ((Eigen::Vector2d(w.pan, w.tilt) - *aim).cwiseAbs().maxCoeff() > p.aim_tolerance_rad + 0.03) pumped_off_aim += 0.05;
  });
  EXPECT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_LE(r.water_used_l, p.max_water_l + 1e-9);  // 17 ml/s for 60 s would be 1.02 L
  EXPECT_GT(r.water_used_l, 0.97);
  EXPECT_EQ(b.wetSpotsFound(), 1);  // the first shot missed and taught the correction; the second hit
  EXPECT_GT(on_target_l, 0.9);
  EXPECT_NEAR(pumped_off_aim, 0.0, 0.11);
  EXPECT_FALSE(w.pump_on);
  // Without calibration shots the same hose misses the whole time.
  World blind = w;
  blind.water = 3.0;
  blind.correction = Eigen::Vector2d::Zero();
  blind.pan = blind.tilt = 0;
  UgvWaterParams no_cal = p;
  no_cal.calibration_shots = 0;
  UgvWaterBehaviour b2(blind, blind, no_cal);
  FireExtinguishResult r2;
  double missed_on_target = 0;
  EXPECT_EQ(run(b2, blind, {ExtinguishVariant::UgvWater, blind.fire_at}, 150, r2, [&] { missed_on_target += blind.pump_on && blind.hoseOnTarget(); }), TaskStep::Succeeded);
  EXPECT_EQ(missed_on_target, 0);
  World empty = w;
  empty.water = 0;
  UgvWaterBehaviour dry(empty, empty);
  EXPECT_NE(dry.check({ExtinguishVariant::UgvWater, w.fire_at}).find("empty"), std::string::npos);
}

// A facade view with a jet model: the jet goes straight along body x from the body's centre; the
// plate fills the image's height, so the blob is always cut at the top, and at the side too when
// the fire is off to it; a cut blob's centroid places the fire `clip_bias_m` inwards.
struct JetWorld : World {
  double clip_bias_m = 0.25;
  Eigen::Vector3d body(const Eigen::Vector3d& p) const {
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * (p - position);
  }
  std::optional<FireInImage> fire(const std::string& camera, const std::optional<Eigen::Vector3d>& target) const override {
    auto f = World::fire(camera, target);
    if (f) {
      f->cut_top = true;
      f->cut_left = f->pixel.x() < 60;
      f->cut_right = f->pixel.x() > 260;
    }
    return f;
  }
  std::optional<Eigen::Vector3d> fireSeenInMap(const std::string& camera, const Eigen::Vector3d& target) const override {
    const auto f = fire(camera, target);
    if (!f) return std::nullopt;
    Eigen::Vector3d seen = fire_at;  // yaw 0: body y is world y
    seen.z() -= clip_bias_m;         // cut at the top: placed lower
    if (f->cut_left) seen.y() -= clip_bias_m;
    if (f->cut_right) seen.y() += clip_bias_m;
    return seen;
  }
  std::optional<Eigen::Vector3d> jetMiss(const std::string&, const Eigen::Vector3d& target, const JetFlightConditions&) const override {
    const Eigen::Vector3d t = body(target);
    return Eigen::Vector3d(0, -t.y(), -t.z());
  }
  double trueMiss() const {
    const Eigen::Vector3d t = body(fire_at);
    return std::hypot(t.y(), t.z());
  }
};

TEST(Extinguish, FacadeAimCorrectsAGoalEstimateOffToTheSideThoughTheBlobIsAlwaysCut) {
  // The goal's estimate is 0.5 m to the left and 0.1 m low: aimed there, the fire sits at the
  // image's right border, cut, its centroid pulled inwards; the seen place still bounds the fire.
  JetWorld w;
  w.fire_at = Eigen::Vector3d(2.4, 0.0, 3.0);
  w.position = Eigen::Vector3d(0, 0.5, 2.9);
  UavServoParams p;
  p.eject_s = 20;
  UavWaterBehaviour b(w, w, w, p);
  FireExtinguishResult r;
  double pumped_on = 0, pumped_off = 0;
  const Eigen::Vector3d estimate = w.fire_at + Eigen::Vector3d(0, 0.5, -0.1);
  const TaskStep s = run(b, w, {ExtinguishVariant::UavFacadeWater, estimate}, 60, r, [&] {
    if (w.pump_on) (w.trueMiss() < p.pump_tolerance_m + 0.03 ? pumped_on : pumped_off) += 0.05;
  });
  EXPECT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_GT(pumped_on, 10.0);  // most of the 20 s, on the fire (the top cut leaves its height to the estimate)
  EXPECT_LT(pumped_off, 0.5);
}

TEST(Extinguish, FacadeJetIsModelledInTheStationsWindWithTheUavsOwnVelocity) {
  // The drops fly in the mean wind the station relays and leave with the UAV's velocity, which
  // the behaviour knows as its commands behind the autopilot's lag.
  struct Recording : JetWorld {
    mutable std::vector<JetFlightConditions> seen;
    std::optional<Eigen::Vector3d> jetMiss(const std::string& c, const Eigen::Vector3d& t, const JetFlightConditions& j) const override {
      seen.push_back(j);
      return JetWorld::jetMiss(c, t, j);
    }
  } w;
  w.fire_at = Eigen::Vector3d(2.4, 0.0, 3.0);
  w.position = Eigen::Vector3d(0, 0.5, 2.9);  // 0.5 m to the side: the servo moves across
  w.wind = Eigen::Vector3d(2.0, 1.0, 0.0);
  UavServoParams p;
  p.eject_s = 5;
  // This world flies the commands without the autopilot's lag, which the gust estimate would read
  // as a gust (control_test's GustEstimator.* checks the estimate): the station's wind only here.
  p.estimate_gust = false;
  UavWaterBehaviour b(w, w, w, p);
  FireExtinguishResult r;
  run(b, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 10, r, [] {});
  ASSERT_FALSE(w.seen.empty());
  double fastest = 0;
  for (const auto& c : w.seen) {
    ASSERT_TRUE(c.wind);
    EXPECT_EQ(*c.wind, *w.wind);
    fastest = std::max(fastest, std::abs(c.carrier_velocity_body.y()));
  }
  EXPECT_GT(fastest, 0.1);                       // moving across towards the fire
  EXPECT_LT(fastest, p.position_max_speed_m_s);  // never more than it commanded
}

TEST(Extinguish, FacadeServosDoNotWindUpWhileAGuardHoldsTheUav) {
  // Held for 10 s 0.25 m beside its aim point (the guard flies the hold, not these commands), the
  // attack's servos do not integrate the hold's offset: released, it asks for about the
  // proportional pull (4 1/s x 0.25 m), not the servos' 3 m/s limit a wound-up integral asks for.
  JetWorld w;
  w.fire_at = Eigen::Vector3d(2.5, 0.25, 3.0);
  w.position = Eigen::Vector3d(0, 0, 3.0);
  w.held = true;
  UavServoParams p;
  UavWaterBehaviour b(w, w, w, p);
  FireExtinguishResult r;
  int step = 0;
  double first_released = 0;
  run(b, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 11, r, [&] {
    if (++step == 200) w.held = false;
    if (step == 201) first_released = std::abs(w.cmd.linear.y());
  });
  EXPECT_GT(first_released, 0.3);
  EXPECT_LT(first_released, 2.0);
}

TEST(Extinguish, FacadeAttackClosesToItsAttackDistanceByAtMostHalfAMetre) {
  // Left 2.5 m off by the approach it attacks from 2.0 m; left 3.4 m off (facing the wall
  // obliquely, body x is not the wall's normal) it closes only to 2.9 m.
  for (const auto& [start, held] : {std::pair{2.5, 2.0}, std::pair{3.4, 2.9}}) {
    World w;
    w.fire_at = Eigen::Vector3d(start, 0.0, 3.0);
    w.position = Eigen::Vector3d(0, 0, 3.0);
    UavServoParams p;
    UavWaterBehaviour b(w, w, w, p);
    FireExtinguishResult r;
    run(b, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 8, r);
    EXPECT_NEAR(w.fire_at.x() - w.position.x(), held, 0.05) << "from " << start << " m";
  }
}

TEST(Extinguish, PumpStopsWhenTheFireLeavesTheZoneAndResumesWhenBack) {
  World w;
  w.fire_at = Eigen::Vector3d(2.5, 0.0, 3.0);
  w.position = Eigen::Vector3d(0, 0, 3.0);
  UavServoParams p;
  p.eject_s = 30;
  p.attack_distance_m = 2.5;  // where this world's UAV starts: a 0.6 m jump stays in its image
  UavWaterBehaviour b(w, w, w, p);
  FireExtinguishResult r;
  int step = 0, pumped_before = 0, pumped_while_out = 0, pumped_after = 0;
  const TaskStep s = run(b, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 60, r, [&] {
    ++step;
    if (step == 100) w.fire_at.y() += 0.6;  // the fire jumps out of the zone (a gust moves the UAV)
    const auto f = w.fire("front", w.fire_at);
    const bool in_zone = f && w.zone.contains(f->pixel);
    if (step < 100) pumped_before += w.pump_on;
    if (!in_zone && step > 100) pumped_while_out += w.pump_on;  // from the step that saw it out
    if (step > 200) pumped_after += w.pump_on;
  });
  EXPECT_EQ(s, TaskStep::Succeeded) << r.message;
  EXPECT_GT(pumped_before, 0);
  EXPECT_EQ(pumped_while_out, 0);
  EXPECT_GT(pumped_after, 0);  // the servo brought it back and pumping resumed
}

TEST(Extinguish, OutOfReachAndLostFiresAbortWithThePumpOff) {
  World w;
  w.fire_at = Eigen::Vector3d(2.5, 0.0, 3.0);
  w.position = Eigen::Vector3d(0, 0, 3.0);
  w.reachable = false;
  UavWaterBehaviour far(w, w, w, UavServoParams{});
  FireExtinguishResult r;
  EXPECT_EQ(run(far, w, {ExtinguishVariant::UavFacadeWater, w.fire_at}, 10, r), TaskStep::Aborted);
  EXPECT_NE(r.message.find("reach"), std::string::npos);
  EXPECT_FALSE(w.pump_on);
  // A blanket attack whose fire disappears while descending stops and keeps its blanket.
  World b;
  b.fire_at = Eigen::Vector3d(0.3, 0.0, 0.0);
  b.position = Eigen::Vector3d(0, 0, 5.0);
  BlanketParams slow;
  slow.max_speed_m_s = 0.6;  // still descending at step 60
  UavBlanketBehaviour blanket(b, b, b, slow);
  FireExtinguishResult rb;
  int step = 0;
  const TaskStep s = run(blanket, b, {ExtinguishVariant::UavBlanket, b.fire_at}, 60, rb, [&] {
    if (++step == 60) b.blind = true;
  });
  EXPECT_EQ(s, TaskStep::Aborted);
  EXPECT_NE(rb.message.find("left the image"), std::string::npos) << rb.message;
  EXPECT_TRUE(b.magnet_log.empty());
  EXPECT_TRUE(b.cmd.linear.isZero());
}

}  // namespace
}  // namespace brigade::tasks

namespace brigade::tasks {
namespace {

TEST(ExtinguishParams, ReadFromYamlWithRangesChecked) {
  const auto p = readParams<UavServoParams>(parseYamlText("lock_frames: 4\neject_s: 30\n", "facade.yaml"), "facade.yaml");
  EXPECT_EQ(p.lock_frames, 4);
  EXPECT_DOUBLE_EQ(p.eject_s, 30);
  EXPECT_THROW(readParams<UavServoParams>(parseYamlText("eject_s: -1\n", "bad.yaml"), "bad.yaml"), ParamError);
  EXPECT_THROW(readParams<BlanketParams>(parseYamlText("release_hieght_m: 2\n", "typo.yaml"), "typo.yaml"), ParamError);
  EXPECT_NE(defaultParamsYaml<UgvWaterParams>().find("eject_s: 60"), std::string::npos);
}

}  // namespace
}  // namespace brigade::tasks
