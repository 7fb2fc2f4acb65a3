// Ray casting throughput on the arena (the simulator's hot path). Aim: >= 30 M rays/s on 2 cores
// for batched casts.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "brigade/io/octomap_io.hpp"
#include "brigade/sim/arena.hpp"
#include "brigade/sim/lidar.hpp"

namespace {

using namespace brigade;

const std::filesystem::path kArenaYaml = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/arena.yaml";
const std::filesystem::path kArenaBt = std::filesystem::path(BRIGADE_SHARED_DATA) / "maps/mbzirc_challenge3.bt";

// LIDAR rays from a ring of poses around the building, as UAVs see it.
std::vector<sim::Ray> lidarRays() {
  const sim::LidarModel lidar(sim::LidarParams{});
  std::vector<sim::Ray> rays;
  for (int k = 0; k < 8; ++k) {
    const double a = k * kPi / 4;
    const Pose3 pose = makePose(5 + 15 * std::cos(a), 5 + 12 * std::sin(a), 3 + k, 0, 0, a + kPi);
    for (std::size_t i = 0; i < lidar.raysPerScan(); ++i) {
      rays.push_back({pose.translation().cast<float>(), pose.linear().cast<float>() * lidar.direction(i), 0.2f, 120.0f});
    }
  }
  return rays;
}

void castAll(benchmark::State& state, const sim::World& world) {
  const sim::RayCaster caster(world.mesh);
  const auto rays = lidarRays();
  std::vector<sim::RayHit> hits(rays.size());
  for (auto _ : state) {
    caster.cast(rays, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles"] = static_cast<double>(world.mesh.size());
}

void BM_CastLidarArenaYaml(benchmark::State& state) {
  castAll(state, sim::buildWorld(sim::loadArenaSpec(kArenaYaml), kArenaYaml));
}
BENCHMARK(BM_CastLidarArenaYaml)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CastLidarArenaOctomap(benchmark::State& state) {
  if (!std::filesystem::exists(kArenaBt)) {
    state.SkipWithError("../shared/data/maps/mbzirc_challenge3.bt is absent");
    return;
  }
  castAll(state, sim::worldFromOctomap(io::readOctomap(kArenaBt)));
}
BENCHMARK(BM_CastLidarArenaOctomap)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
