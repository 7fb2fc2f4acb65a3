// One filter update (predict, weigh, resample) with 1000 particles and a 2,000-point scan on one
// thread; the figure to reach is 10 ms. On the real indoor map (0.05 m cells, a 62 MB grid, so
// the cache behaviour is the real one) with the real OS-1 scan, and on a synthetic room.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "../test/scene.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/io/pose_array_scan.hpp"
#include "brigade/localization/localizer.hpp"

namespace {

using namespace brigade;
using namespace brigade::localization;

const std::filesystem::path kData(BRIGADE_SHARED_DATA);

void runUpdates(benchmark::State& state, const map::VoxelGrid& grid, const map::LikelihoodGrid& lk,
                const msgs::PointCloud& cloud, const Pose4& around, double sigma) {
  LocalizerParams p;
  p.sigma_m = sigma;
  p.particles = 1000;
  p.max_scan_points = 2000;
  p.scan_voxel_m = 0.05;
  p.threads = static_cast<int>(state.range(0));
  Localizer loc(grid, lk, p, RandomStream(1));
  loc.initialize(around, {0.3, 0.3, 0.1, 0.1});
  const auto scan = prepareScan(cloud, 0, 0, p);
  for (auto _ : state) {
    loc.predict(0.2, 0.0, 0.0, 0.0);
    loc.predict(-0.2, 0.0, 0.0, 0.0);
    loc.weigh(scan);
    loc.combineWeights(std::nullopt, 1.0, 0.0);
    loc.resample(0, std::nullopt, around.yaw);
  }
  state.counters["points"] = static_cast<double>(scan.size());
  state.counters["particles"] = static_cast<double>(loc.size());
}

void BM_UpdateIndoorRealScan(benchmark::State& state) {
  const auto map_file = kData / "maps/amcl3d_indoor.bt";
  const auto scan_file = kData / "scans/amcl3d_scan_posearray.bin";
  if (!std::filesystem::exists(map_file) || !std::filesystem::exists(scan_file)) {
    state.SkipWithError("../shared/data (amcl3d_indoor.bt, amcl3d_scan_posearray.bin) is absent");
    return;
  }
  static const auto grid = map::voxelGridFromOctomap(io::readOctomap(map_file));
  static const auto lk = map::LikelihoodGrid::build(grid, 0.05);
  static const auto cloud = io::readPoseArrayScan(scan_file);
  runUpdates(state, grid, lk, cloud, {2.6, 1.4, 1.1, 0.19}, 0.05);
}
BENCHMARK(BM_UpdateIndoorRealScan)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_UpdateSyntheticRoom(benchmark::State& state) {
  static const auto grid = test::room();
  static const auto lk = map::LikelihoodGrid::build(grid, 0.1);
  static const auto cloud = test::scanFrom(grid, 5, 3, 1.5, 0.3, 512);
  runUpdates(state, grid, lk, cloud, {5, 3, 1.5, 0.3}, 0.1);
}
BENCHMARK(BM_UpdateSyntheticRoom)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The weighting alone, for a cloud of the given spread (cm and centiradians): how much of an
// update is the grid's memory traffic.
void BM_WeighIndoorBySpread(benchmark::State& state) {
  const auto map_file = kData / "maps/amcl3d_indoor.bt";
  const auto scan_file = kData / "scans/amcl3d_scan_posearray.bin";
  if (!std::filesystem::exists(map_file) || !std::filesystem::exists(scan_file)) {
    state.SkipWithError("../shared/data is absent");
    return;
  }
  static const auto grid = map::voxelGridFromOctomap(io::readOctomap(map_file));
  static const auto lk = map::LikelihoodGrid::build(grid, 0.05);
  static const auto cloud = io::readPoseArrayScan(scan_file);
  LocalizerParams p;
  p.sigma_m = 0.05;
  p.scan_voxel_m = 0.05;
  p.threads = 1;
  Localizer loc(grid, lk, p, RandomStream(1));
  const double s = static_cast<double>(state.range(0)) / 100.0;
  loc.initialize({2.6, 1.4, 1.1, 0.19}, {s, s, s / 3, s / 3});
  const auto scan = prepareScan(cloud, 0, 0, p);
  for (auto _ : state) benchmark::DoNotOptimize(loc.weigh(scan).data());
}
BENCHMARK(BM_WeighIndoorBySpread)->Arg(0)->Arg(5)->Arg(30)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
