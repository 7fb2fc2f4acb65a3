#include <cmath>
#include <numeric>
#include <queue>

#include <gtest/gtest.h>

#include "brigade/core/random.hpp"
#include "brigade/planning/lazy_theta_star.hpp"
#include "brigade/planning/line_of_sight.hpp"

namespace brigade::planning {
namespace {

/// A grid from rows of '.' (free) and '#' (blocked); row 0 is y = 0.
map::NavGrid gridOf(const std::vector<std::string>& rows, double resolution = 1.0, double inflation = 0.0) {
  map::GridGeometry g;
  g.resolution = resolution;
  g.size = Eigen::Vector3i(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), 1);
  std::vector<std::uint8_t> blocked(g.cellCount());
  for (int y = 0; y < g.size.y(); ++y)
    for (int x = 0; x < g.size.x(); ++x) blocked[g.indexOf({x, y, 0})] = rows[y][x] == '#';
  return map::NavGrid(g, blocked, map::NavGridParams{.inflation_m = inflation, .unknown_is_obstacle = false});
}

CellMask maskOf(const map::NavGrid& g) { return {g.blockedMask().data(), g.geometry().size}; }

TEST(LineOfSight, CornerRules) {
  const auto g = gridOf({
      "....",
      ".#..",
      "..#.",
      "....",
  });
  const CellMask m = maskOf(g);
  // (1,2) -> (2,1) passes exactly the corner where (1,1) and (2,2) touch diagonally: a squeeze.
  EXPECT_FALSE(lineOfSight(m, {0, 3, 0}, {3, 0, 0}));
  // Grazing a single blocked cell's corner is allowed: (0,0) -> (2,2)? blocked target; use (0,2) -> (1,3)... 
  EXPECT_TRUE(lineOfSight(m, {0, 0, 0}, {3, 0, 0}));   // along a free row
  EXPECT_FALSE(lineOfSight(m, {0, 1, 0}, {3, 1, 0}));  // through (1,1)
  EXPECT_TRUE(lineOfSight(m, {0, 2, 0}, {1, 3, 0}));   // diagonal beside (1,1)'s corner? no: touches (0,2)-(1,3) corner, both free
  const auto one = gridOf({
      "...",
      ".#.",
      "...",
  });
  // The diagonal from (0,0) to (2,2) would pass through (1,1)'s interior.
  EXPECT_FALSE(lineOfSight(maskOf(one), {0, 0, 0}, {2, 2, 0}));
  // (0,1) -> (1,2): through the corner of (1,1) with (0,2) free: grazing, allowed.
  EXPECT_TRUE(lineOfSight(maskOf(one), {0, 1, 0}, {1, 2, 0}));
  // Shallow lines: from (0,0) to (2,1) crosses x = 1 at y = 0.5 (inside row 0), then enters (1,1)? it
  // passes y = 1 at x = 1.5: cells (0,0), (1,0), (1,1) blocked.
  EXPECT_FALSE(lineOfSight(maskOf(one), {0, 0, 0}, {2, 1, 0}));
  EXPECT_TRUE(lineOfSight(maskOf(one), {0, 0, 0}, {2, 0, 0}));
}

TEST(LineOfSight, ThreeDimensionalEdgesAndVertices) {
  map::GridGeometry geo;
  geo.size = {3, 3, 3};
  std::vector<std::uint8_t> b(geo.cellCount(), 0);
  // Two cells touching along the z-parallel edge at x = 1, y = 1 in layer z = 0.
  b[geo.indexOf({1, 0, 0})] = 1;
  b[geo.indexOf({0, 1, 0})] = 1;
  const CellMask m{b.data(), geo.size};
  EXPECT_FALSE(lineOfSight(m, {0, 0, 0}, {1, 1, 0}));  // squeezes along that edge
  b[geo.indexOf({0, 1, 0})] = 0;
  EXPECT_TRUE(lineOfSight(m, {0, 0, 0}, {1, 1, 0}));   // one side free: grazes
  // Through a vertex every one of the six cells around it must be free.
  EXPECT_FALSE(lineOfSight(m, {0, 0, 0}, {1, 1, 1}));
  b[geo.indexOf({1, 0, 0})] = 0;
  EXPECT_TRUE(lineOfSight(m, {0, 0, 0}, {2, 2, 2}));
}

TEST(LineOfSight, FractionsSumToOne) {
  const auto g = gridOf(std::vector<std::string>(12, std::string(17, '.')));
  double sum = 0;
  int cells = 0;
  EXPECT_TRUE(walkSegment(maskOf(g), {0, 0, 0}, {16, 11, 0}, [&](std::size_t, double f) { sum += f, ++cells; }));
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(cells, 16 + 11 + 1);  // |dx| + |dy| + 1 cells: no corner crossings, as gcd(16, 11) = 1
}

/// Dijkstra over the visibility graph of every usable vertex (with the same line of sight): the
/// shortest path whose bends are at vertices, which Lazy Theta* approximates.
double visibilityGraphOptimum(const map::NavGrid& g, const LazyThetaStar& planner, bool corners, const Eigen::Vector3i& s,
                              const Eigen::Vector3i& t) {
  std::vector<Eigen::Vector3i> nodes;
  const int extra = corners ? 1 : 0;
  for (int y = 0; y < g.geometry().size.y() + extra; ++y)
    for (int x = 0; x < g.geometry().size.x() + extra; ++x) {
      const Eigen::Vector3i v(x, y, 0);
      if (planner.vertexUsable(v, v == s || v == t)) nodes.push_back(v);
    }
  const CellMask m = maskOf(g);
  auto visible = [&](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return corners ? walkCornerSegment2D(m, a, b, [](std::size_t, double) {}) : lineOfSight(m, a, b);
  };
  std::vector<double> dist(nodes.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> done(nodes.size(), false);
  std::size_t si = 0, ti = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i] == s) si = i;
    if (nodes[i] == t) ti = i;
  }
  dist[si] = 0;
  for (;;) {
    std::size_t u = nodes.size();
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (!done[i] && (u == nodes.size() || dist[i] < dist[u])) u = i;
    if (u == nodes.size() || !std::isfinite(dist[u])) return std::numeric_limits<double>::infinity();
    if (u == ti) return dist[u];
    done[u] = true;
    for (std::size_t v = 0; v < nodes.size(); ++v) {
      if (done[v]) continue;
      const double d = dist[u] + (nodes[v] - nodes[u]).cast<double>().norm();
      if (d < dist[v] && visible(nodes[u], nodes[v])) dist[v] = d;
    }
  }
}

