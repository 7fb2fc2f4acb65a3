// brigade bench: the planner benchmarks (Moving AI 2D and 3D, any-angle oracles, the arena).
#include <cmath>
#include <iostream>
#include <map>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/movingai.hpp"
#include "brigade/planning/lazy_theta_star.hpp"
#include "commands.hpp"

namespace brigade::app {

namespace {

map::NavGrid navGridOf(const io::BenchmarkGrid& g) {
  map::GridGeometry geo;
  geo.size = Eigen::Vector3i(g.width, g.height, g.depth);
  return map::NavGrid(geo, g.blocked, map::NavGridParams{});
}

/// The map a scenario file refers to: the scenario's own name without ".scen" / ".3dscen".
std::filesystem::path mapOfScenario(const std::filesystem::path& scen, const std::string& suffix) {
  const std::string s = scen.string();
  if (s.size() <= suffix.size() || s.compare(s.size() - suffix.size(), suffix.size(), suffix) != 0)
    throw FileError(scen, fmt::format("expected a file ending in '{}'", suffix));
  return s.substr(0, s.size() - suffix.size());
}

struct Tally {
  std::size_t queries = 0, valid = 0, invalid = 0, not_found = 0;
  double ratio_sum = 0;
  std::size_t ratio_n = 0;
  double ms_sum = 0, expanded_sum = 0;
  void add(const planning::GridPath& p, const map::NavGrid& grid, double reference) {
    ++queries;
    ms_sum += p.stats.ms;
    expanded_sum += static_cast<double>(p.stats.expanded_nodes);
    if (!p.found) {
      ++not_found;
      return;
    }
    if (planning::pathIsValid(p, grid, true)) ++valid;
    else ++invalid;
    if (reference > 0) {
      ratio_sum += p.length_cells / reference;
      ++ratio_n;
    }
  }
};

}  // namespace

void addBenchCommand(CLI::App& app, Action& action) {
  auto* bench = app.add_subcommand("bench", "Benchmarks that print their figures (planners on standard maps)");
  bench->require_subcommand(1);

  struct Options2d {
    std::string scen, anya;
    std::string vertices = "corners";
    bool json = false;
  };
  auto o2 = std::make_shared<Options2d>();
  auto* planner = bench->add_subcommand("planner", "Lazy Theta* (C_w = 0, LoS = inf) on a Moving AI 2D scenario file");
  planner->add_option("--scen", o2->scen, "Moving AI .map.scen (the .map beside it is loaded)")->required()->check(CLI::ExistingFile);
  planner->add_option("--anya", o2->anya, "Anya result CSV with the any-angle optimum per query")->check(CLI::ExistingFile);
  planner->add_option("--vertices", o2->vertices, "path vertices at cell corners (Theta*'s grid points, default) or centres")
      ->check(CLI::IsMember({"corners", "centres"}));
  planner->add_flag("--json", o2->json, "print the result as JSON");
  planner->callback([o2, &action] {
    action = [o2] {
      const auto grid = navGridOf(io::readMovingAiMap(mapOfScenario(o2->scen, ".scen")));
      const auto queries = io::readMovingAiScenarios(o2->scen);
      std::map<std::array<int, 4>, double> anya;
      if (!o2->anya.empty())
        for (const auto& q : io::readAnyaResults(o2->anya)) anya[{q.start.x(), q.start.y(), q.goal.x(), q.goal.y()}] = q.optimal;
      planning::LazyThetaStarParams params;
      params.vertices = o2->vertices;
      planning::LazyThetaStar lts(grid, params);
      Tally t;
      double anya_sum = 0, anya_max = 0;
      std::size_t anya_n = 0;
      for (const auto& q : queries) {
        const auto p = lts.plan(q.start, q.goal);
        t.add(p, grid, q.optimal);
        const auto it = anya.find({q.start.x(), q.start.y(), q.goal.x(), q.goal.y()});
        if (p.found && it != anya.end() && it->second > 0) {
          const double r = p.length_cells / it->second;
          anya_sum += r;
          anya_max = std::max(anya_max, r);
          ++anya_n;
        }
      }
      nlohmann::json j = {{"scen", o2->scen},
                          {"vertices", o2->vertices},
                          {"queries", t.queries},
                          {"valid", t.valid},
                          {"invalid", t.invalid},
                          {"not_found", t.not_found},
                          {"mean_ratio_to_octile", t.ratio_n ? t.ratio_sum / static_cast<double>(t.ratio_n) : 0.0},
                          {"mean_ms", t.queries ? t.ms_sum / static_cast<double>(t.queries) : 0.0},
                          {"mean_expanded", t.queries ? t.expanded_sum / static_cast<double>(t.queries) : 0.0}};
      if (!o2->anya.empty()) {
        j["anya_queries"] = anya_n;
        j["mean_ratio_to_anya"] = anya_n ? anya_sum / static_cast<double>(anya_n) : 0.0;
        j["max_ratio_to_anya"] = anya_max;
      }
      if (o2->json) printJson(j);
      else
        std::cout << fmt::format("{}: {} queries, {} valid, {} invalid, {} without path; length / octile optimum {:.4f}{}; {:.3f} ms, {:.0f} expansions per query\n",
                                 o2->scen, t.queries, t.valid, t.invalid, t.not_found, j["mean_ratio_to_octile"].get<double>(),
                                 o2->anya.empty() ? "" : fmt::format(", / any-angle optimum {:.4f} (max {:.4f})", j["mean_ratio_to_anya"].get<double>(), anya_max),
                                 j["mean_ms"].get<double>(), j["mean_expanded"].get<double>());
      return t.invalid == 0 ? 0 : 3;
    };
  });

  struct Options3d {
    std::string scen;
    std::size_t limit = 1000;
    bool json = false;
  };
  auto o3 = std::make_shared<Options3d>();
  auto* planner3d = bench->add_subcommand("planner3d", "Lazy Theta* (C_w = 0, LoS = inf) on a Moving AI 3D scenario file");
  planner3d->add_option("--scen", o3->scen, "Moving AI .3dmap.3dscen (the .3dmap beside it is loaded)")->required()->check(CLI::ExistingFile);
  planner3d->add_option("--limit", o3->limit, "first N queries (default 1000; 0: all)");
  planner3d->add_flag("--json", o3->json, "print the result as JSON");
  planner3d->callback([o3, &action] {
    action = [o3] {
      const auto grid = navGridOf(io::readMovingAi3dMap(mapOfScenario(o3->scen, ".3dscen")));
      auto queries = io::readMovingAi3dScenarios(o3->scen);
      if (o3->limit > 0 && queries.size() > o3->limit) queries.resize(o3->limit);
      planning::LazyThetaStar lts(grid, {});
      Tally t;
      for (const auto& q : queries) t.add(lts.plan(q.start, q.goal), grid, q.optimal);
      const nlohmann::json j = {{"scen", o3->scen},
                                {"queries", t.queries},
                                {"valid", t.valid},
                                {"invalid", t.invalid},
                                {"not_found", t.not_found},
                                {"mean_ratio_to_optimal", t.ratio_n ? t.ratio_sum / static_cast<double>(t.ratio_n) : 0.0},
                                {"mean_ms", t.queries ? t.ms_sum / static_cast<double>(t.queries) : 0.0},
                                {"mean_expanded", t.queries ? t.expanded_sum / static_cast<double>(t.queries) : 0.0}};
      if (o3->json) printJson(j);
      else
        std::cout << fmt::format("{}: {} queries, {} valid, {} invalid, {} without path; length / 26-connected optimum {:.4f}; {:.3f} ms per query\n",
                                 o3->scen, t.queries, t.valid, t.invalid, t.not_found, j["mean_ratio_to_optimal"].get<double>(), j["mean_ms"].get<double>());
      return t.invalid == 0 ? 0 : 3;
    };
  });
}

}  // namespace brigade::app
