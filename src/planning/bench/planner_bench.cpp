// Planner timings: a local plan in the rolling window (the issue: <= 20 ms, >= 50 Hz), and the
// arena query of the issue (plain and safety-aware) when ../shared/data is there.
#include <cmath>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "brigade/core/random.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/map/nav_grid.hpp"
#include "brigade/planning/global_planner.hpp"
#include "brigade/planning/local_planner.hpp"

namespace {

using namespace brigade;

const std::filesystem::path kArena = std::filesystem::path(BRIGADE_SHARED_DATA) / "maps/mbzirc_challenge3.bt";

/// A LIDAR-like cloud of a building corner and a few boxes around a UAV at the origin, 2 m up.
msgs::PointCloud scene() {
  msgs::PointCloud c;
  auto rng = RandomStream(3).at(0);
  auto face = [&](Eigen::Vector3f lo, Eigen::Vector3f hi, int n) {
    for (int i = 0; i < n; ++i)
      c.points.emplace_back(lo.x() + (hi.x() - lo.x()) * static_cast<float>(rng.uniform()),
                            lo.y() + (hi.y() - lo.y()) * static_cast<float>(rng.uniform()),
                            lo.z() + (hi.z() - lo.z()) * static_cast<float>(rng.uniform()));
  };
  face({3.0f, -6.0f, -2.0f}, {3.0f, 1.0f, 4.0f}, 6000);   // a wall ahead with a gap above y = 1
  face({3.0f, 1.0f, -2.0f}, {9.0f, 1.0f, 4.0f}, 4000);
  face({-6.0f, -6.0f, -2.0f}, {6.0f, 6.0f, -2.0f}, 8000); // the ground
  for (int b = 0; b < 6; ++b) {
    const float x = static_cast<float>(rng.uniform(-5, 5)), y = static_cast<float>(rng.uniform(-5, 5));
    face({x, y, -2.0f}, {x + 0.8f, y + 0.8f, 0.0f}, 300);
  }
  return c;
}

void BM_LocalPlanUav(benchmark::State& state) {
  planning::LocalPlannerParams p;
  planning::LocalPlanner local(p, nullptr);
  const auto cloud = scene();
  for (int k = 0; k < 3; ++k) local.addCloud(cloud, Pose3::Identity());
  const std::vector<Eigen::Vector3d> global{{0, 0, 0}, {5, 3, 0.5}, {20, 3, 0.5}};
  double build = 0, search = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    const auto plan = local.plan({0, 0, 0}, global);
    build += plan.build_ms;
    search += plan.stats.ms;
    found += plan.found;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["build_ms"] = build / n;
  state.counters["search_ms"] = search / n;
  state.counters["found"] = static_cast<double>(found) / n;
}
BENCHMARK(BM_LocalPlanUav)->Unit(benchmark::kMillisecond)->UseRealTime();

void arenaQuery(benchmark::State& state, double cw, double los) {
  if (!std::filesystem::exists(kArena)) {
    state.SkipWithError("../shared/data/maps/mbzirc_challenge3.bt is absent");
    return;
  }
  static const auto grid = map::navGridFromVoxels(map::voxelGridFromOctomap(io::readOctomap(kArena)),
                                                  map::NavGridParams{.inflation_m = 0.2, .unknown_is_obstacle = false});
  planning::GlobalPlannerParams p;
  p.search.cost_weight = cw;
  p.search.max_los_m = los;
  p.search.cost_radius_m = 0.2;
  planning::GlobalPlanner planner(grid, p);
  planning::PlannedPath r = planner.plan({-20, -10, 3}, {25, 15, 12});  // builds the reachability labels, untimed
  for (auto _ : state) r = planner.plan({-20, -10, 3}, {25, 15, 12});
  state.counters["length_m"] = r.length_m;
  state.counters["expanded"] = static_cast<double>(r.stats.expanded_nodes);
  state.counters["min_clearance_m"] = r.min_clearance_m;
}
void BM_ArenaPlain(benchmark::State& state) { arenaQuery(state, 0.0, std::numeric_limits<double>::infinity()); }
void BM_ArenaSafety(benchmark::State& state) { arenaQuery(state, 0.3, 2.0); }
BENCHMARK(BM_ArenaPlain)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_ArenaSafety)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
