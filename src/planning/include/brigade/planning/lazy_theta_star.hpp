#pragma once
// Lazy Theta* (Nash, Koenig and Tovey, AAAI 2010) on 8-connected 2D and 26-connected 3D grids,
// with the paper's two safety changes (DESIGN.md section 3):
//  (1) a link from p to s costs its length times (1 + C_w * mean c along it), where
//      c(d) = exp(-k * max(0, d - r)) is high near obstacles (d: clearance of the cells the link
//      runs through, exactly weighted by the length inside each);
//  (2) a vertex may take its grandparent as parent only within the maximum line-of-sight
//      distance LoS (Algorithm 1's SetVertex test read as: re-parent when there is NO line of
//      sight OR the distance exceeds LoS).
// With C_w = 0 and LoS = infinity it is plain Lazy Theta*: line of sight is checked lazily, once,
// when a vertex is expanded. With C_w > 0 a link's cost needs the walk along it; by default that
// walk is lazy too (an estimate from the link's end cells until the vertex is expanded, see
// `cost_evaluation`). Where UPO's implementation differs, see docs/planning.md.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/huge_page_allocator.hpp"
#include "brigade/core/params.hpp"
#include "brigade/map/nav_grid.hpp"
#include "brigade/planning/open_list.hpp"

namespace brigade::planning {

struct LazyThetaStarParams {
  double cost_weight = 0.0;  ///< C_w in [0, 1]: 0 is the original algorithm
  double max_los_m = std::numeric_limits<double>::infinity();  ///< LoS; infinity is the original
  double cost_decay_per_m = 1.0;   ///< k of c(d)
  double cost_radius_m = 0.0;      ///< r of c(d): clearance below this costs the most
  std::size_t max_expansions = 20'000'000;  ///< a search that needs more fails (no hang)
  /// Where path vertices sit: cell centres (robots on voxel maps, as UPO's planner) or, in 2D,
  /// cell corners (Theta*'s original grid points, which any-angle benchmarks use: optimal
  /// any-angle paths bend exactly at obstacle corners).
  std::string vertices = "centres";
  /// C_w > 0: "lazy" estimates a parent link's cost from its end cells and walks it once, when
  /// its vertex is expanded (as Lazy Theta* does with line of sight); "eager" walks every
  /// candidate link when it is generated (Theta*-like, several times slower, the same paths in
  /// most queries).
  std::string cost_evaluation = "lazy";
  void visit(ParamVisitor& v) {
    v.value("cost_weight", cost_weight, "C_w: weight of the obstacle cost", {.min = 0.0, .max = 100.0});
    v.value("max_los_m", max_los_m, "LoS: longest parent link [m] (.inf: unlimited)", positive<double>());
    v.value("cost_decay_per_m", cost_decay_per_m, "k: decay of the obstacle cost with clearance [1/m]", positive<double>());
    v.value("cost_radius_m", cost_radius_m, "r: clearance at and below which the cost is 1 [m]", {.min = 0.0});
    v.value("max_expansions", max_expansions, "expansions before giving up", {.min = std::size_t{1}});
    v.choice("vertices", vertices, "path vertices at cell centres or (2D) cell corners", {"centres", "corners"});
    v.choice("cost_evaluation", cost_evaluation, "when C_w > 0: lazy (checked on expansion) or eager link costs", {"lazy", "eager"});
  }
};

struct SearchStatistics {
  std::size_t expanded_nodes = 0;
  std::size_t los_checks = 0;
  double ms = 0.0;
};

struct GridPath {
  bool found = false;
  bool corners = false;                ///< vertices are grid points (cell corners), not cell centres
  std::string failure;                 ///< why not, when not found
  std::vector<Eigen::Vector3i> cells;  ///< vertices (cells, or grid points when `corners`), start first
  double length_cells = 0.0;           ///< Euclidean length in cells
  double cost_cells = 0.0;             ///< the search's cost (length plus obstacle cost)
  SearchStatistics stats;
};

class LazyThetaStar {
 public:
  /// The planner keeps a reference to `grid`; scratch arrays are reused across queries.
  LazyThetaStar(const map::NavGrid& grid, LazyThetaStarParams params);

  const LazyThetaStarParams& params() const { return params_; }
  /// A path on the inflated grid between two vertices (cells, or grid points in corner mode);
  /// both must be usable (a free cell; a grid point with a free cell around it).
  GridPath plan(const Eigen::Vector3i& start, const Eigen::Vector3i& goal);
  /// `endpoint`: a start or goal, which may also be a grid point between two diagonally touching
  /// blocked cells.
  bool vertexUsable(const Eigen::Vector3i& v, bool endpoint = false) const;

 private:
  /// One vertex's search state, packed so that a visit touches one cache line.
  struct Node {
    float g;
    std::uint32_t parent;
    std::uint32_t mark;  ///< query_ when seen, query_ + 1 when closed
  };
  double linkCost(const Eigen::Vector3i& from, const Eigen::Vector3i& to, bool& clear) const;
  bool moveAllowed(const Eigen::Vector3i& from, std::size_t move) const;
  bool visible(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const;
  Eigen::Vector3i cellOf(std::uint32_t i) const;
  bool seen(std::uint32_t i) const { return nodes_state_[i].mark >= query_; }
  bool closed(std::uint32_t i) const { return nodes_state_[i].mark == query_ + 1; }

  const map::NavGrid* grid_;
  LazyThetaStarParams params_;
  bool corners_ = false;
  map::GridGeometry nodes_;
  Eigen::Vector3i goal_ = Eigen::Vector3i::Zero();  ///< the grid of vertices: the cells, or the (n+1) x (m+1) grid points
  std::vector<Eigen::Vector3i> moves_;
  std::vector<std::vector<Eigen::Vector3i>> move_sides_;  ///< cells each move must not squeeze between
  std::vector<double> move_length_;
  std::vector<std::int64_t> move_offset_;                 ///< index offset of each move
  std::vector<std::vector<std::int64_t>> side_offsets_;   ///< index offsets of its side cells
  std::vector<float> cell_cost_;   ///< c(d) per cell (when C_w > 0)
  std::vector<Node, HugePageAllocator<Node>> nodes_state_;
  std::uint32_t query_ = 0;
  /// Keys: f in the high 32 bits and the complement of g in the low ones, so one integer
  /// comparison orders by f, then deeper first (positive floats order as their bits).
  OpenList open_;
};

/// The straight-line length of a path of vertices, in cells.
double pathLengthCells(const std::vector<Eigen::Vector3i>& cells);
/// True when every segment has line of sight on the grid's obstacles (`use_obstacles_only`: the
/// uninflated map) or on its inflated cells.
bool pathIsValid(const GridPath& path, const map::NavGrid& grid, bool use_obstacles_only);
/// The smallest clearance [m] over the cells the path runs through.
double pathMinClearance(const GridPath& path, const map::NavGrid& grid);
/// The path's vertices in the world.
std::vector<Eigen::Vector3d> pathPoints(const GridPath& path, const map::GridGeometry& geometry);

}  // namespace brigade::planning
