#pragma once
// Parameters of the Monte Carlo localizer, with the paper's values as defaults where it gives
// them (Section 3.2; mcl3d's launch file for the rest).

#include <string>

#include "brigade/core/params.hpp"

namespace brigade::localization {

/// The paper's prediction model: each odometry increment is drawn around its value with a
/// deviation proportional to it, then fixed-deviation terms N_* absorb odometry outliers.
struct MotionNoiseParams {
  double translation_ratio = 0.05;  ///< sigma of dx, dy per metre moved
  double z_ratio = 0.05;            ///< sigma of dz per metre climbed
  double yaw_ratio = 0.05;          ///< sigma of dyaw per radian turned
  double n_x_m = 0.03;
  double n_y_m = 0.03;
  double n_z_m = 0.03;
  double n_yaw_rad = 0.01;

  void visit(ParamVisitor& v) {
    v.value("translation_ratio", translation_ratio, "increment noise per metre of dx, dy", {.min = 0.0, .max = 1.0});
    v.value("z_ratio", z_ratio, "increment noise per metre of dz", {.min = 0.0, .max = 1.0});
    v.value("yaw_ratio", yaw_ratio, "increment noise per radian of dyaw", {.min = 0.0, .max = 1.0});
    v.value("n_x_m", n_x_m, "fixed deviation N_x [m]", {.min = 0.0, .max = 5.0});
    v.value("n_y_m", n_y_m, "fixed deviation N_y [m]", {.min = 0.0, .max = 5.0});
    v.value("n_z_m", n_z_m, "fixed deviation N_z [m]", {.min = 0.0, .max = 5.0});
    v.value("n_yaw_rad", n_yaw_rad, "fixed deviation N_yaw [rad]", {.min = 0.0, .max = 1.0});
  }
};

/// GPS: the paper's 2D Gaussian weight and alpha mix, plus our gate.
struct GpsParams {
  double sigma_m = 0.5;  ///< the paper's simulated GPS noise; calibration.yaml overrides it
  double alpha = 0.8;    ///< w = alpha w_map + (1 - alpha) w_gps (paper: map-dominant indoors)
  bool gating = true;
  /// A fix is refused when its squared Mahalanobis distance to the cloud (cloud covariance plus
  /// GPS noise) exceeds this: chi-square, 2 degrees of freedom, 99.9 %.
  double gate_chi2 = 13.8;
  /// A slow drift passes every single-fix test; the mean innovation over `bias_window_s` gives it
  /// away. Fixes are refused while that mean exceeds this many metres plus what the fixes' own
  /// noise explains (3 sigma of the mean).
  double bias_limit_m = 0.35;
  double bias_window_s = 20.0;

