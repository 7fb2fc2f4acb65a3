// brigade plan: one Lazy Theta* query on an OctoMap, 3D or on a 2D slice of the floor.
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/map/nav_grid.hpp"
#include "brigade/planning/global_planner.hpp"
#include "commands.hpp"
#include "number_list.hpp"

namespace brigade::app {

namespace {

Eigen::Vector3d parsePoint(const std::string& text, const std::string& option, int dims) {
  const std::vector<double> v = parseNumberList(text, option);
  if (v.size() != 2 && v.size() != 3) throw Error(fmt::format("{}: expected x,y or x,y,z, got '{}'", option, text));
  if (dims == 3 && v.size() != 3) throw Error(fmt::format("{}: a 3D plan needs x,y,z", option));
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

}  // namespace

void addPlanCommand(CLI::App& app, Action& action) {
  auto* plan = app.add_subcommand("plan", "Plan a path with Lazy Theta* on an OctoMap (3D, or 2D on a floor slice)");
  struct Options {
    std::string map, from, to;
    int dims = 3;
    double cw = 0.0, los = std::numeric_limits<double>::infinity(), resolution = 0.0, inflation = -1.0;
    double decay = 1.0;
    std::string cost_evaluation = "lazy";
    std::vector<double> slice{0.2, 1.0};
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  plan->add_option("--map", o->map, "OctoMap .bt")->required()->check(CLI::ExistingFile);
  plan->add_option("--dim", o->dims, "3 (UAV) or 2 (UGV, on a slice of the floor)")->check(CLI::IsMember({2, 3}));
  plan->add_option("--from", o->from, "start x,y[,z] [m]")->required();
  plan->add_option("--to", o->to, "goal x,y[,z] [m]")->required();
  plan->add_option("--cw", o->cw, "C_w, weight of the obstacle cost (0: plain Lazy Theta*)")->check(CLI::Range(0.0, 100.0));
  plan->add_option("--los", o->los, "LoS, longest parent link [m] (default: unlimited)")->check(CLI::PositiveNumber);
  plan->add_option("--decay", o->decay, "k, decay of the obstacle cost [1/m]")->check(CLI::PositiveNumber);
  plan->add_option("--cost-evaluation", o->cost_evaluation, "C_w > 0: lazy (checked on expansion) or eager link costs")
      ->check(CLI::IsMember({"lazy", "eager"}));
  plan->add_option("--resolution", o->resolution, "plan on a coarser grid [m] (a multiple of the map's)")->check(CLI::PositiveNumber);
  plan->add_option("--inflation", o->inflation, "robot radius obstacles grow by [m] (default: one cell)")->check(CLI::NonNegativeNumber);
  plan->add_option("--slice", o->slice, "2D: heights [m] of the floor slice (min max)")->expected(2);
  plan->add_flag("--json", o->json, "print the result as JSON");
  plan->callback([o, &action] {
    action = [o] {
      const Eigen::Vector3d from = parsePoint(o->from, "--from", o->dims), to = parsePoint(o->to, "--to", o->dims);
      const auto grid = [&] {
        auto voxels = map::voxelGridFromOctomap(io::readOctomap(o->map));
        if (o->resolution > 0) voxels = map::resampleVoxelGrid(voxels, o->resolution);
        if (o->dims == 2) voxels = map::sliceBetween(voxels, o->slice[0], o->slice[1]);
        const double inflation = o->inflation >= 0 ? o->inflation : voxels.geometry().resolution;
        return map::navGridFromVoxels(voxels, map::NavGridParams{.inflation_m = inflation, .unknown_is_obstacle = false});
      }();
      planning::GlobalPlannerParams p;
      p.search.cost_weight = o->cw;
      p.search.max_los_m = o->los;
      p.search.cost_decay_per_m = o->decay;
      p.search.cost_evaluation = o->cost_evaluation;
      p.search.cost_radius_m = grid.params().inflation_m;
      planning::GlobalPlanner planner(grid, p);
      const auto r = planner.plan(from, to);
      nlohmann::json path = nlohmann::json::array();
      for (const auto& q : r.points) path.push_back({q.x(), q.y(), q.z()});
      const nlohmann::json j = {{"map", o->map},
                                {"dim", o->dims},
                                {"resolution_m", grid.geometry().resolution},
                                {"inflation_m", grid.params().inflation_m},
                                {"cw", o->cw},
                                {"los_m", std::isfinite(o->los) ? nlohmann::json(o->los) : nlohmann::json("inf")},
                                {"found", r.found},
                                {"failure", r.failure},
                                {"length_m", r.length_m},
                                {"straight_line_m", (to - from).norm()},
                                {"min_clearance_m", r.min_clearance_m},
                                {"start_snapped", r.start_snapped},
                                {"goal_snapped", r.goal_snapped},
                                {"expanded_nodes", r.stats.expanded_nodes},
                                {"los_checks", r.stats.los_checks},
                                {"ms", r.stats.ms},
                                {"path", path}};
      if (o->json) printJson(j);
      else if (r.found)
        std::cout << fmt::format("path of {:.2f} m ({} vertices, straight line {:.2f} m), min clearance {:.2f} m; {} expansions, {} line-of-sight checks, {:.1f} ms\n",
                                 r.length_m, r.points.size(), (to - from).norm(), r.min_clearance_m, r.stats.expanded_nodes, r.stats.los_checks, r.stats.ms);
      if (!r.found) {
        if (!o->json) std::cerr << "brigade: " << r.failure << "\n";
        return 4;
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
