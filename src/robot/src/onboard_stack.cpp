#include "brigade/robot/onboard_stack.hpp"

#include <cmath>

#include <fmt/format.h>

#include "brigade/tasks/extinguish_behaviours.hpp"
#include "brigade/tasks/task_server.hpp"

namespace brigade::robot {

namespace {
/// The map with every cell's state taken from `cells` higher up: where the body would be with
/// the base in that cell (the top layers take the top cell's state).
map::VoxelGrid lowered(const map::VoxelGrid& prior, int cells) {
  if (cells <= 0) return prior;
  map::VoxelGrid out(prior.geometry());
  const auto& g = prior.geometry();
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) out.set({x, y, z}, prior.at({x, y, std::min(z + cells, g.size.z() - 1)}));
  return out;
}
}  // namespace

map::NavGrid navigationGrid(const OnboardConfig& config, const map::VoxelGrid& prior) {
  const auto& n = config.navigation;
  const int shift = config.kind == "uav" ? static_cast<int>(std::lround(n.body_centre_m / prior.geometry().resolution)) : 0;
  const map::VoxelGrid body = lowered(prior, shift);
  map::VoxelGrid grid = n.resolution_m > prior.geometry().resolution * 1.01 ? map::resampleVoxelGrid(body, n.resolution_m) : body;
  if (config.kind == "ugv") grid = map::sliceBetween(grid, n.floor_slice_m[0], n.floor_slice_m[1]);
  return map::navGridFromVoxels(grid, map::NavGridParams{.inflation_m = n.inflation_m, .unknown_is_obstacle = false});
}

/// The atomic tasks and their servers (one action each under <robot>/task/).
struct OnboardStack::Tasks {
  tasks::TakeOffTask take_off;
  tasks::LandTask land;
  tasks::GoToGoalTask go_to;
  tasks::FollowPathTask follow;
  tasks::FireDetection3DTask detect;
  std::vector<std::unique_ptr<tasks::ExtinguishBehaviour>> behaviours;
  tasks::FireExtinguishTask extinguish;
  tasks::TaskServer<tasks::TakeOffGoal, tasks::TakeOffFeedback, tasks::TakeOffResult> s_take_off;
  tasks::TaskServer<tasks::LandGoal, tasks::LandFeedback, tasks::LandResult> s_land;
  tasks::TaskServer<tasks::GoToGoalGoal, tasks::GoToGoalFeedback, tasks::GoToGoalResult> s_go_to;
  tasks::TaskServer<tasks::FollowPathGoal, tasks::FollowPathFeedback, tasks::FollowPathResult> s_follow;
  tasks::TaskServer<tasks::FireDetection3DGoal, tasks::FireDetection3DFeedback, tasks::FireDetection3DResult> s_detect;
  tasks::TaskServer<tasks::FireExtinguishGoal, tasks::FireExtinguishFeedback, tasks::FireExtinguishResult> s_extinguish;
  // GoToGoal's local planner: fed with every LIDAR sweep (UAVs: the OS1's clouds; the UGV: its
  // planar scans), each re-plan charged through its own ComputeStage.
  planning::LocalPlanner local;
  comm::ComputeStage local_compute;
  std::vector<comm::Subscription> local_feeds;

  static planning::LocalPlannerParams localParams(const OnboardConfig& c) {
    planning::LocalPlannerParams p = c.navigation.local_planner.planner;
    p.planar = c.kind == "ugv";
    if (!p.planar) p.body_centre_m = c.navigation.body_centre_m;
    return p;
  }

