// brigade map info: what an OctoMap holds and what our grids make of it.
#include <iostream>

#include <fmt/format.h>

#include "brigade/core/clock.hpp"
#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/map/distance_field.hpp"
#include "brigade/sim/prior_map_export.hpp"
#include "commands.hpp"

namespace brigade::app {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void addMapCommand(CLI::App& app, Action& action) {
  auto* map = app.add_subcommand("map", "Prior maps: inspect OctoMaps and the grids built from them");
  map->require_subcommand(1);
  auto* info = map->add_subcommand("info", "Counts, bounds, dense grid and distance field of an OctoMap .bt");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  info->add_option("--map", *path, "OctoMap binary tree (.bt)")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", *json, "print the result as JSON");
  info->callback([path, json, &action] {
    action = [path, json] {
      Stopwatch load_watch;
      const auto leaves = io::readOctomap(*path);
      const double load_ms = load_watch.milliseconds();
      Stopwatch grid_watch;
      const auto grid = map::voxelGridFromOctomap(leaves);
      const double grid_ms = grid_watch.milliseconds();
      Stopwatch edt_watch;
      const auto field = map::computeDistanceField(grid);
      const double edt_ms = edt_watch.milliseconds();
      Eigen::Vector3d lo, hi;
      leaves.occupiedBounds(lo, hi);
      const auto& g = grid.geometry();
      float max_clearance = 0;
      for (float d : field.values()) max_clearance = std::max(max_clearance, d);
      const nlohmann::json j = {
          {"map", *path},
          {"resolution_m", leaves.resolution},
          {"occupied_leaves", leaves.occupied.size()},
          {"free_leaves", leaves.free.size()},
          {"occupied_cells", grid.count(map::CellState::Occupied)},
          {"free_cells", grid.count(map::CellState::Free)},
          {"unknown_cells", grid.count(map::CellState::Unknown)},
          {"occupied_bounds_min", vec(lo)},
          {"occupied_bounds_max", vec(hi)},
          {"grid_origin", vec(g.origin)},
          {"grid_size", {g.size.x(), g.size.y(), g.size.z()}},
          {"grid_cells", g.cellCount()},
          {"max_clearance_m", max_clearance},
          {"load_ms", load_ms},
          {"grid_ms", grid_ms},
          {"distance_field_ms", edt_ms},
      };
      if (*json) {
        printJson(j);
      } else {
        std::cout << fmt::format(
            "{}\n  resolution      {} m\n  occupied leaves {} ({} cells once expanded)\n  free leaves     {}\n"
            "  occupied bounds x [{:.2f}, {:.2f}]  y [{:.2f}, {:.2f}]  z [{:.2f}, {:.2f}]\n"
            "  dense grid      {} x {} x {} = {} cells ({} unknown)\n"
            "  distance field  {:.0f} ms (largest clearance {:.2f} m)\n",
            *path, leaves.resolution, leaves.occupied.size(), grid.count(map::CellState::Occupied), leaves.free.size(),
            lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), g.size.x(), g.size.y(), g.size.z(), g.cellCount(),
            grid.count(map::CellState::Unknown), edt_ms, max_clearance);
      }
      return 0;
    };
  });

