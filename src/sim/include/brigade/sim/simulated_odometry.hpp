#pragma once
// The simulated odometry, a stand-in for LOAM (the trial's --fast mode, and the MCL node's tests
// without LOAM): the robot's true motion over each 10 Hz step, with LOAM-like errors in the
// increments, integrated and published on <robot>/odom (frame "odom", child <robot>/base_link)
// on the robot's host. The errors are proportional to the motion, as a scan matcher's are:
// a scale error and a yaw drift per metre travelled (systematic), noise per metre moved and per
// radian turned, and for UAVs a z drift per metre travelled. Defaults from LOAM's measured
// figures in docs/odometry.md (0.26-0.32 % drift). Roll and pitch are the truth's: LOAM levels
// with the IMU's gravity. Seeded and deterministic (one counter-based draw per step).

#include <memory>
#include <string>

#include "brigade/comm/bus.hpp"
#include "brigade/comm/in_process_network.hpp"
#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"
#include "brigade/sim/simulation.hpp"

namespace brigade::sim {

struct SimulatedOdometryParams {
  double rate_hz = 10.0;  ///< LOAM's rate: one estimate per LIDAR sweep
  /// Horizontal increments are over-reported by this share (systematic scale error).
  double scale_error = 0.002;
  /// Systematic heading drift per metre travelled horizontally [rad/m]: 0.03 deg per 10 m.
  double yaw_drift_rad_per_m = 5e-5;
  /// Sigma of each horizontal increment's error, per metre of it.
  double translation_noise_ratio = 0.003;
  /// Sigma of each heading increment's error, per radian turned.
  double yaw_noise_ratio = 0.003;
  /// UAVs only: systematic z error per metre travelled (3D) [m/m]; LOAM's z drifts with the
  /// vertical planes' small tilt errors. A UGV's odometry keeps to the floor.
  double uav_z_drift_m_per_m = 0.0005;
  /// Sigma of each vertical increment's error, per metre climbed or descended.
  double z_noise_ratio = 0.003;
  void visit(ParamVisitor& v);
};

class SimulatedOdometry {
 public:
  /// Starts at the robot's true pose now and publishes from the next step on (scheduled on the
  /// network here: construct it before running the network, with the Simulation started or not).
  SimulatedOdometry(Simulation& simulation, comm::InProcessNetwork& network, const std::string& robot,
                    SimulatedOdometryParams params, const RandomStream& stream);
  ~SimulatedOdometry();
  SimulatedOdometry(const SimulatedOdometry&) = delete;
  SimulatedOdometry& operator=(const SimulatedOdometry&) = delete;

  /// The odometry's pose now (odom frame) and how many estimates it has published.
  const Pose3& pose() const { return odom_; }
  std::uint64_t published() const { return steps_; }

 private:
  void step();
  Simulation* sim_;
  comm::InProcessNetwork* network_;
  std::string robot_;
  std::size_t index_ = 0;
  bool uav_ = true;
  SimulatedOdometryParams params_;
  RandomStream stream_;
  std::unique_ptr<comm::Bus> bus_;
  Pose3 last_truth_ = Pose3::Identity();
  Pose3 odom_ = Pose3::Identity();
  std::uint64_t steps_ = 0;
  double last_s_ = 0;
  std::shared_ptr<bool> alive_;  ///< the scheduled step outlives nothing: it checks this first
};

}  // namespace brigade::sim
