#pragma once
// Scripted motion for `brigade sim` and the simulator's benchmarks: the robots' software is not in
// the loop, so these pilots fly and drive from ground truth. Each UAV waits its turn, takes off,
// climbs to its own height and loops around the building facing it; the UGV drives through the
// entrance, across the annex and into the tower.

#include <memory>
#include <vector>

#include "brigade/sim/simulation.hpp"

namespace brigade::sim {

class ScriptedPilots {
 public:
  ScriptedPilots(Simulation& sim, comm::InProcessNetwork& network);
  ~ScriptedPilots();
  /// Schedules the 10 Hz pilots; call after Simulation::start().
  void start();

 private:
  struct Pilot;
  void control(Pilot& p);
  Simulation* sim_;
  comm::InProcessNetwork* network_;
  std::vector<std::unique_ptr<Pilot>> pilots_;
};

}  // namespace brigade::sim
