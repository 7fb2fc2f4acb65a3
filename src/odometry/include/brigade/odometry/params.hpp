#pragma once
// Parameters of the LIDAR odometry, with A-LOAM's values (DESIGN.md section 3) as defaults.
// Every field is documented where it is declared, in visit().

#include "brigade/core/params.hpp"

namespace brigade::odometry {

/// Feature extraction per ring (LOAM's scanRegistration).
struct FeatureParams {
  int curvature_half_window = 5;        ///< neighbours on each side for the curvature
  int sectors = 6;                      ///< equal parts of each ring, picked independently
  int sharp_per_sector = 2;             ///< edge points used as queries
  int less_sharp_per_sector = 20;       ///< edge points kept as targets (sharp included)
  int flat_per_sector = 4;              ///< plane points used as queries
  double edge_curvature = 0.1;          ///< above: edge candidate, below: plane candidate
  double less_flat_voxel_m = 0.2;       ///< less-flat points are voxelised at this size
  double min_range_m = 0.5;             ///< closer returns are the robot itself
  double max_range_m = 120.0;
  double neighbour_gap_sq_m2 = 0.05;    ///< a picked point's neighbours further than this stay pickable
  double occlusion_depth_jump = 0.1;    ///< LOAM: relative depth jump that marks an occluded edge
  double parallel_beam_factor = 0.0002; ///< LOAM: neighbours further than this x range^2 -> beam grazes the surface
  int max_column_gap = 2;               ///< a curvature window may skip at most this many columns (no returns)
  /// An edge candidate whose neighbourhood over the adjacent rings is a plane is range noise,
  /// not an edge: smallest over middle eigenvalue of that patch below this rejects it. (At
  /// 2048 columns the +-5 window spans a few centimetres, so 1.5 cm of range noise alone passes
  /// the curvature test on smooth surfaces; such false edges line up along the rings and, matched
  /// to earlier rings' false edges, pull a climbing UAV's pitch and height.)
  double edge_planarity = 0.05;
  void visit(ParamVisitor& v);
};

/// Scan-to-scan odometry (LOAM's laserOdometry).
struct ScanToScanParams {
  int iterations = 2;              ///< correspondence searches
  int solver_iterations = 4;       ///< Ceres iterations per search
  double huber_m = 0.1;            ///< robust loss scale
  double max_match_sq_m2 = 25.0;   ///< squared distance to the nearest target point
  double nearby_rings = 2.5;       ///< second line/plane point from rings this close
  void visit(ParamVisitor& v);
};

/// Scan-to-map refinement (LOAM's laserMapping) on a voxelised local feature map.
struct MappingParams {
  double corner_voxel_m = 0.2;      ///< line resolution: the edge map's voxel
  double surf_voxel_m = 0.4;        ///< plane resolution: the plane map's voxel
  int neighbours = 10;              ///< nearest map points per query (A-LOAM: 5; more span several rings, so planes are planes)
  double max_neighbour_sq_m2 = 1.0; ///< the farthest of them must be closer than this
  double line_eigen_ratio = 3.0;    ///< largest over second eigenvalue for a line
  double plane_residual_m = 0.2;    ///< every neighbour this close to the fitted plane
  double plane_min_spread = 0.35;    ///< second over largest eigenvalue: the neighbours span a surface, not a line
  int iterations = 2;
  int solver_iterations = 4;
  double huber_m = 0.1;
  double map_radius_m = 80.0;       ///< map points beyond this from the robot are dropped (bounded memory)
  int max_corner_queries = 800;     ///< edge queries per scan (evenly subsampled beyond)
  int max_surf_queries = 1500;      ///< plane queries per scan
  double rebuild_fraction = 0.15;   ///< rebuild the map's main KD-tree when recent points exceed this share
  void visit(ParamVisitor& v);
};

/// When the geometry does not constrain the pose (LOAM's degeneracy: Zhang et al., ICRA 2016).
struct DegeneracyParams {
  int min_features = 30;                 ///< fewer plane + edge matches: no measurement at all
  double min_translation_support = 15.0; ///< smallest eigenvalue of sum n n^T over matches (hall: 36+, corridor: 4)
  double min_rotation_support = 100.0;   ///< smallest eigenvalue of the rotation block [m^2] (hall: 4000+, corridor: 270)
  void visit(ParamVisitor& v);
};

struct OdometryParams {
  FeatureParams features;
  ScanToScanParams scan_to_scan;
  MappingParams mapping;
  DegeneracyParams degeneracy;
  bool deskew = true;               ///< undo the motion within a sweep (A-LOAM leaves it off)
  double imu_prior_weight = 2.0;    ///< weight of the IMU's gravity direction in scan-to-map (0: off)
  void visit(ParamVisitor& v);
};

}  // namespace brigade::odometry
