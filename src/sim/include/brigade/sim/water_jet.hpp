#pragma once
// A pump and its water jet. Drops leave the nozzle at the speed that gives the platform's range,
// fly ballistically with drag towards the wind, and are counted in millilitres where they pass
// through a fire's water opening; drops that hit anything else are lost.

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/angles.hpp"
#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"
#include "brigade/sim/fires.hpp"
#include "brigade/sim/ray_caster.hpp"

namespace brigade::sim {

struct PumpParams {
  double flow_ml_s = 50.0;  ///< UAV pumps with their flow restrictor: 1 L in about 20 s
  double range_m = 3.0;     ///< 45-degree throw on flat ground in still air (UAV about 3 m, UGV 2 m)
  double spread_deg = 1.5;  ///< standard deviation of a drop's direction
  double speed_jitter = 0.03;  ///< relative standard deviation of a drop's speed
  double drag_time_s = 0.6;    ///< drops relax to the wind with this time constant
  double drops_per_second = 400.0;
  std::string mount = "body";  ///< body, or pan_tilt (UGV: the hose moves with the camera)
  Eigen::Vector3d nozzle_offset{0.45, 0.0, -0.1};   ///< on the mount [m]
  Eigen::Vector3d nozzle_roll_pitch_yaw_deg{0.0, 0.0, 0.0};  ///< jet along x; pitch < 0 aims up
  void visit(ParamVisitor& v) {
    v.value("flow_ml_s", flow_ml_s, "flow while on [ml/s]", positive<double>());
    v.value("range_m", range_m, "45-degree range on flat ground in still air [m]", {.min = 0.1, .max = 50.0});
    v.value("spread_deg", spread_deg, "direction spread std [deg]", {.min = 0.0, .max = 30.0});
    v.value("speed_jitter", speed_jitter, "relative speed std", {.min = 0.0, .max = 0.5});
    v.value("drag_time_s", drag_time_s, "drag time constant of a drop [s]", positive<double>());
    v.value("drops_per_second", drops_per_second, "simulated drops per second of flow", {.min = 1.0, .max = 100000.0});
    v.choice("mount", mount, "what carries the nozzle", {"body", "pan_tilt"});
    v.value("nozzle_offset", nozzle_offset, "nozzle position on the mount [m]");
    v.value("nozzle_roll_pitch_yaw_deg", nozzle_roll_pitch_yaw_deg, "nozzle orientation on the mount, Z-Y-X [deg]");
  }
};

struct WaterDrop {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double ml = 0.0;
  double age_s = 0.0;
};

/// Water that hit a fire's hot face outside its opening: it cools the plate there.
struct FaceHit {
  std::size_t fire = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  ///< face coordinates [m]
  double ml = 0.0;
};

class WaterJet {
 public:
  explicit WaterJet(PumpParams params);

  const PumpParams& params() const { return params_; }
  /// Exit speed solved at construction so that a 45-degree throw in still air lands at range_m.
  double launchSpeed() const { return speed_; }
  Pose3 nozzleMountPose() const;

  /// Emits `ml` of water as drops from `nozzle` (world pose, jet along its x axis) moving at
  /// `carrier_velocity`.
  void emit(const Pose3& nozzle, const Eigen::Vector3d& carrier_velocity, double ml, CounterRng& rng);
  /// Moves every drop by dt; adds what enters each fire's opening to `ml_per_fire` (same size as
  /// `fires`) and returns the millilitres lost on other surfaces or the ground. Lost drops that
  /// struck a hot face are appended to `face_hits` when given.
  double advance(double dt, const Eigen::Vector3d& wind, const RayCaster& caster, std::span<const Fire> fires,
                 std::span<double> ml_per_fire, std::vector<FaceHit>* face_hits = nullptr);
  const std::vector<WaterDrop>& drops() const { return drops_; }

  /// Still-air trajectory of a drop launched at `elevation_rad` above horizontal: the height
  /// gained when it has travelled `distance_m` horizontally (NaN if it never gets there).
  double heightAt(double elevation_rad, double distance_m) const;
  /// The elevation (the flatter of the two) that puts the jet's centre `rise_m` higher after
  /// `distance_m`; NaN when out of range.
  double aimElevation(double distance_m, double rise_m) const;

 private:
  PumpParams params_;
  double speed_ = 0.0;
  std::vector<WaterDrop> drops_;
};

}  // namespace brigade::sim