  void visit(ParamVisitor& v) {
    v.value("sigma_m", sigma_m, "GPS horizontal standard deviation [m]", positive<double>());
    v.value("alpha", alpha, "weight of the map in alpha w_map + (1 - alpha) w_gps", {.min = 0.0, .max = 1.0});
    v.value("gating", gating, "refuse fixes inconsistent with the particle cloud");
    v.value("gate_chi2", gate_chi2, "squared Mahalanobis distance above which a fix is refused", positive<double>());
    v.value("bias_limit_m", bias_limit_m, "mean innovation above which fixes are refused [m]", positive<double>());
    v.value("bias_window_s", bias_window_s, "time constant of the mean innovation [s]", positive<double>());
  }
};

struct LocalizerParams {
  int particles = 1000;          ///< the paper's benchmark (mcl3d's launch file: 500)
  double update_translation_m = 0.2;  ///< paper / mcl3d thresholds
  double update_rotation_rad = 0.1;
  /// Sigma of the likelihood grid. The paper's sensor sigma is 0.02-0.05 m; it must be at least
  /// half a map cell, so the arena's 0.2 m map needs 0.1 m.
  double sigma_m = 0.1;
  MotionNoiseParams motion;
  /// Every prediction deviation is widened by this when the odometry flagged a degenerate
  /// estimate since the last update (LOAM's `reliable`). Off (1) by default: 3 made the bench's
  /// LOAM flight worse (its z runaway peaked at 0.82 m instead of 0.61 m).
  double unreliable_odometry_noise_scale = 1.0;
  GpsParams gps;
  double altimeter_sigma_m = 0.05;  ///< spread of z drawn at resampling around surface + range
  /// Particles whose z is redrawn from the altimeter at each resampling (the paper: all). Fewer
  /// keep the LIDAR's z, which is finer than the altimeter's noise, while the redrawn ones still
  /// pull the cloud to the right height above whatever is below.
  double altimeter_redraw_fraction = 0.2;
  /// When the converged cloud's mean z is this far from the altimeter's (the surface under it
  /// plus the range) for `altimeter_disagreement_updates` resamplings in a row, every particle is
  /// redrawn, as the paper does: an odometry whose z runs away (LOAM high over the roof)
  /// outpaces the redrawn fraction; a lone reading off an edge or clutter does not count [m].
  double altimeter_disagreement_m = 0.3;
  int altimeter_disagreement_updates = 5;
  /// Edges: when the surface under the sensor (the cloud's mean z less the range) moves by more
  /// than this between two readings, the altimeter passed an edge (a window's sill, a slab's or
  /// roof's rim) that part of the cloud stands on the other side of: that reading is skipped [m].
  double altimeter_step_m = 0.5;
  /// And a converged cloud's particle whose z the altimeter would move by more than this keeps
  /// its z: its (x, y) lies past an edge the sensor has not crossed (a z runaway of the odometry
  /// is slower and smaller) [m].
  double altimeter_gate_m = 2.0;
  /// Height below the particle searched for the surface the altimeter sees [m].
  double altimeter_max_range_m = 40.0;
  /// The compass's spatial distortion (up to about 0.05 rad) is not noise: its sigma must cover
  /// it, and only a fraction of the particles is redrawn from it at each resampling, so that the
  /// LIDAR decides the yaw (the paper redraws all: fraction 1).
  double compass_sigma_rad = 0.08;
  double compass_redraw_fraction = 0.05;
  bool ugv = false;            ///< ground robot: tiny z dispersion, no altimeter
  double ugv_n_z_m = 0.002;
  /// A robot's base_link on the ground (a UGV always, a UAV before take-off) is inside the
  /// floor's cell: the "inside a wall" test looks this far above it instead [m].
  double body_check_height_m = 0.4;
  /// Scan preparation: points closer than this are the robot itself; the rest is thinned on a
  /// voxel grid, then evenly to at most `max_scan_points`.
  double min_range_m = 0.5;
  double max_range_m = 60.0;
  double scan_voxel_m = 0.1;
  int max_scan_points = 2000;
  /// Health: converged when the cloud's position spread (1 sigma) and yaw spread are below these
  /// and the best particle's score (mean likelihood over the scan, 0..1) above `uncertain_score`;
  /// lost after `lost_updates` updates in a row with the best score below `lost_score`.
  double converged_spread_m = 0.4;
  double converged_yaw_spread_rad = 0.1;
  double uncertain_score = 0.25;
  double lost_score = 0.08;
  /// Also lost when the best score falls below this fraction of its running mean while
  /// converged (a kidnapped robot often still matches the floor).
  double lost_ratio = 0.5;
  int lost_updates = 3;
  bool relocalize_when_lost = true;
  /// Global (re-)localization: particles spread over the free space, shrunk back to
  /// `particles` by halving at each resampling.
  int global_particles = 20000;
  /// "brigade" (this filter) or "mcl3d" (amcl3d/mcl3d's: d^4 grid, no N_* terms, no extra sensors).
  std::string baseline = "brigade";
  /// Worker threads for the weighting (0: TBB's default); results do not depend on it.
  int threads = 0;
  /// Which of the extra sensors the Bus node feeds the filter (a bench switches them off).
  bool use_altimeter = true;
  bool use_compass = true;
  bool use_gps = true;

