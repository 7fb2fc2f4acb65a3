#pragma once
// A sensor's or actuator's pose on the body, as the robot was told it (onboard_config.hpp reads
// it; jet_model.hpp uses it for the cameras and the nozzle).

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"

namespace brigade::robot {

/// A sensor's pose on the body (base_link): position, then Z-Y-X roll/pitch/yaw in degrees.
struct Mounting {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d roll_pitch_yaw_deg = Eigen::Vector3d::Zero();
  Pose3 pose() const;
  void visit(ParamVisitor& v);
};

}  // namespace brigade::robot
