// brigade trial: one whole trial in simulated time; brigade eval-trials: many seeds of it.
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "commands.hpp"
#include "number_list.hpp"
#include "trial.hpp"

namespace brigade::app {

namespace {

void printSummary(const nlohmann::json& r, const std::filesystem::path& out) {
  std::cout << fmt::format("{} seed {}{}: score {:.1f} of {:.0f} (at most {:.1f} for this team without a reset){}\n",
                           r["scenario"].get<std::string>(), r["seed"].get<std::uint64_t>(), r["fast"].get<bool>() ? " (fast)" : "",
                           r["score"].get<double>(), r["nominal_max"].get<double>(), r["max_achievable"].get<double>(),
                           r["manual_mode"].get<bool>() ? ", manual mode" : "");
  std::cout << fmt::format("  {:<14} {:<8} {:>5} {:>6} {:>7}  {}\n", "fire", "kind", "floor", "weight", "points", "by");
  for (const auto& f : r["fires"]) {
    std::string by;
    for (const auto& b : f["by"])
      by += fmt::format("{}{} ", b["robot"].get<std::string>(),
                        f.contains("water_on_target_l") ? fmt::format(" {:.2f} L", b["water_on_target_l"].get<double>())
                                                        : fmt::format(" {:.0f} %", 100 * b["covered_fraction"].get<double>()));
    std::cout << fmt::format("  {:<14} {:<8} {:>5} {:>6.0f} {:>7.2f}  {}\n", f["name"].get<std::string>(), f["kind"].get<std::string>(),
                             f["floor"].get<int>(), f["weight"].get<double>(), f["points"].get<double>(), by);
  }
  std::cout << fmt::format("  collisions {}, min UAV separation {}, sim {:.0f} s in {:.0f} s wall\n", r["collisions"].size(),
                           r["min_uav_separation_m"].is_null() ? std::string("-") : fmt::format("{:.1f} m", r["min_uav_separation_m"].get<double>()),
                           r["sim_seconds"].get<double>(), r["wall_seconds"].get<double>());
  for (const auto& [name, e] : r["localization_rmse_m"].items()) std::cout << fmt::format("  {:8s} localization RMSE {:.2f} m\n", name, e.get<double>());
  std::cout << fmt::format("  timeline: {}  report folder: {}\n", (out / "timeline.csv").string(), out.string());
}

}  // namespace

void addTrialCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("trial", "Run a whole trial in simulated time: the team's onboard stacks, the station, the score");
  struct Options {
    std::string scenario, team, out, prior_map;
    std::optional<std::uint64_t> seed;
    std::optional<double> max_seconds;
    bool fast = false, json = false;
    int threads = 0;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--scenario", o->scenario, "scenario YAML (e.g. scenarios/mbzirc2020_c3/default.yaml)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--team", o->team, "team file (default: <scenario>.team.yaml beside it)");
  cmd->add_option("--seed", o->seed, "seed (wind, noise, clutter; default: the scenario's)");
  cmd->add_flag("--fast", o->fast, "simulated odometry and 512 LIDAR columns (docs/trial.md)");
  cmd->add_option("--out", o->out, "output folder (default: runs/<scenario>-<seed>)");
  cmd->add_option("--prior-map", o->prior_map, "a prior map folder (brigade map build or map truth) instead of the cache")->check(CLI::ExistingDirectory);
  cmd->add_option("--max-seconds", o->max_seconds, "stop after this much simulated time")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores); the result does not depend on it")->check(CLI::Range(0, 256));
  cmd->add_flag("--json", o->json, "print result.json instead of the summary");
  cmd->callback([o, &action] {
    action = [o] {
      TrialRequest r;
      r.scenario = o->scenario;
      r.team = o->team;
      r.seed = o->seed;
      r.fast = o->fast;
      r.out = o->out;
      r.prior_map = o->prior_map;
      r.cache_dir = BRIGADE_CACHE_DIR;
      r.max_seconds = o->max_seconds;
      r.threads = o->threads;
      r.live = !o->json && isatty(STDOUT_FILENO);
      const nlohmann::json result = runTrial(r);
      if (o->json) printJson(result);
      else printSummary(result, r.out.empty() ? std::filesystem::path(result["out"].get<std::string>()) : r.out);
      return 0;
    };
  });

