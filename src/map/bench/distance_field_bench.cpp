// Kernel benchmarks of the map module. The figure to reach: the distance field of the arena map
// (mbzirc_challenge3.bt, about 9 M cells at 0.2 m) in under 2 s on one core.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "brigade/io/octomap_io.hpp"
#include "brigade/map/distance_field.hpp"

namespace {

const std::filesystem::path kArena = std::filesystem::path(BRIGADE_SHARED_DATA) / "maps/mbzirc_challenge3.bt";

void BM_DistanceFieldArena(benchmark::State& state) {
  if (!std::filesystem::exists(kArena)) {
    state.SkipWithError("../shared/data/maps/mbzirc_challenge3.bt is absent");
    return;
  }
  const auto grid = brigade::map::voxelGridFromOctomap(brigade::io::readOctomap(kArena));
  for (auto _ : state) {
    auto field = brigade::map::computeDistanceField(grid);
    benchmark::DoNotOptimize(field.values().data());
  }
  state.counters["cells"] = static_cast<double>(grid.geometry().cellCount());
  state.counters["cells_per_s"] = benchmark::Counter(static_cast<double>(grid.geometry().cellCount()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DistanceFieldArena)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_DistanceFieldRandom(benchmark::State& state) {
  brigade::map::GridGeometry g;
  g.resolution = 0.2;
  g.size = Eigen::Vector3i::Constant(static_cast<int>(state.range(0)));
  brigade::map::VoxelGrid grid(g);
  for (std::size_t i = 0; i < g.cellCount(); i += 97) grid.set(g.cellAt(i), brigade::map::CellState::Occupied);
  for (auto _ : state) {
    auto field = brigade::map::computeDistanceField(grid);
    benchmark::DoNotOptimize(field.values().data());
  }
  state.counters["cells_per_s"] = benchmark::Counter(static_cast<double>(g.cellCount()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DistanceFieldRandom)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
