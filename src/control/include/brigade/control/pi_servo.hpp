#pragma once
// A proportional-integral position servo, per axis, for holding a place against gusts. The
// autopilot lets 0.3 x the gust through into position; a proportional servo behind its velocity
// lag leaves the slow part of a gust (seconds of correlation) as a standing offset of push / kp,
// which the integral takes out. An optional damping on the measured velocity lets the gains go up
// without the oscillation a lagged loop gets (a window's 0.46 m margin needs them up).

#include <Eigen/Core>

namespace brigade::control {

struct PiServo {
  double kp = 1.0;     ///< speed per metre of error [1/s]
  double ki = 0.0;     ///< speed per metre-second of accumulated error [1/s^2]
  double limit = 1.0;  ///< per-axis speed limit; the integral alone never asks for more [m/s]
  double kd = 0.0;     ///< speed taken off per m/s of measured velocity (damping) [1]
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  void reset() { integral.setZero(); }
  /// The velocity for `error` (where to be, relative to here) after `dt` seconds (capped at 0.5
  /// s, so a stalled caller does not wind the integral up), damped by the robot's `velocity` along
  /// the same axes when it is known.
  Eigen::Vector3d operator()(const Eigen::Vector3d& error, double dt, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());
};

}  // namespace brigade::control
