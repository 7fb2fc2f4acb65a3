#pragma once
// The UGV's pan & tilt unit, which aims both the thermal camera and the hose: position or
// velocity commands, joint limits and a slew-rate limit.

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/msgs/navigation.hpp"

namespace brigade::sim {

struct PanTiltParams {
  Eigen::Vector3d offset{0.2, 0.0, 0.9};  ///< unit's centre on the body [m]
  double pan_min_deg = -170.0, pan_max_deg = 170.0;
  double tilt_min_deg = -30.0, tilt_max_deg = 60.0;  ///< tilt > 0 looks down
  double rate_deg_s = 60.0;
  void visit(ParamVisitor& v) {
    v.value("offset", offset, "unit position on the body [m]");
    v.value("pan_min_deg", pan_min_deg, "pan limit, right [deg]", {.min = -180.0, .max = 0.0});
    v.value("pan_max_deg", pan_max_deg, "pan limit, left [deg]", {.min = 0.0, .max = 180.0});
    v.value("tilt_min_deg", tilt_min_deg, "tilt limit, up [deg]", {.min = -90.0, .max = 0.0});
    v.value("tilt_max_deg", tilt_max_deg, "tilt limit, down [deg]", {.min = 0.0, .max = 90.0});
    v.value("rate_deg_s", rate_deg_s, "slew rate [deg/s]", positive<double>());
  }
};

class PanTiltUnit {
 public:
  explicit PanTiltUnit(PanTiltParams params) : params_(params) {}
  void command(const msgs::PanTiltCommand& c);
  void step(double dt);
  double pan() const { return pan_; }
  double tilt() const { return tilt_; }
  /// The unit's head on the body: translation, then pan about z, then tilt about y.
  Pose3 headPose() const;

 private:
  PanTiltParams params_;
  double pan_ = 0, tilt_ = 0;
  msgs::PanTiltCommand::Mode mode_ = msgs::PanTiltCommand::Mode::Position;
  double pan_goal_ = 0, tilt_goal_ = 0;  ///< rad (Position) or rad/s (Velocity)
};

}  // namespace brigade::sim
