// brigade: the one command-line program of the Brigade stack.
#include <iostream>

#include "brigade/core/error.hpp"
#include "brigade/core/log.hpp"
#include "commands.hpp"

namespace brigade::app {

void printJson(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace brigade::app

int main(int argc, char** argv) {
  CLI::App app{"Brigade: a robot team that finds and puts out fires (MBZIRC 2020 Challenge 3).\n"
               "Every subcommand that measures something prints JSON with --json."};
  app.set_version_flag("--version", std::string("brigade ") + BRIGADE_VERSION);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off (logs go to stderr)");
  app.require_subcommand(1);
  brigade::app::Action action;
  brigade::app::addEvalCommand(app, action);
  brigade::app::addMapCommand(app, action);
  brigade::app::addSimCommand(app, action);
  brigade::app::addBenchCommand(app, action);
  brigade::app::addPlanCommand(app, action);
  brigade::app::addBtCommand(app, action);
  brigade::app::addRegisterCommand(app, action);
  brigade::app::addLocalizeCommand(app, action);
  brigade::app::addFireCommand(app, action);
  brigade::app::addTrialCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    brigade::setLogLevel(log_level);
    return action ? action() : 0;
  } catch (const brigade::Error& e) {
    std::cerr << "brigade: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "brigade: internal error: " << e.what() << "\n";
    return 2;
  }
}
