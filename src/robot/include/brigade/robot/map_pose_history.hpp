#pragma once
// The robot's pose in the map at the odometry's rate, as ROS's tf chain map -> odom -> base_link
// gives it: each <robot>/odom pose composed with the latest <robot>/map_to_odom correction of the
// MCL (which updates only after enough motion, so its <robot>/pose can be seconds old while the
// robot hovers or aims). Roll and pitch are the odometry's. A source that publishes only
// <robot>/pose (a survey, a bench's noisy truth) is used as it is. Keeps the last seconds for
// lookups at a sensor's stamp.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "brigade/comm/bus.hpp"
#include "brigade/core/angles.hpp"
#include "brigade/msgs/msgs.hpp"

namespace brigade::robot {

class MapPoseHistory {
 public:
  explicit MapPoseHistory(comm::Bus& bus, const std::string& robot, double keep_s = 3.0);
  /// The pose at `t`, interpolated between the two around it; the nearest end within
  /// `max_gap_s` outside the history; nothing without a pose near `t`.
  std::optional<Pose3> at(Time t, double max_gap_s = 0.25) const;
  /// The latest pose (map frame) with its stamp, if any.
  std::optional<msgs::Pose> latest() const;
  /// The MCL's last health (Lost before its first pose).
  msgs::LocalizationHealth health() const { return health_; }
  /// The correction has arrived at least once (else poses come from <robot>/pose alone).
  bool tracking() const { return correction_.has_value(); }

 private:
  void add(Time stamp, const Pose3& pose);
  double keep_s_;
  std::optional<Pose3> correction_;
  msgs::LocalizationHealth health_ = msgs::LocalizationHealth::Lost;
  std::deque<msgs::Pose> history_;
  std::vector<comm::Subscription> subscriptions_;
};

/// map_to_odom (4 DoF) composed with an odometry pose: position and yaw from the composition,
/// roll and pitch from the odometry.
Pose3 composeMapPose(const Pose3& map_to_odom, const Pose3& odom);

}  // namespace brigade::robot
