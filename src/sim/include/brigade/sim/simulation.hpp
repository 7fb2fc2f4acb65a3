#pragma once
// The simulator at run time: vehicles, sensors and faults of every robot of a scenario, driven
// by the deterministic event queue of an InProcessNetwork in simulated time. Sensors publish on
// each robot's own host; commands are read from it; ground truth goes to /sim/... topics that only
// sim, scoring and evaluation read.
//
// Topics of robot R: R/lidar/points (PointCloud), R/imu (Imu), R/altitude (Altitude, UAVs),
// R/gps/fix (GpsFix, UAVs), R/thermal/<camera>/image (ThermalImage), R/scan (LaserScan, planar
// LIDAR), R/pan_tilt/state (PanTiltState), R/payload (PayloadState), R/flight_status (FlightStatus, UAVs); commands R/cmd_vel
// (VelocityCommand), R/flight_mode (FlightModeCommand), R/pump (PumpCommand), R/pan_tilt
// (PanTiltCommand), R/magnets (MagnetCommand); truth /sim/R/ground_truth (Odometry, at the
// physics rate).

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "brigade/comm/bus.hpp"
#include "brigade/comm/in_process_network.hpp"
#include "brigade/sim/scenario.hpp"
#include "brigade/sim/scoring.hpp"

namespace brigade::sim {

/// FNV-1a (word-wise) over the bytes of every sensor message, in publish order: two runs are identical when
/// their digests are.
class Digest {
 public:
  void add(const void* data, std::size_t size);
  template <class T>
  void add(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    add(&v, sizeof v);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

struct Collision {
  std::string robot;
  double time_s = 0;
  std::string with;  ///< a surface name or another robot
};

struct SimStatistics {
  std::uint64_t lidar_scans = 0;
  std::uint64_t lidar_points = 0;
  std::uint64_t lidar_rays = 0;
  std::uint64_t imu_messages = 0;
  std::uint64_t altimeter_messages = 0;
  std::uint64_t gps_fixes = 0;
  std::uint64_t gps_no_fix = 0;
  std::uint64_t thermal_frames = 0;
  std::uint64_t planar_scans = 0;
  std::vector<bool> fire_seen;  ///< per fire: some thermal camera showed it (>= 3 pixels)
  double water_emitted_ml = 0;
  double water_on_target_ml = 0;
  int blankets_released = 0;
  int resets = 0;
  std::vector<Collision> collisions;
  Digest digest;
};

class Simulation {
 public:
  Simulation(Scenario scenario, comm::InProcessNetwork& network);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Schedules physics and sensors from now on; call once before running the network.
  void start();
  const SimStatistics& statistics() const { return stats_; }
  const Scenario& scenario() const { return scenario_; }

  struct Truth {
    Pose3 pose = Pose3::Identity();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    bool airborne = false;
    bool crashed = false;
  };
  Truth truth(std::size_t robot) const;
  std::size_t robotCount() const;

  const std::vector<Fire>& fires() const { return scenario_.fires; }
  /// What each fire has received so far (water on target, blanket cover, by whom).
  std::vector<FireOutcome> fireOutcomes() const;
  TrialScore score() const;
  /// The best score this team could reach without a reset (scoring.hpp).
  double maxAchievable() const;
  bool manualMode() const { return manual_mode_; }
  /// Water and blankets count until this time: 15 minutes, 25 in the grand challenge.
  double timeLimitSeconds() const;
  /// How fire `i` looks at `t` (flame flicker, blankets on it).
  FireAppearance appearance(std::size_t fire, Time t) const;

 private:
  struct Robot;
  struct FireState;
  struct ReleasedBlanket;
  void physicsStep(double dt);
  void scheduleEvery(Duration period, Duration phase, std::function<void()> fn);
  void scanLidar(Robot& r, Time now);
  void captureThermal(Robot& r, std::size_t camera, Time now);
  void stepActuators(Robot& r, double dt, Time now);
  void blanketLanded(const ReleasedBlanket& b);
  void reset(Robot& r);
  Pose3 mountPose(const Robot& r, const Pose3& body, const std::string& mount) const;

  Scenario scenario_;
  comm::InProcessNetwork* network_;
  std::unique_ptr<RayCaster> caster_;
  std::vector<std::unique_ptr<Robot>> robots_;
  RandomStream random_;
  SimStatistics stats_;
  std::uint64_t physics_steps_ = 0;
  std::vector<FireState> fire_state_;
  std::vector<ReleasedBlanket> released_;
  bool manual_mode_ = false;
  /// The station's anemometer: its own bus (a mast wired to the station) and gust state.
  std::unique_ptr<comm::Bus> mast_bus_;
  Eigen::Vector3d mast_gust_ = Eigen::Vector3d::Zero();
  std::uint64_t mast_readings_ = 0;
  void readAnemometer(double dt);
};

}  // namespace brigade::sim
