// brigade eval ape|rpe: trajectory metrics with evo's rules (see io/trajectory_metrics.hpp).
#include <iostream>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/trajectory_metrics.hpp"
#include "commands.hpp"

namespace brigade::app {
namespace {

struct EvalOptions {
  std::string ref, est, format = "kitti", align = "none";
  double delta = 1.0;
  double max_diff = 0.01;
  bool pairs_from_reference = false;
  bool json = false;
};

nlohmann::json statsJson(const io::ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"sse", s.sse},       {"count", s.count}};
}

void printTable(const std::string& title, const io::ErrorStatistics& s) {
  std::cout << title << "\n\n";
  const std::pair<const char*, double> rows[] = {{"max", s.max},   {"mean", s.mean}, {"median", s.median}, {"min", s.min},
                                                 {"rmse", s.rmse}, {"sse", s.sse},   {"std", s.std}};
  for (const auto& [name, v] : rows) std::cout << fmt::format("{:>10}\t{:.6f}\n", name, v);
  std::cout << fmt::format("{:>10}\t{}\n", "pairs", s.count);
}

// Reads both trajectories and, for TUM, keeps the poses whose stamps associate.
std::pair<io::Trajectory, io::Trajectory> load(const EvalOptions& o) {
  const auto format = io::trajectoryFormatFromName(o.format);
  auto ref = io::readTrajectory(o.ref, format);
  auto est = io::readTrajectory(o.est, format);
  if (format == io::TrajectoryFormat::Tum) return io::associateByTime(ref, est, o.max_diff);
  if (ref.size() != est.size()) {
    throw Error(fmt::format("{} has {} poses and {} has {}: KITTI files must match pose for pose", o.ref, ref.size(), o.est, est.size()));
  }
  return {std::move(ref), std::move(est)};
}

io::AlignMode alignMode(const std::string& s) {
  if (s == "none") return io::AlignMode::None;
  if (s == "se3") return io::AlignMode::SE3;
  return io::AlignMode::Sim3;
}

}  // namespace

void addEvalCommand(CLI::App& app, Action& action) {
  auto* eval = app.add_subcommand("eval", "Trajectory error metrics (APE, RPE) that reproduce evo");
  eval->require_subcommand(1);
  auto options = std::make_shared<EvalOptions>();
  auto common = [options](CLI::App* c) {
    c->add_option("--ref", options->ref, "reference trajectory (ground truth)")->required()->check(CLI::ExistingFile);
    c->add_option("--est", options->est, "estimated trajectory")->required()->check(CLI::ExistingFile);
    c->add_option("--format", options->format, "file format")->check(CLI::IsMember({"kitti", "tum"}))->capture_default_str();
    c->add_option("--max-diff", options->max_diff, "TUM: largest time difference [s] for associating stamps")->capture_default_str();
    c->add_flag("--json", options->json, "print the result as JSON");
  };
  auto* ape = eval->add_subcommand("ape", "Absolute pose error, translation part [m]");
  common(ape);
  ape->add_option("--align", options->align, "align the estimate onto the reference first (Umeyama)")
      ->check(CLI::IsMember({"none", "se3", "sim3"}))->capture_default_str();
  ape->callback([options, &action] {
    action = [options] {
      const auto [ref, est] = load(*options);
      const auto r = io::absolutePoseError(ref, est, alignMode(options->align));
      if (options->json) {
        printJson({{"metric", "ape"}, {"relation", "translation_part"}, {"unit", "m"}, {"align", options->align},
                   {"poses", ref.size()}, {"stats", statsJson(r.stats)}, {"scale", r.alignment.scale}});
      } else {
        printTable("APE w.r.t. translation part (m)\n(" +
                       std::string(options->align == "none" ? "not aligned" : options->align == "se3" ? "with SE(3) Umeyama alignment" : "with Sim(3) Umeyama alignment") + ")",
                   r.stats);
      }
      return 0;
    };
  });
  auto* rpe = eval->add_subcommand("rpe", "Relative pose error, translation part [m], consecutive pairs delta metres apart");
  common(rpe);
  rpe->add_option("--delta", options->delta, "path length between the two poses of a pair [m]")->check(CLI::PositiveNumber)->capture_default_str();
  rpe->add_flag("--pairs-from-reference", options->pairs_from_reference, "measure the path on the reference instead of the estimate");
  rpe->callback([options, &action] {
    action = [options] {
      const auto [ref, est] = load(*options);
      const auto r = io::relativePoseError(ref, est, options->delta, options->pairs_from_reference);
      if (options->json) {
        printJson({{"metric", "rpe"}, {"relation", "translation_part"}, {"unit", "m"}, {"delta_m", options->delta},
                   {"pairs_from", options->pairs_from_reference ? "reference" : "estimate"}, {"poses", ref.size()},
                   {"stats", statsJson(r.stats)}});
      } else {
        printTable(fmt::format("RPE w.r.t. translation part (m)\nfor delta = {} (m) using consecutive pairs\n(not aligned)", options->delta), r.stats);
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
