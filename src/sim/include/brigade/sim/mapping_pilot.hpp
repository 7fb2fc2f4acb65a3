#pragma once
// The prior-map flight of the paper (Section 3.1: "at different altitudes, from 2 meters to the
// building top"), scripted from ground truth as a team's pilot would fly it: one UAV takes off
// and loops round the building at each height (optionally crossing over the roof last); the UGV
// is driven (a team teleoperates it; here a scripted route through the default arena's ground
// floor) through the interior, where it works.
// The robots' software is not in the loop: only their odometry listens.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/params.hpp"
#include "brigade/sim/simulation.hpp"

namespace brigade::sim {

struct MappingFlightParams {
  std::string uav;                          ///< the UAV that flies (default: the first UAV)
  std::vector<double> heights_m{2.0, 5.5, 9.0, 12.5, 16.5, 19.5};
  double radius_m = 18.0;                   ///< loops round the building's centre
  Eigen::Vector3d centre{0.1, 5.6, 0.0};    ///< the building's centre (x, y) [m]
  double speed_m_s = 2.5;
  double climb_m_s = 1.0;
  /// A last pass straight over the roof at this height (0: none). Off by default: 3 m over the
  /// stair house the OS1-16's 16.6 deg downward field sees nothing below it but the far field.
  double overfly_height_m = 0.0;
  double takeoff_delay_s = 2.0;
  bool drive_ugv = true;
  void visit(ParamVisitor& v);
};

class MappingPilots {
 public:
  MappingPilots(Simulation& sim, comm::InProcessNetwork& network, MappingFlightParams params = {});
  ~MappingPilots();
  /// Schedules the 10 Hz pilots; call after Simulation::start().
  void start();
  /// Every robot has finished its route (the UAV hovers, the UGV stands).
  bool finished() const;
  /// Share of the routes done, 0..1 (for a progress line).
  double progress() const;

 private:
  struct Pilot;
  void control(Pilot& p);
  void flyUav(Pilot& p, const Simulation::Truth& truth, double t);
  void driveUgv(Pilot& p, const Simulation::Truth& truth);
  Simulation* sim_;
  comm::InProcessNetwork* network_;
  MappingFlightParams params_;
  std::vector<std::unique_ptr<Pilot>> pilots_;
};

}  // namespace brigade::sim