  Tasks(comm::Bus& bus, const std::string& robot, const OnboardConfig& c, BusPlatform& platform, BusExtinguisher& ext,
        FirePerceptionNode& perception, planning::GlobalPlanner& planner, const map::VoxelGrid* prior, const RandomStream& local_stream)
      : take_off(platform, c.navigation.motion),
        land(platform, c.navigation.motion),
        go_to(platform, planner, c.navigation.uav_tracker, c.navigation.ugv_tracker, c.navigation.motion),
        follow(go_to),
        detect(perception),
        s_take_off(bus, tasks::taskAction(robot, "take_off"), take_off, 10.0),
        s_land(bus, tasks::taskAction(robot, "land"), land, 10.0),
        s_go_to(bus, tasks::taskAction(robot, "go_to_goal"), go_to, 10.0),
        s_follow(bus, tasks::taskAction(robot, "follow_path"), follow, 10.0),
        s_detect(bus, tasks::taskAction(robot, "fire_detection_3d"), detect, 5.0),
        s_extinguish(bus, tasks::taskAction(robot, "fire_extinguish"), extinguish, 10.0),
        local(localParams(c), prior),
        local_compute(bus, c.navigation.local_planner.compute, local_stream) {
    if (c.navigation.local_planner.enabled) {
      go_to.useLocalPlanner(local, local_compute, c.navigation.local_planner);
      // The sensor's pose: the robot's latest localized pose and the mounting (a sweep is 0.1 s).
      if (c.kind == "ugv") {
        Pose3 mount = Pose3::Identity();
        mount.translation() = c.navigation.local_planner.scan_offset_m;
        local_feeds.push_back(bus.subscribe<msgs::LaserScan>(robot + "/scan", [this, &platform, mount](const msgs::LaserScan& m) {
          if (platform.state().localized) local.addScan(m, platform.state().pose * mount);
        }));
      } else {
        const Pose3 mount = c.lidar.pose();
        local_feeds.push_back(bus.subscribe<msgs::PointCloud>(robot + "/lidar/points", [this, &platform, mount](const msgs::PointCloud& m) {
          if (platform.state().localized) local.addCloud(m, platform.state().pose * mount);
        }));
      }
    }
    // The behaviours this platform has the hardware for.
    if (c.kind == "ugv") {
      behaviours.push_back(std::make_unique<tasks::UgvWaterBehaviour>(perception, ext));
      extinguish.add(tasks::ExtinguishVariant::UgvWater, *behaviours.back());
    } else {
      behaviours.push_back(std::make_unique<tasks::UavWaterBehaviour>(platform, perception, ext, c.facade_attack));
      extinguish.add(tasks::ExtinguishVariant::UavFacadeWater, *behaviours.back());
      behaviours.push_back(std::make_unique<tasks::UavWaterBehaviour>(platform, perception, ext, tasks::UavIndoorParams{}));
      extinguish.add(tasks::ExtinguishVariant::UavIndoorWater, *behaviours.back());
      behaviours.push_back(std::make_unique<tasks::UavBlanketBehaviour>(platform, perception, ext, c.fire.blanket));
      extinguish.add(tasks::ExtinguishVariant::UavBlanket, *behaviours.back());
    }
    auto observe = [&bus, robot](auto& server, const char* task) {
      server.setObserver([&bus, robot, task](msgs::TaskEvent::Kind kind, const std::string& message) {
        msgs::TaskEvent e;
        e.header = {bus.now(), robot + "/base_link"};
        e.robot = robot;
        e.task = task;
        e.kind = kind;
        e.message = message;
        bus.publish(robot + "/task_events", std::move(e));
      });
    };
    observe(s_take_off, "take_off");
    observe(s_land, "land");
    observe(s_go_to, "go_to_goal");
    observe(s_follow, "follow_path");
    observe(s_detect, "fire_detection_3d");
    observe(s_extinguish, "fire_extinguish");
  }
};