/// Worst ratio of Lazy Theta* to the visibility-graph optimum over random 16 x 16 maps.
double worstRatioOnRandomMaps(const std::string& vertices, int maps, double density) {
  double worst = 1.0;
  int compared = 0;
  for (int trial = 0; trial < maps; ++trial) {
    auto rng = RandomStream(42).at(static_cast<std::uint64_t>(trial));
    std::vector<std::string> rows(16, std::string(16, '.'));
    for (auto& r : rows)
      for (auto& c : r) c = rng.bernoulli(density) ? '#' : '.';
    rows[0][0] = rows[15][15] = '.';
    const auto g = gridOf(rows);
    LazyThetaStarParams p;
    p.vertices = vertices;
    LazyThetaStar planner(g, p);
    const Eigen::Vector3i s(0, 0, 0), t = vertices == "corners" ? Eigen::Vector3i(16, 16, 0) : Eigen::Vector3i(15, 15, 0);
    const auto path = planner.plan(s, t);
    const double best = visibilityGraphOptimum(g, planner, vertices == "corners", s, t);
    EXPECT_EQ(path.found, std::isfinite(best)) << trial;
    if (!path.found) continue;
    EXPECT_TRUE(pathIsValid(path, g, true)) << trial;
    EXPECT_GE(path.length_cells, best - 1e-9) << trial;  // never shorter than the optimum
    worst = std::max(worst, path.length_cells / best);
    ++compared;
  }
  EXPECT_GE(compared, maps / 2);
  return worst;
}

TEST(LazyThetaStar, OnCornersWithinTwoPercentOfTheVisibilityGraphOptimum) {
  const double worst = worstRatioOnRandomMaps("corners", 40, 0.25);
  EXPECT_LE(worst, 1.02);
  RecordProperty("worst_ratio", std::to_string(worst));
}

