#pragma once
// Monte Carlo localization in 3D (paper, Section 3.2): particles [x, y, z, yaw] in the map frame,
// roll and pitch from the IMU. Prediction from odometry increments with the paper's noise model;
// updates only past translation/rotation thresholds; LIDAR weight = mean likelihood-grid value of
// the scan points (rotated by roll/pitch once, then moved to each particle); GPS weight mixed in
// by alpha; altimeter and compass at resampling. Beyond the paper: the GPS gate, a health output
// and global (re-)localization when lost.
//
// A library only: no Bus. Deterministic under the seed whatever the thread count (counter-based
// random draws per particle, integer sums per particle, reductions in particle order).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "brigade/core/random.hpp"
#include "brigade/localization/params.hpp"
#include "brigade/map/likelihood_grid.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/msgs/navigation.hpp"
#include "brigade/msgs/sensors.hpp"

namespace brigade::localization {

/// A 4-DoF pose in the map frame.
struct Pose4 {
  double x = 0, y = 0, z = 0, yaw = 0;
  Eigen::Vector3d position() const { return {x, y, z}; }
};

/// A scan ready for weighting: points in the robot frame levelled by roll/pitch, single
/// precision, structure of arrays (so the per-particle loop vectorises).
struct PreparedScan {
  std::vector<float> x, y, z;
  std::size_t size() const { return x.size(); }
};

/// Throws brigade::Error when the cloud is not in the robot frame (`robot_frame`, or empty for
/// files that carry none), empty, or has non-finite points; then drops points outside
/// [min_range, max_range], thins on a voxel grid and evenly to `max_scan_points`, and levels the
/// rest with roll/pitch (the paper's one rotation per update).
PreparedScan prepareScan(const msgs::PointCloud& cloud, double roll, double pitch, const LocalizerParams& p,
                         const std::string& robot_frame = "base_link");
/// The same, but a scan with no point in range (or none at all) gives an empty result instead
/// of an error: the filter's step predicts only then, as one such scan must not end a robot.
PreparedScan prepareScanOrEmpty(const msgs::PointCloud& cloud, double roll, double pitch, const LocalizerParams& p,
                                const std::string& robot_frame = "base_link");

/// What one step of the filter receives. Optional sensors are absent when not available.
struct StepInput {
  Eigen::Isometry3d odom = Eigen::Isometry3d::Identity();  ///< odometry pose (odom frame)
  bool odom_reliable = true;  ///< false: some odometry estimate since the last update was degenerate
  const msgs::PointCloud* scan = nullptr;                   ///< robot frame
  double roll = 0, pitch = 0;                               ///< from the IMU
  double time_s = 0;                                        ///< for the GPS bias window
  std::optional<double> altitude_m;     ///< altimeter range to whatever is below
  std::optional<double> compass_yaw;    ///< already in the map frame (calibrated offset applied)
  std::optional<Eigen::Vector2d> gps_xy;  ///< already in the map frame
  std::optional<double> gps_sigma_m;      ///< overrides the parameter when given
};

struct Estimate {
  Pose4 pose;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  ///< x y z roll pitch yaw
  msgs::LocalizationHealth health = msgs::LocalizationHealth::Uncertain;
  double best_score = 0;       ///< mean likelihood of the best particle's scan points, 0..1
  double spread_m = 0;         ///< 1-sigma position spread of the cloud
  double yaw_spread_rad = 0;
};

struct StepReport {
  bool updated = false;        ///< past the thresholds (or first step): weighted and resampled
  bool gps_used = false;
  bool gps_rejected = false;   ///< a fix arrived and the gate refused it
  bool relocalized = false;    ///< lost: particles spread over the map again
  bool scan_empty = false;     ///< no scan point in range: predicted only
};

class Localizer {
 public:
  /// `map` gives the free space (global localization) and the surfaces below particles (the
  /// altimeter); `grid` the LIDAR likelihood. Both must outlive the localizer. Throws
  /// brigade::Error on an empty map, a grid of another map, or sigma below half a cell.
  Localizer(const map::VoxelGrid& map, const map::LikelihoodGrid& grid, LocalizerParams params,
            RandomStream stream);

