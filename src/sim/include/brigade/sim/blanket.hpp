#pragma once
// A fire blanket on electromagnets (the paper's M600: two groups of three, each with one rolling
// and two dropping magnets). Switching the rolling magnets off unrolls it under the UAV; switching
// the dropping magnets off releases it, and it falls with drag, the UAV's downwash and the wind.
// Released while still rolled (a failed gripper) it falls as a narrow roll.

#include <functional>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"
#include "brigade/sim/fires.hpp"

namespace brigade::sim {

struct BlanketParams {
  Eigen::Vector3d offset{0.0, 0.0, -0.35};  ///< where it hangs under the body [m]
  double flat_terminal_speed_m_s = 2.0;    ///< an unrolled blanket falls like a sheet
  double rolled_terminal_speed_m_s = 7.0;
  double drag_time_s = 0.3;
  double downwash_m_s = 4.0;        ///< rotor downwash speed right under the UAV
  double downwash_depth_m = 4.0;    ///< it fades out over this distance below the rotors
  double sway_m_s = 0.4;            ///< random lateral sway of a falling sheet (std)
  double wind_coupling = 0.8;       ///< share of the wind a falling sheet takes up
  double rolled_width_m = 0.25;
  void visit(ParamVisitor& v) {
    v.value("offset", offset, "hanging point under the body [m]");
    v.value("flat_terminal_speed_m_s", flat_terminal_speed_m_s, "fall speed of an unrolled blanket [m/s]", positive<double>());
    v.value("rolled_terminal_speed_m_s", rolled_terminal_speed_m_s, "fall speed of a rolled blanket [m/s]", positive<double>());
    v.value("drag_time_s", drag_time_s, "time constant of drag [s]", positive<double>());
    v.value("downwash_m_s", downwash_m_s, "downwash speed under the rotors [m/s]", {.min = 0.0, .max = 30.0});
    v.value("downwash_depth_m", downwash_depth_m, "depth over which downwash fades [m]", positive<double>());
    v.value("sway_m_s", sway_m_s, "lateral sway std of a falling sheet [m/s]", {.min = 0.0, .max = 10.0});
    v.value("wind_coupling", wind_coupling, "share of the wind taken up while falling", {.min = 0.0, .max = 1.0});
    v.value("rolled_width_m", rolled_width_m, "width of a rolled blanket on the ground [m]", positive<double>());
  }
};

class Blanket {
 public:
  enum class State { Rolled, Unrolled, Falling, Landed };

  Blanket(BlanketParams params, double side_m, const RandomStream& stream);

  State state() const { return state_; }
  bool attached() const { return state_ == State::Rolled || state_ == State::Unrolled; }
  /// Rolling magnets off: it unrolls; dropping magnets off: it falls (as a roll if still rolled).
  void setMagnets(bool rolling_energized, bool dropping_energized);
  /// Advances by dt. While attached it follows `carrier` (the UAV's body pose and velocity); once
  /// released it falls with drag towards terminal speed, downwash from `rotor_position` and the
  /// wind, until it reaches `floor_z_at(x, y)`.
  void step(double dt, const Pose3& carrier, const Eigen::Vector3d& carrier_velocity, const Eigen::Vector3d& rotor_position,
            const Eigen::Vector3d& wind, const std::function<double(double, double)>& floor_z_at);
  const Eigen::Vector3d& position() const { return position_; }
  /// Its footprint once landed.
  GroundCover cover() const;
  bool fellRolled() const { return rolled_on_release_; }

 private:
  BlanketParams params_;
  double side_;
  RandomStream stream_;
  State state_ = State::Rolled;
  bool rolling_ = true, dropping_ = true;
  bool rolled_on_release_ = false;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d sway_ = Eigen::Vector2d::Zero();
  double yaw_ = 0.0;
  double yaw_rate_ = 0.0;
  double crumple_ = 1.0;  ///< how flat it lands (1 = fully spread)
  std::uint64_t steps_ = 0;
};

}  // namespace brigade::sim
