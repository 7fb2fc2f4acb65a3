#pragma once
// One robot's whole onboard stack, wired from its own configuration as on the real robot: LIDAR
// odometry (the LOAM node, unless the onboard file selects the simulator's stand-in), MCL on the
// prior map, the Platform and Extinguisher adapters with the separation guard, fire perception,
// the global planner and trackers inside the motion tasks, the fire tasks and the four
// extinguishing behaviours as task servers, and the mission-execution service with its BT. Every
// computation is charged through a ComputeStage by the node that does it.
//
// The robot reports <robot>/state (RobotState, with its readiness: sensors alive and
// localization converged, which gates the mission's start), <robot>/fires (its confirmed fires)
// and <robot>/task_events (each task's start and end: the run's timeline).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "brigade/comm/bus.hpp"
#include "brigade/core/geodesy.hpp"
#include "brigade/core/random.hpp"
#include "brigade/map/likelihood_grid.hpp"
#include "brigade/map/nav_grid.hpp"
#include "brigade/map/prior_map_calibration.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/robot/bus_extinguisher.hpp"
#include "brigade/robot/bus_platform.hpp"
#include "brigade/robot/fire_offer_responder.hpp"
#include "brigade/robot/fire_perception_node.hpp"
#include "brigade/robot/localization_node.hpp"
#include "brigade/robot/odometry_node.hpp"
#include "brigade/robot/onboard_config.hpp"
#include "brigade/robot/separation_guard.hpp"
#include "brigade/robot/team_config.hpp"
#include "brigade/tasks/fire_tasks.hpp"
#include "brigade/tasks/mission_executor.hpp"
#include "brigade/tasks/motion_tasks.hpp"

namespace brigade::robot {

/// The prior map as the robot loaded it (from `brigade map build`), shared read-only by robots.
struct PriorMapView {
  const map::VoxelGrid* grid = nullptr;
  const map::LikelihoodGrid* likelihood = nullptr;  ///< at the robot's sigma
  const map::NavGrid* navigation = nullptr;         ///< navigationGrid() for the robot's kind
  map::PriorMapCalibration calibration;
};

/// The planning grid of a robot: the prior map resampled, 3D for a UAV, the floor slice for a UGV.
map::NavGrid navigationGrid(const OnboardConfig& config, const map::VoxelGrid& prior);

struct ReadinessParams {
  double lidar_max_age_s = 1.0;
  double imu_max_age_s = 0.5;
  double odometry_max_age_s = 1.0;
};

class OnboardStack {
 public:
  /// `map`'s pointers must outlive the stack. `log_dir` receives <robot>.btlog (empty: none).
  OnboardStack(comm::Bus& bus, const TeamConfig& team, const TeamRobot& me, OnboardConfig config, const PriorMapView& map,
               const RandomStream& stream, std::filesystem::path log_dir = {});
  ~OnboardStack();
  OnboardStack(const OnboardStack&) = delete;
  OnboardStack& operator=(const OnboardStack&) = delete;

  const std::string& name() const { return name_; }
  const OnboardConfig& config() const { return config_; }
  /// Empty when ready, else what readiness waits for.
  std::string notReadyBecause() const;
  bool ready() const { return notReadyBecause().empty(); }

  const OdometryNode* odometry() const { return odometry_.get(); }
  const LocalizationNode& localization() const { return *localization_; }
  const FirePerceptionNode& perception() const { return *perception_; }
  FirePerceptionNode& perception() { return *perception_; }
  const BusPlatform& platform() const { return *platform_; }
  const SeparationGuard* guard() const { return guard_.get(); }
  const tasks::MissionExecutor& executor() const { return *executor_; }
  const FireOfferResponder& responder() const { return *responder_; }

 private:
  struct Tasks;
  void report();

  comm::Bus* bus_;
  std::string name_;
  OnboardConfig config_;
  ReadinessParams readiness_;
  std::unique_ptr<OdometryNode> odometry_;
  std::unique_ptr<LocalizationNode> localization_;
  std::unique_ptr<BusPlatform> platform_;
  std::unique_ptr<SeparationGuard> guard_;
  std::unique_ptr<BusExtinguisher> extinguisher_;
  std::unique_ptr<FirePerceptionNode> perception_;
  std::unique_ptr<planning::GlobalPlanner> planner_;
  std::unique_ptr<Tasks> tasks_;
  std::unique_ptr<tasks::MissionExecutor> executor_;
  std::unique_ptr<FireOfferResponder> responder_;  ///< re-tasking: claims on <robot>/fires, bids on offers
  std::optional<Time> last_lidar_, last_imu_, last_odom_;
  std::vector<comm::Subscription> subscriptions_;
  std::shared_ptr<bool> alive_;
};

}  // namespace brigade::robot