TEST(LazyThetaStar, OnCentresNeverBelowTheOptimumAndCloseToIt) {
  // With vertices at cell centres the optimum bends half a cell away from obstacle corners, and
  // Lazy Theta*'s shortcuts through its parent miss a few of those bends: measured worst 1.036
  // over these maps, so the bound here is 1.04 (see docs/planning.md).
  const double worst = worstRatioOnRandomMaps("centres", 40, 0.25);
  EXPECT_LE(worst, 1.04);
  RecordProperty("worst_ratio", std::to_string(worst));
}

TEST(LazyThetaStar, OpenGroundGivesTheStraightLine) {
  const auto g = gridOf(std::vector<std::string>(40, std::string(60, '.')));
  LazyThetaStar planner(g, {});
  const auto path = planner.plan({2, 3, 0}, {55, 31, 0});
  ASSERT_TRUE(path.found);
  EXPECT_EQ(path.cells.size(), 2u);
  EXPECT_NEAR(path.length_cells, std::hypot(53.0, 28.0), 1e-9);
}

TEST(LazyThetaStar, MaxLineOfSightLimitsEverySegment) {
  const auto g = gridOf(std::vector<std::string>(40, std::string(60, '.')));
  LazyThetaStarParams p;
  p.max_los_m = 5.0;
  LazyThetaStar planner(g, p);
  const auto path = planner.plan({2, 3, 0}, {55, 31, 0});
  ASSERT_TRUE(path.found);
  for (std::size_t i = 1; i < path.cells.size(); ++i) EXPECT_LE((path.cells[i] - path.cells[i - 1]).cast<double>().norm(), 5.0 + 1e-9);
  EXPECT_GT(path.cells.size(), 12u);
}

TEST(LazyThetaStar, ObstacleCostWidensTheClearance) {
  // A 4 m wall 0.6 m beside the straight line from start to goal (0.2 m cells): the plain path
  // runs straight past it; the cost-aware one bows away, a little longer.
  std::vector<std::string> rows(30, std::string(60, '.'));
  for (int x = 20; x < 40; ++x) rows[10][x] = '#';
  const auto g = gridOf(rows, 0.2);
  LazyThetaStar plain(g, {});
  LazyThetaStarParams safe;
  safe.cost_weight = 0.5;
  safe.max_los_m = 1.5;
  LazyThetaStar careful(g, safe);
  const auto a = plain.plan({2, 13, 0}, {57, 13, 0});
  const auto b = careful.plan({2, 13, 0}, {57, 13, 0});
  ASSERT_TRUE(a.found && b.found);
  EXPECT_NEAR(pathMinClearance(a, g), 0.6, 1e-6);
  EXPECT_GT(pathMinClearance(b, g), 0.9);
  EXPECT_GT(b.length_cells, a.length_cells);
  EXPECT_LT(b.length_cells, 1.1 * a.length_cells);
  EXPECT_TRUE(pathIsValid(b, g, true));
  for (std::size_t i = 1; i < b.cells.size(); ++i) EXPECT_LE((b.cells[i] - b.cells[i - 1]).cast<double>().norm() * 0.2, 1.5 + 1e-9);
}

TEST(LazyThetaStar, NoPathFailsClearlyAndBlockedEndsAreRefused) {
  const auto g = gridOf({
      "..#..",
      "..#..",
      "..#..",
  });
  LazyThetaStar planner(g, {});
  const auto none = planner.plan({0, 0, 0}, {4, 2, 0});
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.failure.find("no path"), std::string::npos);
  EXPECT_LE(none.stats.expanded_nodes, 6u);
  const auto inside = planner.plan({2, 1, 0}, {4, 2, 0});
  EXPECT_FALSE(inside.found);
  EXPECT_NE(inside.failure.find("start cell (2, 1, 0) is blocked"), std::string::npos);
  LazyThetaStarParams bounded;
  bounded.max_expansions = 3;
  const auto big = gridOf(std::vector<std::string>(30, std::string(30, '.')));
  LazyThetaStar tight(big, bounded);
  const auto cut = tight.plan({0, 0, 0}, {29, 29, 0});
  if (!cut.found) {
    EXPECT_NE(cut.failure.find("max_expansions"), std::string::npos);
  }
}