  // A horizontal slice as a Nav2 map_server map: a PGM (occupied 0, free 254, unknown 205, top
  // row = largest y) and the YAML beside it.
  addMapBuildCommand(map, action);
  auto* slice = map->add_subcommand("slice", "Save a horizontal slice as a Nav2 map (PGM + YAML)");
  auto opts = std::make_shared<std::tuple<std::string, double, double, std::string>>("", 0.0, 0.4, "");
  slice->add_option("--map", std::get<0>(*opts), "OctoMap binary tree (.bt)")->required()->check(CLI::ExistingFile);
  slice->add_option("--z-min", std::get<1>(*opts), "lowest cell centre height in the slice [m]")->capture_default_str();
  slice->add_option("--z-max", std::get<2>(*opts), "highest cell centre height in the slice [m]")->capture_default_str();
  slice->add_option("--out", std::get<3>(*opts), "output PGM path (the YAML gets the same name)")->required();
  slice->callback([opts, &action] {
    action = [opts] {
      const auto& [in, z_min, z_max, out] = *opts;
      if (io::extensionOf(out) != "pgm") throw Error("--out " + out + ": the slice is written as a .pgm");
      const auto grid = map::voxelGridFromOctomap(io::readOctomap(in));
      const auto flat = map::sliceBetween(grid, z_min, z_max);
      const auto& g = flat.geometry();
      std::string pgm = fmt::format("P5\n# brigade map slice of {} z [{}, {}]\n{} {}\n255\n", in, z_min, z_max, g.size.x(), g.size.y());
      for (int y = g.size.y() - 1; y >= 0; --y) {
        for (int x = 0; x < g.size.x(); ++x) {
          const auto s = flat.at({x, y, 0});
          pgm += static_cast<char>(s == map::CellState::Occupied ? 0 : s == map::CellState::Free ? 254 : 205);
        }
      }
      const std::filesystem::path pgm_path(out);
      const std::string yaml = fmt::format(
          "image: {}\nmode: trinary\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
          pgm_path.filename().string(), g.resolution, g.origin.x(), g.origin.y());
      io::writeFileAtomically(pgm_path, pgm);
      io::writeFileAtomically(std::filesystem::path(pgm_path).replace_extension(".yaml"), yaml);
      std::cout << fmt::format("wrote {} ({} x {} cells) and its .yaml\n", out, g.size.x(), g.size.y());
      return 0;
    };
  });

  // The prior map a perfect mapping flight would make, from the simulator's truth (stand-in for
  // `map build`, same layout): DIR/map.bt and DIR/calibration.yaml.
  auto* truth = map->add_subcommand("truth", "Export a scenario's mapped surfaces as DIR/map.bt + DIR/calibration.yaml");
  struct TruthOptions {
    std::string scenario, out;
    double resolution = 0.2;
    std::optional<std::uint64_t> seed;
    bool json = false;
  };
  auto t = std::make_shared<TruthOptions>();
  truth->add_option("--scenario", t->scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  truth->add_option("--out", t->out, "output folder")->required();
  truth->add_option("--resolution", t->resolution, "cell size [m]")->check(CLI::PositiveNumber)->capture_default_str();
  truth->add_option("--seed", t->seed, "scenario seed override");
  truth->add_flag("--json", t->json, "print the result as JSON");
  truth->callback([t, &action] {
    action = [t] {
      Stopwatch watch;
      // The mapping flight happens before the trial: no per-trial clutter.
      const auto scenario = sim::loadScenario(t->scenario, t->seed, sim::ScenarioLoadOptions{.clutter = false});
      const auto r = sim::exportPriorMapTruth(scenario, t->out, t->resolution);
      const auto& c = r.calibration;
      const nlohmann::json j = {{"map", (std::filesystem::path(t->out) / "map.bt").string()},
                                {"calibration", (std::filesystem::path(t->out) / "calibration.yaml").string()},
                                {"resolution_m", t->resolution},
                                {"occupied_cells", r.occupied_cells},
                                {"free_cells", r.free_cells},
                                {"gps_to_map_xy", {c.gps_to_map_xy.x(), c.gps_to_map_xy.y()}},
                                {"gps_sigma_m", c.gps_sigma_m},
                                {"compass_offset_rad", c.compass_offset_rad},
                                {"compass_sigma_rad", c.compass_sigma_rad},
                                {"ms", watch.milliseconds()}};
      if (t->json) {
        printJson(j);
      } else {
        std::cout << fmt::format("wrote {}/map.bt ({} occupied, {} free cells at {} m) and calibration.yaml\n", t->out,
                                 r.occupied_cells, r.free_cells, t->resolution);
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
