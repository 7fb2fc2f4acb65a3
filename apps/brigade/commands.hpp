#pragma once
// Each subcommand registers itself on the CLI11 app and leaves the work to run after parsing.

#include <functional>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace brigade::app {

/// The action chosen on the command line; returns the exit code.
using Action = std::function<int()>;

void addEvalCommand(CLI::App& app, Action& action);
void addMapCommand(CLI::App& app, Action& action);
void addSimCommand(CLI::App& app, Action& action);
void addBenchCommand(CLI::App& app, Action& action);
void addPlanCommand(CLI::App& app, Action& action);
void addBtCommand(CLI::App& app, Action& action);
void addRegisterCommand(CLI::App& app, Action& action);
/// `brigade map build`, under the `map` subcommand.
void addMapBuildCommand(CLI::App* map, Action& action);
void addLocalizeCommand(CLI::App& app, Action& action);
void addFireCommand(CLI::App& app, Action& action);
/// `brigade trial` and `brigade eval-trials`.
void addTrialCommand(CLI::App& app, Action& action);

/// Prints `j` to stdout, indented, with a final newline.
void printJson(const nlohmann::json& j);

}  // namespace brigade::app
