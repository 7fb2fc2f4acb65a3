// brigade sim: runs a scenario's world with scripted motion and reports what the sensors made.
#include <iostream>

#include <fmt/format.h>

#include "brigade/core/clock.hpp"
#include "brigade/sim/scripted_pilot.hpp"
#include "brigade/sim/simulation.hpp"
#include "commands.hpp"

namespace brigade::app {

void addSimCommand(CLI::App& app, Action& action) {
  auto* sim = app.add_subcommand("sim", "Run a scenario's world with scripted motion (no autonomy in the loop)");
  struct Options {
    std::string scenario;
    std::optional<std::uint64_t> seed;
    std::optional<double> seconds;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  sim->add_option("--scenario", o->scenario, "scenario YAML (e.g. scenarios/mbzirc2020_c3/default.yaml)")->required()->check(CLI::ExistingFile);
  sim->add_option("--seed", o->seed, "override the scenario's seed");
  sim->add_option("--seconds", o->seconds, "simulated seconds to run (default: the scenario's duration)")->check(CLI::PositiveNumber);
  sim->add_flag("--json", o->json, "print the result as JSON");
  sim->callback([o, &action] {
    action = [o] {
      auto scenario = sim::loadScenario(o->scenario, o->seed);
      const double seconds = o->seconds.value_or(scenario.spec.duration_s);
      comm::InProcessNetwork network(scenario.spec.seed);
      sim::Simulation simulation(std::move(scenario), network);
      sim::ScriptedPilots pilots(simulation, network);
      simulation.start();
      pilots.start();
      Stopwatch wall;
      network.runUntil(Time::fromSeconds(seconds));
      const double wall_s = wall.seconds();
      const auto& s = simulation.statistics();
      nlohmann::json fires = nlohmann::json::array();
      const auto score = simulation.score();
      int visible = 0;
      for (std::size_t i = 0; i < simulation.fires().size(); ++i) {
        const auto& f = simulation.fires()[i];
        const auto outcome = simulation.fireOutcomes()[i];
        visible += s.fire_seen[i];
        fires.push_back({{"name", f.name},
                         {"kind", sim::fireKindName(f.kind)},
                         {"floor", f.floor},
                         {"position", {f.position.x(), f.position.y(), f.position.z()}},
                         {"seen", static_cast<bool>(s.fire_seen[i])},
                         {"water_on_target_l", outcome.water_on_target_l},
                         {"covered_fraction", outcome.covered_fraction},
                         {"points", score.fires[i].points},
                         {"weight", score.fires[i].weight}});
      }
      nlohmann::json collisions = nlohmann::json::array();
      for (const auto& c : s.collisions) collisions.push_back({{"robot", c.robot}, {"time_s", c.time_s}, {"with", c.with}});
      const nlohmann::json j = {
          {"scenario", o->scenario},
          {"seed", simulation.scenario().spec.seed},
          {"robots", simulation.robotCount()},
          {"sim_seconds", seconds},
          {"wall_seconds", wall_s},
          {"realtime_factor", seconds / wall_s},
          {"lidar_scans", s.lidar_scans},
          {"lidar_points_per_scan", s.lidar_scans ? static_cast<double>(s.lidar_points) / static_cast<double>(s.lidar_scans) : 0.0},
          {"lidar_rays_per_second", static_cast<double>(s.lidar_rays) / wall_s},
          {"imu_messages", s.imu_messages},
          {"altimeter_messages", s.altimeter_messages},
          {"gps_fixes", s.gps_fixes},
          {"gps_no_fix", s.gps_no_fix},
          {"thermal_frames", s.thermal_frames},
          {"planar_scans", s.planar_scans},
          {"fires_visible", visible},
          {"fires", fires},
          {"water_emitted_l", s.water_emitted_ml / 1000.0},
          {"water_on_target_l", s.water_on_target_ml / 1000.0},
          {"blankets_released", s.blankets_released},
          {"score", score.total},
          {"nominal_max", score.nominal_max},
          {"max_achievable", simulation.maxAchievable()},
          {"manual_mode", score.manual_mode},
          {"collisions", collisions},
          {"digest", fmt::format("{:016x}", s.digest.value())},
      };
      if (o->json) {
        printJson(j);
      } else {
        std::cout << fmt::format("{}: {} robots, {:.0f} s simulated in {:.1f} s (x{:.1f} real time)\n", o->scenario,
                                 simulation.robotCount(), seconds, wall_s, seconds / wall_s);
        std::cout << fmt::format("  lidar: {} scans, {:.0f} points per scan, {:.1f} M rays/s\n", s.lidar_scans,
                                 j["lidar_points_per_scan"].get<double>(), j["lidar_rays_per_second"].get<double>() / 1e6);
        std::cout << fmt::format("  thermal: {} frames; fires seen by a camera: {} of {}\n", s.thermal_frames, visible,
                                 simulation.fires().size());
        std::cout << fmt::format("  score {:.1f} of {:.0f} (at most {:.0f} without a reset){}\n", score.total, score.nominal_max,
                                 simulation.maxAchievable(), score.manual_mode ? ", manual mode" : "");
        std::cout << fmt::format("  gps: {} fixes, {} without fix; collisions: {}\n  digest {}\n", s.gps_fixes, s.gps_no_fix,
                                 s.collisions.size(), j["digest"].get<std::string>());
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