TEST(LazyThetaStar, InflationBlocksCellsNearObstacles) {
  const auto g = gridOf({
      ".....",
      ".....",
      "..#..",
      ".....",
      ".....",
  }, 1.0, 1.0);
  EXPECT_TRUE(g.blocked({2, 1, 0}));   // face neighbour at 1 cell
  EXPECT_FALSE(g.blocked({1, 1, 0}));  // diagonal at 1.41 cells
  EXPECT_TRUE(g.obstacle({2, 2, 0}));
  EXPECT_FALSE(g.obstacle({2, 1, 0}));
}

}  // namespace
}  // namespace brigade::planning

namespace brigade::planning {
namespace {

/// The rule checked the slow way: sample the open segment finely; every sample off the grid
/// lines must be in a free cell, samples on a grid line need a free cell on one side.
bool sampledCornerVisibility(const map::NavGrid& g, const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  const CellMask m = maskOf(g);
  const int n = 20000;
  for (int k = 1; k < n; ++k) {
    const double t = (k + 0.37) / (n + 1.0);
    const double x = a.x() + t * (b.x() - a.x()), y = a.y() + t * (b.y() - a.y());
    const bool on_x = std::abs(x - std::round(x)) < 1e-9, on_y = std::abs(y - std::round(y)) < 1e-9;
    if (on_x && on_y) continue;  // a grid point: not sampled
    if (on_x) {
      const int xi = static_cast<int>(std::round(x)), yi = static_cast<int>(std::floor(y));
      if (m.isBlocked({xi - 1, yi, 0}) && m.isBlocked({xi, yi, 0})) return false;
    } else if (on_y) {
      const int yi = static_cast<int>(std::round(y)), xi = static_cast<int>(std::floor(x));
      if (m.isBlocked({xi, yi - 1, 0}) && m.isBlocked({xi, yi, 0})) return false;
    } else if (m.isBlocked({static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y)), 0})) {
      return false;
    }
  }
  return true;
}

TEST(LineOfSight, CornerSegmentsAgreeWithDenseSampling) {
  int disagreements = 0, checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    auto rng = RandomStream(9).at(static_cast<std::uint64_t>(trial));
    std::vector<std::string> rows(12, std::string(12, '.'));
    for (auto& r : rows)
      for (auto& c : r) c = rng.bernoulli(0.2) ? '#' : '.';
    const auto g = gridOf(rows);
    for (int q = 0; q < 30; ++q) {
      const Eigen::Vector3i a(static_cast<int>(rng.below(13)), static_cast<int>(rng.below(13)), 0);
      const Eigen::Vector3i b(static_cast<int>(rng.below(13)), static_cast<int>(rng.below(13)), 0);
      if (a == b) continue;
      const bool fast = walkCornerSegment2D(maskOf(g), a, b, [](std::size_t, double) {});
      bool slow = sampledCornerVisibility(g, a, b);
      // Grid points inside the segment: the squeeze rule (not sampled above).
      const int steps = std::gcd(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
      const Eigen::Vector3i unit = (b - a) / steps;
      // Interior grid points: no passing between two blocked cells that touch diagonally there.
      for (int s = 1; s < steps && slow; ++s) {
        const Eigen::Vector3i p = a + s * unit;
        const CellMask m = maskOf(g);
        auto cell = [&](int ox, int oy) { return m.isBlocked({p.x() + ox, p.y() + oy, 0}); };
        // The four cells around p: (-1,-1) (0,-1) (-1,0) (0,0); the two diagonal pairs.
        const bool pair_a = cell(-1, -1) && cell(0, 0), pair_b = cell(0, -1) && cell(-1, 0);
        if (unit.x() != 0 && unit.y() != 0) {
          // Crossing diagonally: blocked when the pair beside the step is blocked.
          if ((unit.x() > 0) == (unit.y() > 0) ? pair_b : pair_a) slow = false;
        } else if (pair_a || pair_b) {
          slow = false;  // along a grid line, either diagonal pair seals the point
        }
      }
      disagreements += fast != slow;
      ++checked;
    }
  }
  EXPECT_EQ(disagreements, 0) << "of " << checked;
}

}  // namespace
}  // namespace brigade::planning
