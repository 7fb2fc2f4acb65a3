#include "brigade/odometry/params.hpp"

namespace brigade::odometry {

void FeatureParams::visit(ParamVisitor& v) {
  v.value("curvature_half_window", curvature_half_window, "neighbours on each side for the curvature", {.min = 1, .max = 20});
  v.value("sectors", sectors, "sectors per ring, each picked independently", {.min = 1, .max = 64});
  v.value("sharp_per_sector", sharp_per_sector, "sharp edge points per sector (queries)", {.min = 0, .max = 100});
  v.value("less_sharp_per_sector", less_sharp_per_sector, "less-sharp edge points per sector (targets)", {.min = 0, .max = 1000});
  v.value("flat_per_sector", flat_per_sector, "flat points per sector (queries)", {.min = 0, .max = 100});
  v.value("edge_curvature", edge_curvature, "curvature above which a point is an edge candidate", positive<double>());
  v.value("less_flat_voxel_m", less_flat_voxel_m, "voxel of the less-flat points [m]", positive<double>());
  v.value("min_range_m", min_range_m, "closer returns are dropped [m]", {.min = 0.0});
  v.value("max_range_m", max_range_m, "farther returns are dropped [m]", positive<double>());
  v.value("neighbour_gap_sq_m2", neighbour_gap_sq_m2, "squared gap past which neighbours of a pick stay pickable [m^2]", positive<double>());
  v.value("occlusion_depth_jump", occlusion_depth_jump, "relative depth jump marking an occlusion edge", positive<double>());
  v.value("parallel_beam_factor", parallel_beam_factor, "neighbour gap over range^2 marking a grazing beam", positive<double>());
  v.value("max_column_gap", max_column_gap, "columns without return a curvature window may span", {.min = 0, .max = 64});
  v.value("edge_planarity", edge_planarity, "edge candidates on a planar patch across rings are rejected (0: off)",
          {.min = 0.0, .max = 1.0});
  v.check(sharp_per_sector <= less_sharp_per_sector, "sharp_per_sector", "must not exceed less_sharp_per_sector");
  v.check(max_range_m > min_range_m, "max_range_m", "must be above min_range_m");
}

void ScanToScanParams::visit(ParamVisitor& v) {
  v.value("iterations", iterations, "correspondence searches per scan", {.min = 1, .max = 10});
  v.value("solver_iterations", solver_iterations, "Ceres iterations per search", {.min = 1, .max = 50});
  v.value("huber_m", huber_m, "Huber loss scale [m]", positive<double>());
  v.value("max_match_sq_m2", max_match_sq_m2, "squared distance to the nearest target point [m^2]", positive<double>());
  v.value("nearby_rings", nearby_rings, "rings searched for the second line or plane point", positive<double>());
}

void MappingParams::visit(ParamVisitor& v) {
  v.value("corner_voxel_m", corner_voxel_m, "edge map voxel (line resolution) [m]", positive<double>());
  v.value("surf_voxel_m", surf_voxel_m, "plane map voxel (plane resolution) [m]", positive<double>());
  v.value("neighbours", neighbours, "nearest map points per query", {.min = 3, .max = 20});
  v.value("max_neighbour_sq_m2", max_neighbour_sq_m2, "squared distance bound of the farthest neighbour [m^2]", positive<double>());
  v.value("line_eigen_ratio", line_eigen_ratio, "largest over second covariance eigenvalue for a line", {.min = 1.0});
  v.value("plane_min_spread", plane_min_spread, "second over largest eigenvalue of a plane's neighbours", {.min = 0.0, .max = 1.0});
  v.value("plane_residual_m", plane_residual_m, "bound on every neighbour's distance to the fitted plane [m]", positive<double>());
  v.value("iterations", iterations, "correspondence searches per scan", {.min = 1, .max = 10});
  v.value("solver_iterations", solver_iterations, "Ceres iterations per search", {.min = 1, .max = 50});
  v.value("huber_m", huber_m, "Huber loss scale [m]", positive<double>());
  v.value("map_radius_m", map_radius_m, "map points farther from the robot are dropped [m]", positive<double>());
  v.value("max_corner_queries", max_corner_queries, "edge queries per scan", {.min = 10});
  v.value("max_surf_queries", max_surf_queries, "plane queries per scan", {.min = 10});
  v.value("rebuild_fraction", rebuild_fraction, "share of recent points that triggers a KD-tree rebuild", {.min = 0.0, .max = 1.0});
}

void DegeneracyParams::visit(ParamVisitor& v) {
  v.value("min_features", min_features, "matches below which a scan measures nothing", {.min = 0});
  v.value("min_translation_support", min_translation_support, "smallest eigenvalue of sum n n^T", {.min = 0.0});
  v.value("min_rotation_support", min_rotation_support, "smallest eigenvalue of the rotation block [m^2]", {.min = 0.0});
}

void OdometryParams::visit(ParamVisitor& v) {
  v.group("features", features, "feature extraction per ring");
  v.group("scan_to_scan", scan_to_scan, "scan-to-scan odometry");
  v.group("mapping", mapping, "scan-to-map refinement");
  v.group("degeneracy", degeneracy, "when the geometry leaves a direction unconstrained");
  v.value("deskew", deskew, "undo the motion within a sweep");
  v.value("imu_prior_weight", imu_prior_weight, "weight of the IMU gravity direction (0: off)", {.min = 0.0});
}

}  // namespace brigade::odometry
