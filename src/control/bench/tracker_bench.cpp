// Path trackers per control step (the issue: well over 1 kHz; Nav2's RPP claims over 1 kHz).
#include <cmath>

#include <benchmark/benchmark.h>

#include "brigade/control/pure_pursuit.hpp"
#include "brigade/control/uav_tracker.hpp"

namespace {

using namespace brigade;

std::vector<Eigen::Vector3d> longPath() {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 500; ++i) p.emplace_back(0.2 * i, 2.0 * std::sin(0.02 * i), 3.0);
  return p;
}

void BM_PurePursuit(benchmark::State& state) {
  control::PurePursuit pp;
  pp.setPath(longPath());
  const Pose3 pose = makePose(20.0, 1.0, 0.0, 0, 0, 0.3);
  for (auto _ : state) {
    pp.setPath(longPath());  // worst case: progress restarts, the whole path is searched
    benchmark::DoNotOptimize(pp.compute(pose, Time{}));
  }
  state.counters["hz"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PurePursuit)->UseRealTime();

void BM_UavTracker(benchmark::State& state) {
  control::UavTracker t;
  const auto path = longPath();
  const Pose3 pose = makePose(20.0, 1.0, 2.0, 0, 0, 0.3);
  for (auto _ : state) {
    t.setPath(path);
    benchmark::DoNotOptimize(t.compute(pose, 0.02, Time{}));
  }
  state.counters["hz"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_UavTracker)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