  auto* eval = app.add_subcommand("eval-trials", "Run many seeded trials and summarise their scores");
  struct EvalOptions {
    std::string scenario, team, seeds = "1..10", out = "runs", prior_map;
    bool fast = false, json = false;
    int jobs = 1;
  };
  auto e = std::make_shared<EvalOptions>();
  eval->add_option("--scenario", e->scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  eval->add_option("--team", e->team, "team file (default: <scenario>.team.yaml beside it)");
  eval->add_option("--seeds", e->seeds, "seeds A..B (inclusive)");
  eval->add_flag("--fast", e->fast, "the fast mode of brigade trial");
  eval->add_option("--jobs", e->jobs, "trials run at once (each is deterministic; results do not depend on it)")->check(CLI::Range(1, 64));
  eval->add_option("--out", e->out, "parent folder of the trials' folders");
  eval->add_option("--prior-map", e->prior_map, "a prior map folder instead of the cache")->check(CLI::ExistingDirectory);
  eval->add_flag("--json", e->json, "print the summary as JSON");
  eval->callback([e, &action] {
    action = [e] {
      const auto [first, last] = parseSeedRange(e->seeds, "--seeds");
      std::vector<nlohmann::json> results(last - first + 1);
      std::vector<std::string> errors(results.size());
      auto one = [&](std::size_t k) {
        TrialRequest r;
        r.scenario = e->scenario;
        r.team = e->team;
        r.seed = first + k;
        r.fast = e->fast;
        r.prior_map = e->prior_map;
        r.cache_dir = BRIGADE_CACHE_DIR;
        r.out = std::filesystem::path(e->out) / fmt::format("{}-{}", std::filesystem::path(e->scenario).stem().string(), first + k);
        try {
          results[k] = runTrial(r);
        } catch (const std::exception& ex) {
          errors[k] = ex.what();
        }
      };
      // The cache is filled by the first trial alone, so parallel trials never map twice.
      one(0);
      if (!errors[0].empty()) throw Error(fmt::format("seed {}: {}", first, errors[0]));
      std::vector<std::thread> pool;
      std::atomic<std::size_t> next{1};
      for (int j = 0; j < e->jobs; ++j)
        pool.emplace_back([&] {
          for (std::size_t k; (k = next++) < results.size();) one(k);
        });
      for (auto& th : pool) th.join();
      for (std::size_t k = 0; k < errors.size(); ++k)
        if (!errors[k].empty()) throw Error(fmt::format("seed {}: {}", first + k, errors[k]));
      double sum = 0, mn = 1e9, mx = -1e9, sum_max = 0, wall = 0, sep = std::numeric_limits<double>::infinity();
      std::size_t collisions = 0;
      nlohmann::json per = nlohmann::json::array();
      for (const auto& r : results) {
        const double s = r["score"].get<double>();
        sum += s;
        mn = std::min(mn, s);
        mx = std::max(mx, s);
        sum_max += r["max_achievable"].get<double>();
        wall += r["wall_seconds"].get<double>();
        collisions += r["collisions"].size();
        if (!r["min_uav_separation_m"].is_null()) sep = std::min(sep, r["min_uav_separation_m"].get<double>());
        per.push_back({{"seed", r["seed"]}, {"score", s}, {"max_achievable", r["max_achievable"]}, {"collisions", r["collisions"].size()},
                       {"min_uav_separation_m", r["min_uav_separation_m"]}, {"wall_seconds", r["wall_seconds"]}});
      }
      const double n = static_cast<double>(results.size());
      const nlohmann::json j = {{"scenario", e->scenario},
                                {"fast", e->fast},
                                {"trials", results.size()},
                                {"mean_score", sum / n},
                                {"min_score", mn},
                                {"max_score", mx},
                                {"mean_max_achievable", sum_max / n},
                                {"collisions_total", collisions},
                                {"min_uav_separation_m", std::isfinite(sep) ? nlohmann::json(sep) : nlohmann::json(nullptr)},
                                {"mean_wall_seconds", wall / n},
                                {"per_trial", per}};
      if (e->json) {
        printJson(j);
      } else {
        std::cout << fmt::format("{}: {} trials{}, score mean {:.1f} (min {:.1f}, max {:.1f}) of {:.1f} achievable; {} collisions; min UAV separation {}; {:.0f} s wall each\n",
                                 e->scenario, results.size(), e->fast ? " (fast)" : "", sum / n, mn, mx, sum_max / n, collisions,
                                 std::isfinite(sep) ? fmt::format("{:.1f} m", sep) : std::string("-"), wall / n);
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
