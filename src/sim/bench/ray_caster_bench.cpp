// Ray casting throughput on the arena (the simulator's hot path). Aim: >= 30 M rays/s on 2 cores
// for batched casts.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "brigade/io/octomap_io.hpp"
#include "brigade/sim/arena.hpp"
#include "brigade/sim/lidar.hpp"
#include "brigade/sim/scenario.hpp"
#include "brigade/sim/thermal_camera.hpp"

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

// A thermal frame of the default scenario's fires from a UAV facing the tower at 16 m, as the
// scripted loop sees it (the camera budget: 5 cameras at 9 Hz within the real-time factor);
// argument 1 adds the scenario's hot objects (plates, glints, exhausts).
void BM_ThermalFrameArena(benchmark::State& state) {
  const bool hot_objects = state.range(0) != 0;
  const auto scenario = sim::loadScenario(std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3/default.yaml");
  const sim::RayCaster caster(scenario.world.mesh);
  const sim::ThermalCamera cam(sim::ThermalCameraParams{}, RandomStream(1));
  std::vector<sim::FireAppearance> looks(scenario.fires.size());
  for (auto& l : looks) l.flame_height_m = 0.5, l.flame_celsius = 450;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const double a = -kPi / 2 + 0.1 * static_cast<double>(frame % 16);
    const Pose3 pose = makePose(5.2 + 16 * std::cos(a), 5.6 + 16 * std::sin(a), 7.5, 0, 0.17, a + kPi);
    std::vector<sim::HotSpot> hot;
    for (const auto& h : scenario.hot_objects)
      if (auto spot = hot_objects ? h.seenFrom(pose.translation(), Time{}, scenario.spec.sun) : std::nullopt) hot.push_back(*spot);
    const sim::ThermalScene scene{&scenario.world, &caster, scenario.fires, looks, hot};
    auto out = cam.render(scene, pose, Time{}, frame++, "cam");
    benchmark::DoNotOptimize(out.image.celsius.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ThermalFrameArena)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
