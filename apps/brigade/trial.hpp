#pragma once
// A whole trial in simulated time (`brigade trial`): the simulator with the scenario's clutter,
// faults and outages; per robot its onboard stack from the team file and its onboard file; the
// station; the prior map from the cache (mapping first when there is none). Evaluation only
// (this file) reads the truth: the score, the per-robot localization error, the separation of
// the UAVs, the true trajectories.
//
// Determinism: the stacks, the station and the simulator all run on the one event queue of the
// InProcessNetwork in simulated time, in a fixed order; their parallel kernels (MCL weighting,
// ray casting) draw from counter-based streams and reduce in a fixed order. So the same scenario
// and seed give the same result.json (wall_seconds aside) and the same .btlog files whatever the
// thread count.

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace brigade::app {

struct TrialRequest {
  std::filesystem::path scenario;
  std::filesystem::path team;  ///< empty: <scenario>.team.yaml
  std::optional<std::uint64_t> seed;
  /// The simulated odometry instead of LOAM and 512 LIDAR columns instead of 2048 (docs/trial.md
  /// lists every change); MCL, planning and perception still run.
  bool fast = false;
  std::filesystem::path out;        ///< empty: runs/<scenario>-<seed>
  std::filesystem::path prior_map;  ///< a map build (or map truth) folder; empty: the cache
  std::filesystem::path cache_dir;  ///< where the prior-map cache lives
  std::optional<double> max_seconds;  ///< stop earlier than the scenario's duration
  bool live = false;                  ///< a progress line on the terminal
  int threads = 0;                    ///< worker threads of the parallel kernels (0: all cores); results do not depend on it
};

/// Runs the trial and writes DIR/result.json, the trajectories, timeline.csv and the .btlog
/// files; returns result.json's content. Bad input throws brigade::Error before any simulation.
nlohmann::json runTrial(const TrialRequest& request);

}  // namespace brigade::app