  /// Particles drawn around `pose` with the given deviations. Throws on a non-finite pose.
  void initialize(const Pose4& pose, const Pose4& sigma);
  /// Particles spread uniformly over the free cells in [box_min, box_max] (the map's bounds when
  /// not given; unknown cells count as free where the map has no free cells at all) with uniform
  /// yaw, or yaw around `compass_yaw` when given. Throws when the box holds no free cell.
  void initializeGlobal(std::optional<Eigen::AlignedBox3d> box = std::nullopt,
                        std::optional<double> compass_yaw = std::nullopt, int count = 0);

  /// One filter step: predicts with the odometry increment since the last update, and when the
  /// motion passes a threshold (or on the first step) weighs, resamples and applies the
  /// altimeter and compass. The first step only records the odometry when not initialised.
  StepReport step(const StepInput& in);

  // The parts of a step, exposed for the CLI, tests and benchmarks.
  /// The paper's prediction for an increment in the (levelled) robot frame.
  /// `noise_scale` widens every deviation (an unreliable odometry increment).
  void predict(double dx, double dy, double dz, double dyaw, double noise_scale = 1.0);
  /// Fixed-deviation noise only (a static robot, the CLI's iterations), scaled by `scale`.
  void jitter(double scale);
  /// Scores every particle against the scan: mean likelihood over the points, 0..1. Parallel,
  /// deterministic. Returns the scores (also kept as the map weights) and updates the health.
  const std::vector<double>& weigh(const PreparedScan& scan);
  /// The weights from the last scores, mixed with the GPS by alpha when a fix is given (and not
  /// refused by the gate); returns whether the GPS was used.
  bool combineWeights(const std::optional<Eigen::Vector2d>& gps_xy, double gps_sigma_m, double time_s,
                      bool* rejected = nullptr);
  /// Low-variance resampling to `count` particles (0: keep the count), then the altimeter and the
  /// compass as the paper does.
  void resample(int count = 0, std::optional<double> altitude_m = std::nullopt,
                std::optional<double> compass_yaw = std::nullopt);

  /// Score of one pose against a prepared scan, 0..1 (the CLI's `score`).
  double score(const Pose4& pose, const PreparedScan& scan) const;

  /// Weighted mean (circular in yaw), covariance and health of the current cloud.
  Estimate estimate() const;
  msgs::Pose poseMessage(Time stamp) const;

  std::size_t size() const { return x_.size(); }
  Pose4 particle(std::size_t i) const { return {x_[i], y_[i], z_[i], yaw_[i]}; }
  double weight(std::size_t i) const { return w_[i]; }
  /// For tests: set the cloud directly (equal weights), or the weights (normalised here).
  void setParticles(const std::vector<Pose4>& particles);
  void setWeights(const std::vector<double>& weights);
  const LocalizerParams& params() const { return params_; }
  msgs::LocalizationHealth health() const { return health_; }
  /// Height of the highest surface at or below `z` in the column of (x, y), within the
  /// altimeter's range: the middle of the highest occupied cell, or its bottom when the cell
  /// under it is occupied too (a face on a cell boundary fills both); nothing when there is none.
  /// (A LIDAR-mapped surface lies anywhere in its cell: its top put the ground 0.2 m high where
  /// the points fell just above a boundary, and the cloud flew 0.16 m high on average.)
  std::optional<double> surfaceBelow(double x, double y, double z) const;

 private:
  void updateHealth();
  void assertInitialized() const;

  const map::VoxelGrid& map_;
  const map::LikelihoodGrid& grid_;
  LocalizerParams params_;
  RandomStream stream_;
  std::uint64_t draw_ = 0;  ///< counts random phases: each one draws from its own child stream
  int altimeter_disagreements_ = 0;  ///< resamplings in a row with the cloud far off the altimeter
  std::optional<double> last_surface_;  ///< the cloud's mean z less the altimeter's range, at the last reading

  std::vector<double> x_, y_, z_, yaw_, w_, score_;
  bool initialized_ = false;
  bool have_odom_ = false;
  Eigen::Isometry3d last_odom_ = Eigen::Isometry3d::Identity();
  msgs::LocalizationHealth health_ = msgs::LocalizationHealth::Uncertain;
  int low_score_updates_ = 0;
  double best_score_ = 0;
  double converged_score_ = 0;  ///< running mean of the best score while converged (0: none yet)
  // GPS bias detector: exponential mean of the innovation (fix minus estimate).
  Eigen::Vector2d gps_bias_ = Eigen::Vector2d::Zero();
  double gps_variance_ = 0;  ///< exponential mean of the fixes' variance, same window
  double gps_bias_time_ = 0;
  bool gps_bias_valid_ = false;
};

}  // namespace brigade::localization
