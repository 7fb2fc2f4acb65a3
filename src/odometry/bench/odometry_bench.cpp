// LOAM's cost per scan, the figure that decides the full trial's wall time (two to four LOAM
// nodes share the machine's cores): the whole `process` on a synthetic OS1-16 sweep of the
// structured hall at 2048 columns (full mode) and 512 (the --fast mode's LIDAR), flying at
// 1 m/s, on one thread and on all; and the scan-to-map neighbour query (most of LOAM's time)
// alone, on a feature map of the size a trial builds.
#include <random>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "../test/synthetic_scan.hpp"
#include "brigade/odometry/feature_map.hpp"
#include "brigade/odometry/lidar_odometry.hpp"

namespace {

using namespace brigade;
using namespace brigade::odometry;

Pose3 flight(double t) {
  return makePose(Eigen::Vector3d(-8.0 + 1.0 * t, -2.0 + 0.2 * t, 2.5 + 0.1 * std::sin(t)), Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d::UnitZ())));
}

/// `scans` sweeps of the hall along the flight, made once per column count.
const std::vector<msgs::PointCloud>& sweeps(int columns) {
  static std::map<int, std::vector<msgs::PointCloud>> cache;
  auto& v = cache[columns];
  if (v.empty()) {
    const testing::World w = testing::structuredHall();
    testing::ScanSpec spec;
    spec.columns = columns;
    spec.noise_m = 0.01;
    for (int k = 0; k < 60; ++k) {
      spec.seed = static_cast<unsigned>(k + 1);
      v.push_back(testing::scanWorld(w, [&](double t) { return flight(0.1 * k + t); }, spec));
    }
  }
  return v;
}

/// Args: columns, threads (0: all).
void BM_LoamScan(benchmark::State& state) {
  const int columns = static_cast<int>(state.range(0));
  std::optional<tbb::global_control> threads;
  if (state.range(1) > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const auto& scans = sweeps(columns);
  std::size_t k = 0;
  std::optional<LidarOdometry> loam;
  for (auto _ : state) {
    if (k % scans.size() == 0) {  // start over at the flight's start (outside the timing)
      state.PauseTiming();
      loam.emplace(OdometryParams{}, Pose3::Identity(), flight(0.0));
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(loam->process(scans[k % scans.size()], 0.1 * static_cast<double>(k % scans.size())));
    ++k;
  }
  state.counters["points"] = static_cast<double>(scans.front().size());
}
BENCHMARK(BM_LoamScan)->Args({2048, 1})->Args({2048, 0})->Args({512, 1})->Unit(benchmark::kMillisecond);

/// A feature map of `n` points on the hall's surfaces, queried for k = 5 neighbours.
void BM_FeatureMapNearest(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(-20, 25), y(-12, 14), z(0, 7);
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < n; ++i) {
    // Points on walls and floor (the map holds surfaces, not a volume).
    switch (i % 3) {
      case 0: pts.emplace_back(x(rng), y(rng), 0.0f); break;
      case 1: pts.emplace_back(-20.0f, y(rng), z(rng)); break;
      default: pts.emplace_back(x(rng), 14.0f, z(rng)); break;
    }
  }
  FeatureMap map(0.2, 1e6, 0.1);
  map.insert(pts, Eigen::Vector3f::Zero());
  std::vector<Eigen::Vector3f> queries;
  for (std::size_t i = 0; i < 4096; ++i) queries.push_back(pts[(i * 7919) % pts.size()] + Eigen::Vector3f(0.05f, -0.03f, 0.02f));
  Eigen::Vector3f nb[5];
  float d2[5];
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.nearest(queries[q++ % queries.size()], 5, nb, d2));
  }
  state.counters["map_points"] = static_cast<double>(map.size());
}
BENCHMARK(BM_FeatureMapNearest)->Arg(20000)->Arg(100000);

}  // namespace

BENCHMARK_MAIN();
