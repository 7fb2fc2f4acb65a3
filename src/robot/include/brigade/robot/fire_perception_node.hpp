#pragma once
// One robot's fire perception over the Bus, as on the real robot: <robot>/thermal/<camera>/image
// for every camera of the onboard configuration, <robot>/lidar/points (each point taken into the
// map with the pose of its own time, interpolated along <robot>/pose, and the LIDAR's mounting),
// <robot>/pose, <robot>/altitude and, with a pan & tilt unit, <robot>/pan_tilt/state in. Each
// frame is segmented, ranged and fused when the onboard computer would have finished it
// (ComputeStage). What the tasks ask of it: the fire tracks (tasks::FireTrackSource), the target
// fire's blob per camera mount and where the jet hits (tasks::ThermalFireView, from the robot's
// own jet model: jet_model.hpp).
//
// Aim correction (the misaligned hose, docs/perception.md): SIAR's hose throws high above its
// camera's axis, so it aims in joint space (aimJoints, from the jet model) with the fire out of
// view; its behaviour fires a short calibration shot, looks back at the plate, and the node
// compares that frame with the dry plate it kept: water landing outside the opening cooled the
// plate there (the wet spot), and the aim correction moves the jet by the miss.

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "brigade/comm/bus.hpp"
#include "brigade/comm/compute_stage.hpp"
#include "brigade/core/random.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/perception/fire_perception.hpp"
#include "brigade/robot/map_pose_history.hpp"
#include "brigade/robot/onboard_config.hpp"
#include "brigade/tasks/extinguish_behaviours.hpp"
#include "brigade/tasks/fire_tasks.hpp"

namespace brigade::robot {

struct FirePerceptionNodeStatistics {
  std::uint64_t frames = 0;             ///< processed
  std::uint64_t frames_without_pose = 0;  ///< dropped: no pose near the image's stamp
  std::uint64_t frames_with_lidar = 0;  ///< a sweep close enough in time was used
  std::uint64_t errors = 0;             ///< frames perception rejected (size, NaN)
  std::string last_error;
  double total_ms = 0;                  ///< wall time in perception (measured, not simulated)
  std::uint64_t wet_spots = 0;          ///< aim corrections learned from wet spots
  Eigen::Vector3d last_miss_m = Eigen::Vector3d::Zero();  ///< the latest one's miss, body frame
};

class FirePerceptionNode final : public tasks::FireTrackSource, public tasks::ThermalFireView {
 public:
  /// `prior_map` (may be null) must outlive the node.
  FirePerceptionNode(comm::Bus& bus, std::string robot, const OnboardConfig& config, const map::VoxelGrid* prior_map,
                     const RandomStream& latency_stream);

  // tasks::FireTrackSource: the confirmed fires.
  std::vector<msgs::FireDetection> tracks() const override;
  // tasks::ThermalFireView
  std::optional<tasks::FireInImage> fire(const std::string& camera, const std::optional<Eigen::Vector3d>& target_map) const override;
  std::optional<tasks::LockOnZone> lockOnZone(const std::string& camera, const Eigen::Vector3d& target_map) const override;
  std::optional<Eigen::Vector2d> aimJoints(const std::string& camera, const Eigen::Vector3d& target_map) const override;
  void rememberDryPlate(const std::string& camera, const Eigen::Vector3d& target_map) override;
  bool learnFromWetSpot(const std::string& camera, const Eigen::Vector3d& target_map) override;
  std::optional<Eigen::Vector3d> fireSeenInMap(const std::string& camera, const Eigen::Vector3d& target_map) const override;
  std::optional<Eigen::Vector3d> jetMiss(const std::string& camera, const Eigen::Vector3d& target_map,
                                         const tasks::JetFlightConditions& conditions) const override;

  /// The aim correction learned from wet spots (pan, tilt) [rad].
  Eigen::Vector2d aimCorrection() const { return aim_correction_; }

  const perception::FirePerception& perception() const { return perception_; }
  const FirePerceptionNodeStatistics& statistics() const { return stats_; }
  /// The latest pose (map), if any.
  std::optional<msgs::Pose> latestPose() const;

 private:
  struct DryPlate {
    std::shared_ptr<const msgs::ThermalImage> image;
    std::vector<std::uint8_t> interior;  ///< 1 on the target's hot plate, away from its edges
    Eigen::Vector2d box_centre = Eigen::Vector2d::Zero();  ///< the plate's box: its opening's centre
    Eigen::Vector2d joints = Eigen::Vector2d::Zero();
  };
  /// What a camera's latest processed frame was taken with.
  struct FrameExtras {
    std::shared_ptr<const msgs::ThermalImage> image;
    Eigen::Vector2d joints = Eigen::Vector2d::Zero();
  };
  void onImage(const ThermalCameraConfig& camera, const msgs::ThermalImage& image);
  void onSweep(const msgs::PointCloud& sweep);
  std::optional<Pose3> poseAt(Time t) const;
  std::optional<msgs::PanTiltState> panTiltAt(Time t) const;
  /// The target's position on the body from the camera's latest frame: its blob's ray at the
  /// target's range. Nothing without a fresh frame showing it.
  std::optional<Eigen::Vector3d> fireOnBody(const ThermalCameraConfig& camera, const Eigen::Vector3d& target_map) const;
  std::optional<Eigen::Vector3d> fireSeenInMap(const ThermalCameraConfig& camera, const Eigen::Vector3d& target_map) const;

  comm::Bus* bus_;
  std::string robot_;
  OnboardConfig config_;
  perception::FirePerception perception_;
  comm::ComputeStage compute_;
  Pose3 lidar_mounting_;
  std::deque<msgs::Pose> poses_;  ///< the MCL's, the last two seconds (their covariance)
  std::unique_ptr<MapPoseHistory> history_;  ///< the poses used, at the odometry's rate
  std::deque<msgs::PanTiltState> pan_tilt_;
  std::optional<msgs::Altitude> altitude_;
  std::shared_ptr<const msgs::PointCloud> cloud_map_;  ///< the latest sweep, in the map
  Eigen::Vector2d aim_correction_ = Eigen::Vector2d::Zero();
  std::map<std::string, FrameExtras> extras_;  ///< per camera name
  std::optional<DryPlate> dry_;
  FirePerceptionNodeStatistics stats_;
  std::vector<comm::Subscription> subscriptions_;
};

}  // namespace brigade::robot
