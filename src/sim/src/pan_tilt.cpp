#include "brigade/sim/pan_tilt.hpp"

#include <algorithm>
#include <cmath>

namespace brigade::sim {

void PanTiltUnit::command(const msgs::PanTiltCommand& c) {
  mode_ = c.mode;
  pan_goal_ = c.pan;
  tilt_goal_ = c.tilt;
}

void PanTiltUnit::step(double dt) {
  const double d2r = kPi / 180.0;
  const double rate = params_.rate_deg_s * d2r;
  const auto move = [&](double& joint, double goal, double lo, double hi) {
    if (mode_ == msgs::PanTiltCommand::Mode::Position) {
      goal = std::clamp(goal, lo, hi);
      joint += std::clamp(goal - joint, -rate * dt, rate * dt);
    } else {
      joint = std::clamp(joint + std::clamp(goal, -rate, rate) * dt, lo, hi);
    }
  };
  move(pan_, pan_goal_, params_.pan_min_deg * d2r, params_.pan_max_deg * d2r);
  move(tilt_, tilt_goal_, params_.tilt_min_deg * d2r, params_.tilt_max_deg * d2r);
}

Pose3 PanTiltUnit::headPose() const {
  Pose3 p = Pose3::Identity();
  p.translation() = params_.offset;
  p.linear() = rotationFromRollPitchYaw(0.0, tilt_, pan_);
  return p;
}

}  // namespace brigade::sim