OnboardStack::OnboardStack(comm::Bus& bus, const TeamConfig& team, const TeamRobot& me, OnboardConfig config, const PriorMapView& map,
                           const RandomStream& stream, std::filesystem::path log_dir)
    : bus_(&bus), name_(me.name), config_(std::move(config)), alive_(std::make_shared<bool>(true)) {
  if (!map.grid || !map.likelihood || !map.navigation) throw Error(fmt::format("{}: the onboard stack needs the prior map, its likelihood and navigation grids", name_));
  if (team.datum.size() != 3) throw FileError(team.file, "datum: required");
  const bool uav = config_.kind == "uav";
  const Pose3 start = me.startPose();
  if (config_.odometry_source == "loam")
    odometry_ = std::make_unique<OdometryNode>(bus, name_, config_, start, stream.child("odometry_compute"));
  localization_ = std::make_unique<LocalizationNode>(bus, name_, config_, *map.grid, *map.likelihood, map.calibration,
                                                     GeoPoint{team.datum[0], team.datum[1], team.datum[2]}, start,
                                                     stream.child("mcl"), stream.child("mcl_compute"));
  platform_ = std::make_unique<BusPlatform>(bus, name_, uav);
  if (uav) {
    guard_ = std::make_unique<SeparationGuard>(bus, name_, me.sector, me.altitude_band, map.navigation);
    // The station holds the later of two UAVs and brakes the earlier: so do the guards without it.
    std::vector<std::string> earlier, later;
    bool after_me = false;
    for (const TeamRobot* r : team.launchSequence()) {
      if (r->name == me.name) after_me = true;
      else (after_me ? later : earlier).push_back(r->name);  // a UGV never reports itself airborne
    }
    guard_->watchPeers(earlier, later);
    platform_->setGuard(guard_.get());
  }
  extinguisher_ = std::make_unique<BusExtinguisher>(bus, name_);
  perception_ = std::make_unique<FirePerceptionNode>(bus, name_, config_, map.grid, stream.child("perception_compute"));
  planning::GlobalPlannerParams planner = config_.navigation.planner;
  planner.search.cost_radius_m = std::max(planner.search.cost_radius_m, config_.navigation.inflation_m);
  planner_ = std::make_unique<planning::GlobalPlanner>(*map.navigation, planner);
  tasks_ = std::make_unique<Tasks>(bus, name_, config_, *platform_, *extinguisher_, *perception_, *planner_, map.grid, stream.child("local_planner_compute"));
  executor_ = std::make_unique<tasks::MissionExecutor>(bus, name_, tasks::MissionExecutorParams{10.0, std::move(log_dir)});
  executor_->clients().setReadinessCheck([this] { return ready(); });
  responder_ = std::make_unique<FireOfferResponder>(bus, name_, uav, me.mission.empty() ? std::filesystem::path() : team.missionPath(me), *planner_, [this, sector = me.sector] {
    ResponderSituation s;
    const auto p = platform_->state();
    s.position = p.pose.translation();
    s.airborne = p.airborne;
    s.ready = ready();
    s.mission_running = executor_->running();
    s.retasked = executor_->suspended() > 0;
    if (const auto& payload = extinguisher_->payload()) s.water_l = payload->water_litres, s.blankets = payload->blankets_held;
    if (!sector.empty()) s.sector = std::make_pair(Eigen::Vector2d(sector.min[0], sector.min[1]), Eigen::Vector2d(sector.max[0], sector.max[1]));
    return s;
  });

  subscriptions_.push_back(bus.subscribe<msgs::PointCloud>(name_ + "/lidar/points", [this](const msgs::PointCloud& m) { last_lidar_ = m.header.stamp; }));
  subscriptions_.push_back(bus.subscribe<msgs::Imu>(name_ + "/imu", [this](const msgs::Imu& m) { last_imu_ = m.header.stamp; }));
  subscriptions_.push_back(bus.subscribe<msgs::Odometry>(name_ + "/odom", [this](const msgs::Odometry& m) { last_odom_ = m.header.stamp; }));
  bus.callAfter(std::chrono::milliseconds(500), [this, alive = alive_] {
    if (*alive) report();
  });
}

OnboardStack::~OnboardStack() { *alive_ = false; }

std::string OnboardStack::notReadyBecause() const {
  const Time now = bus_->now();
  auto stale = [&](const std::optional<Time>& t, double max_age) { return !t || (now - *t).count() * 1e-9 > max_age; };
  if (stale(last_lidar_, readiness_.lidar_max_age_s)) return "no LIDAR scan";
  if (stale(last_imu_, readiness_.imu_max_age_s)) return "no IMU";
  if (stale(last_odom_, readiness_.odometry_max_age_s)) return "no odometry";
  if (platform_->health() != msgs::LocalizationHealth::Converged) return "localization not converged";
  if (platform_->isUav() && !platform_->hasFlightStatus()) return "no flight status from the autopilot";
  return {};
}

void OnboardStack::report() {
  const auto s = platform_->state();
  msgs::RobotState st;
  st.header = {bus_->now(), "map"};
  st.robot = name_;
  st.kind = config_.platform == "m600" ? msgs::RobotKind::M600 : config_.platform == "siar" ? msgs::RobotKind::Siar : msgs::RobotKind::M210;
  st.pose = s.pose;
  st.velocity = s.velocity.value_or(Eigen::Vector3d::Zero());
  st.airborne = s.airborne;
  st.held = s.held;
  if (const auto& p = extinguisher_->payload()) {
    st.water_litres = p->water_litres;
    st.has_blanket = p->blankets_held > 0;
  }
  if (const bt::Tree* tree = executor_->tree()) {
    st.mission = tree->subtrees().empty() ? std::string() : tree->subtrees().front().tree_id;
    for (const auto& n : tree->nodes())
      if (n->status() == bt::NodeStatus::Running && n->children().empty()) st.active_task = n->name();
  }
  st.not_ready_because = notReadyBecause();
  st.ready = st.not_ready_because.empty();
  bus_->publish(name_ + "/state", std::move(st));
  for (const auto& f : perception_->tracks())
    if (tasks_->detect.confirmed(f)) bus_->publish(name_ + "/fires", responder_->flagged(f));
  // 5 Hz: at 2 Hz the station judged separations from positions up to 0.5 s old, 2 m at the
  // 4 m/s two UAVs close at (default seed 19).
  bus_->callAfter(std::chrono::milliseconds(200), [this, alive = alive_] {
    if (*alive) report();
  });
}

}  // namespace brigade::robot
