// brigade bench: the planner benchmarks (Moving AI 2D and 3D, any-angle oracles, the arena).
#include <cmath>
#include <filesystem>
#include <tuple>
#include <iostream>
#include <map>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/movingai.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/planning/global_planner.hpp"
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
  /// The common figures; `ratio_key` names the mean length ratio to the file's optimum.
  nlohmann::json json(const std::string& scen, const char* ratio_key) const {
    return {{"scen", scen},
            {"queries", queries},
            {"valid", valid},
            {"invalid", invalid},
            {"not_found", not_found},
            {ratio_key, ratio_n ? ratio_sum / static_cast<double>(ratio_n) : 0.0},
            {"mean_ms", queries ? ms_sum / static_cast<double>(queries) : 0.0},
            {"mean_expanded", queries ? expanded_sum / static_cast<double>(queries) : 0.0}};
  }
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
      nlohmann::json j = t.json(o2->scen, "mean_ratio_to_octile");
      j["vertices"] = o2->vertices;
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

  struct OptionsArena {
    std::string map = std::string(BRIGADE_SHARED_DATA) + "/maps/mbzirc_challenge3.bt";
    bool json = false;
  };
  auto oa = std::make_shared<OptionsArena>();
  auto* arena = bench->add_subcommand("planner-arena",
                                      "The paper's analysis on the arena: C_w x LoS for the UGV entering the building (2D) and a UAV "
                                      "rounding the tower (3D), and the speed query");
  arena->add_option("--map", oa->map, "the arena OctoMap (default: ../shared/data/maps/mbzirc_challenge3.bt)");
  arena->add_flag("--json", oa->json, "print the result as JSON");
  arena->callback([oa, &action] {
    action = [oa] {
      if (!std::filesystem::exists(oa->map)) throw FileError(oa->map, "cannot open (the arena map comes with ../shared/data)");
      const auto voxels = map::voxelGridFromOctomap(io::readOctomap(oa->map));
      const auto grid3 = map::navGridFromVoxels(voxels, map::NavGridParams{.inflation_m = 0.2, .unknown_is_obstacle = false});
      const auto grid2 = map::navGridFromVoxels(map::sliceBetween(voxels, 0.2, 1.0), map::NavGridParams{.inflation_m = 0.4, .unknown_is_obstacle = false});
      struct Query {
        const char* name;
        const map::NavGrid* grid;
        Eigen::Vector3d from, to;
      };
      const Query queries[] = {{"ugv_enters_building_2d", &grid2, {-3.0, -4.0, 0.0}, {-6.0, 3.0, 0.0}},
                               {"uav_rounds_tower_3d", &grid3, {4.0, -1.5, 4.0}, {12.5, 6.0, 4.0}}};
      const double inf = std::numeric_limits<double>::infinity();
      nlohmann::json tables = nlohmann::json::object();
      for (const auto& q : queries) {
        nlohmann::json rows = nlohmann::json::array();
        for (double cw : {0.0, 0.15, 0.3, 0.5, 1.0})
          for (double los : {1.0, 1.5, 2.0, 3.0, 4.0, inf}) {
            planning::GlobalPlannerParams p;
            p.search.cost_weight = cw;
            p.search.max_los_m = los;
            p.search.cost_radius_m = q.grid->params().inflation_m;
            planning::GlobalPlanner arena_planner(*q.grid, p);
            const auto r = arena_planner.plan(q.from, q.to);
            rows.push_back({{"cw", cw},
                            {"los_m", std::isfinite(los) ? nlohmann::json(los) : nlohmann::json("inf")},
                            {"found", r.found},
                            {"expanded_nodes", r.stats.expanded_nodes},
                            {"length_m", r.length_m},
                            {"min_clearance_m", r.min_clearance_m},
                            {"ms", r.stats.ms}});
            if (!oa->json)
              std::cout << fmt::format("{:24s} C_w {:4.2f} LoS {:>4s}: {:8d} expanded, {:6.2f} m, clearance {:4.2f} m, {:8.1f} ms\n", q.name, cw,
                                       std::isfinite(los) ? fmt::format("{:.1f}", los) : "inf", r.stats.expanded_nodes, r.length_m,
                                       r.min_clearance_m, r.stats.ms);
          }
        tables[q.name] = {{"from", {q.from.x(), q.from.y(), q.from.z()}}, {"to", {q.to.x(), q.to.y(), q.to.z()}}, {"rows", rows}};
      }
      // The speed query, beside the paper's planners (tools/upo_side_by_side measured UPO at 92-136 ms / 73,861 / 52.67 m plain,
      // 2.5-2.6 s / 393,143 / 54.94 m cost-aware).
      nlohmann::json speed = nlohmann::json::object();
      for (const auto& [name, cw, los] : {std::tuple{"plain", 0.0, inf}, std::tuple{"safety_cw0.3_los2", 0.3, 2.0}}) {
        planning::GlobalPlannerParams p;
        p.search.cost_weight = cw;
        p.search.max_los_m = los;
        p.search.cost_radius_m = 0.2;
        planning::GlobalPlanner speed_planner(grid3, p);
        speed_planner.plan({-20, -10, 3}, {25, 15, 12});  // the first query builds the reachability labels
        const auto r = speed_planner.plan({-20, -10, 3}, {25, 15, 12});
        speed[name] = {{"found", r.found}, {"expanded_nodes", r.stats.expanded_nodes}, {"los_checks", r.stats.los_checks},
                       {"length_m", r.length_m}, {"straight_line_m", (Eigen::Vector3d(25, 15, 12) - Eigen::Vector3d(-20, -10, 3)).norm()},
                       {"min_clearance_m", r.min_clearance_m}, {"ms", r.stats.ms}};
        if (!oa->json)
          std::cout << fmt::format("speed query {:18s}: {} expanded, {:.2f} m, {:.1f} ms\n", name, r.stats.expanded_nodes, r.length_m, r.stats.ms);
      }
      if (oa->json) printJson({{"map", oa->map}, {"tables", tables}, {"speed", speed}});
      return 0;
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
      const nlohmann::json j = t.json(o3->scen, "mean_ratio_to_optimal");
      if (o3->json) printJson(j);
      else
        std::cout << fmt::format("{}: {} queries, {} valid, {} invalid, {} without path; length / 26-connected optimum {:.4f}; {:.3f} ms per query\n",
                                 o3->scen, t.queries, t.valid, t.invalid, t.not_found, j["mean_ratio_to_optimal"].get<double>(), j["mean_ms"].get<double>());
      return t.invalid == 0 ? 0 : 3;
    };
  });
}

}  // namespace brigade::app
