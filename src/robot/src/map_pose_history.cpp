#include "brigade/robot/map_pose_history.hpp"

#include <algorithm>

namespace brigade::robot {

Pose3 composeMapPose(const Pose3& map_to_odom, const Pose3& odom) {
  const Pose3 level = yawOnly(odom);
  Pose3 p = map_to_odom * level;
  p.linear() = p.linear() * level.linear().transpose() * odom.linear();
  return p;
}

MapPoseHistory::MapPoseHistory(comm::Bus& bus, const std::string& robot, double keep_s) : keep_s_(keep_s) {
  subscriptions_.push_back(bus.subscribe<msgs::Pose>(robot + "/map_to_odom", [this](const msgs::Pose& m) {
    correction_ = m.pose;
    health_ = m.health;
  }));
  subscriptions_.push_back(bus.subscribe<msgs::Odometry>(robot + "/odom", [this](const msgs::Odometry& m) {
    if (correction_) add(m.header.stamp, composeMapPose(*correction_, m.pose));
  }));
  subscriptions_.push_back(bus.subscribe<msgs::Pose>(robot + "/pose", [this](const msgs::Pose& m) {
    health_ = m.health;
    if (!correction_) add(m.header.stamp, m.pose);  // a pose source without odometry
  }));
}

void MapPoseHistory::add(Time stamp, const Pose3& pose) {
  if (!history_.empty() && stamp < history_.back().header.stamp) return;  // out of order
  msgs::Pose p;
  p.header = {stamp, "map"};
  p.pose = pose;
  p.health = health_;
  history_.push_back(std::move(p));
  while (history_.size() > 2 && (stamp - history_.front().header.stamp).count() * 1e-9 > keep_s_) history_.pop_front();
}

std::optional<msgs::Pose> MapPoseHistory::latest() const {
  if (history_.empty()) return std::nullopt;
  return history_.back();
}

std::optional<Pose3> MapPoseHistory::at(Time t, double max_gap_s) const {
  if (history_.empty()) return std::nullopt;
  auto gap = [](Time a, Time b) { return std::abs((a - b).count()) * 1e-9; };
  if (t >= history_.back().header.stamp) {
    if (gap(t, history_.back().header.stamp) > max_gap_s) return std::nullopt;
    return history_.back().pose;
  }
  if (t <= history_.front().header.stamp) {
    if (gap(t, history_.front().header.stamp) > max_gap_s) return std::nullopt;
    return history_.front().pose;
  }
  const auto it = std::lower_bound(history_.begin(), history_.end(), t, [](const msgs::Pose& p, Time x) { return p.header.stamp < x; });
  const msgs::Pose& b = *it;
  const msgs::Pose& a = *std::prev(it);
  const double span = (b.header.stamp - a.header.stamp).count() * 1e-9;
  if (span > 2 * max_gap_s) return std::nullopt;  // a hole in the history
  const double s = span > 0 ? (t - a.header.stamp).count() * 1e-9 / span : 0.0;
  return interpolatePose(a.pose, b.pose, s);
}

}  // namespace brigade::robot
