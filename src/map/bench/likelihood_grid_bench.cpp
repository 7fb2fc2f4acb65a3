// Likelihood grid kernels: the build from the real indoor map (0.05 m, about 30 M cells) and the
// raw lookup rate on points spread the way one scan seen from nearby particles spreads them.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "brigade/core/random.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/map/likelihood_grid.hpp"

namespace {

const std::filesystem::path kIndoor = std::filesystem::path(BRIGADE_SHARED_DATA) / "maps/amcl3d_indoor.bt";

void BM_LikelihoodBuildIndoor(benchmark::State& state) {
  if (!std::filesystem::exists(kIndoor)) {
    state.SkipWithError("../shared/data/maps/amcl3d_indoor.bt is absent");
    return;
  }
  const auto grid = brigade::map::voxelGridFromOctomap(brigade::io::readOctomap(kIndoor));
  for (auto _ : state) {
    auto lg = brigade::map::LikelihoodGrid::build(grid, 0.05);
    benchmark::DoNotOptimize(lg.storage().data());
  }
  state.counters["cells"] = static_cast<double>(grid.geometry().cellCount());
}
BENCHMARK(BM_LikelihoodBuildIndoor)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LikelihoodLookup(benchmark::State& state) {
  brigade::map::GridGeometry g;
  g.resolution = 0.05;
  g.size = {400, 400, 120};
  brigade::map::VoxelGrid grid(g);
  for (std::size_t i = 0; i < g.cellCount(); i += 1013) grid.set(g.cellAt(i), brigade::map::CellState::Occupied);
  const auto lg = brigade::map::LikelihoodGrid::build(grid, 0.05);
  auto rng = brigade::RandomStream(1).child("bench").at(0);
  std::vector<Eigen::Vector3f> pts(2000);
  for (auto& p : pts) p = Eigen::Vector3f(rng.uniform(1, 19), rng.uniform(1, 19), rng.uniform(0.5, 5.5));
  for (auto _ : state) {
    std::uint64_t sum = 0;
    for (int k = 0; k < 100; ++k) {
      const float dx = 0.01f * static_cast<float>(k);
      for (const auto& p : pts) sum += lg.lookup(p.x() + dx, p.y() - dx, p.z());
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 100 * static_cast<std::int64_t>(pts.size()));
}
BENCHMARK(BM_LikelihoodLookup)->Unit(benchmark::kMicrosecond);

}  // namespace