  void visit(ParamVisitor& v) {
    v.value("particles", particles, "number of particles", {.min = 1, .max = 10000000});
    v.value("update_translation_m", update_translation_m, "update after this much translation [m]", {.min = 0.0});
    v.value("update_rotation_rad", update_rotation_rad, "update after this much rotation [rad]", {.min = 0.0});
    v.value("sigma_m", sigma_m, "likelihood grid sigma (>= half a map cell) [m]", positive<double>());
    v.group("motion", motion, "prediction model");
    v.value("unreliable_odometry_noise_scale", unreliable_odometry_noise_scale, "prediction deviations' factor after a degenerate odometry estimate", {.min = 1.0, .max = 100.0});
    v.group("gps", gps, "GPS weight and gate");
    v.value("altimeter_sigma_m", altimeter_sigma_m, "z spread drawn around surface + altimeter range [m]", positive<double>());
    v.value("altimeter_redraw_fraction", altimeter_redraw_fraction, "particles redrawn from the altimeter at resampling", {.min = 0.0, .max = 1.0});
    v.value("altimeter_disagreement_m", altimeter_disagreement_m, "cloud-to-altimeter z gap above which all particles are redrawn [m]", positive<double>());
    v.value("altimeter_disagreement_updates", altimeter_disagreement_updates, "resamplings in a row past that gap before all are redrawn", {.min = 1});
    v.value("altimeter_step_m", altimeter_step_m, "jump of the surface under the sensor between readings that skips a reading [m]", positive<double>());
    v.value("altimeter_gate_m", altimeter_gate_m, "converged: a particle the altimeter would move farther keeps its z [m]", positive<double>());
    v.value("altimeter_max_range_m", altimeter_max_range_m, "deepest surface searched below a particle [m]", positive<double>());
    v.value("compass_sigma_rad", compass_sigma_rad, "compass yaw sigma, covering its distortion [rad]", positive<double>());
    v.value("compass_redraw_fraction", compass_redraw_fraction, "particles redrawn from the compass at resampling", {.min = 0.0, .max = 1.0});
    v.value("ugv", ugv, "ground robot mode (tiny z dispersion)");
    v.value("ugv_n_z_m", ugv_n_z_m, "z deviation per update in UGV mode [m]", {.min = 0.0, .max = 1.0});
    v.value("body_check_height_m", body_check_height_m, "height above base_link tested for being inside a wall [m]", {.min = 0.0, .max = 2.0});
    v.value("min_range_m", min_range_m, "closer scan points are dropped [m]", {.min = 0.0});
    v.value("max_range_m", max_range_m, "farther scan points are dropped [m]", positive<double>());
    v.value("scan_voxel_m", scan_voxel_m, "voxel size of the scan thinning (0: none) [m]", {.min = 0.0});
    v.value("max_scan_points", max_scan_points, "points kept per scan", {.min = 1});
    v.value("converged_spread_m", converged_spread_m, "position spread below which the filter is converged [m]", positive<double>());
    v.value("converged_yaw_spread_rad", converged_yaw_spread_rad, "yaw spread below which the filter is converged [rad]", positive<double>());
    v.value("uncertain_score", uncertain_score, "best score below which the filter is uncertain", {.min = 0.0, .max = 1.0});
    v.value("lost_score", lost_score, "best score below which an update counts as lost", {.min = 0.0, .max = 1.0});
    v.value("lost_ratio", lost_ratio, "fraction of the converged best score below which an update counts as lost", {.min = 0.0, .max = 1.0});
    v.value("lost_updates", lost_updates, "lost updates in a row before the filter is lost", {.min = 1});
    v.value("relocalize_when_lost", relocalize_when_lost, "spread particles over the map when lost");
    v.value("global_particles", global_particles, "particles of a global (re-)localization", {.min = 1, .max = 10000000});
    v.choice("baseline", baseline, "filter variant", {"brigade", "mcl3d"});
    v.value("threads", threads, "weighting threads (0: default)", {.min = 0, .max = 1024});
    v.value("use_altimeter", use_altimeter, "feed the altimeter to the filter");
    v.value("use_compass", use_compass, "feed the compass yaw to the filter");
    v.value("use_gps", use_gps, "feed the GPS fixes to the filter");
    v.check(uncertain_score >= lost_score, "uncertain_score", "must be at least lost_score");
    v.check(max_range_m > min_range_m, "max_range_m", "must exceed min_range_m");
  }
};

}  // namespace brigade::localization
