#include "brigade/control/pi_servo.hpp"

#include <algorithm>

namespace brigade::control {

Eigen::Vector3d PiServo::operator()(const Eigen::Vector3d& error, double dt, const Eigen::Vector3d& velocity) {
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    if (ki > 0) integral[k] = std::clamp(integral[k] + error[k] * std::clamp(dt, 0.0, 0.5), -limit / ki, limit / ki);
    out[k] = std::clamp(kp * error[k] + ki * integral[k] - kd * velocity[k], -limit, limit);
  }
  return out;
}

}  // namespace brigade::control
