#include "team_check.hpp"

#include "brigade/core/error.hpp"

namespace brigade::app {

void checkTeamAgainstScenario(const robot::TeamConfig& team, const sim::Scenario& scenario) {
  for (const auto& r : scenario.spec.robots) {
    const robot::TeamRobot* t = team.find(r.name);
    if (!t) failFile(team.file, "robot '{}' of scenario {} is not in the team file", r.name, scenario.file.string());
    const double dp = (t->start - r.start).norm(), dy = std::abs(angleDifference(t->yaw, r.yaw));
    if (dp > 0.05 || dy > 0.01)
      failFile(team.file,
               "robot '{}': surveyed start ({:.2f}, {:.2f}, {:.2f}) yaw {:.3f} disagrees with the scenario's ({:.2f}, {:.2f}, "
               "{:.2f}) yaw {:.3f} in {}",
               r.name, t->start.x(), t->start.y(), t->start.z(), t->yaw, r.start.x(), r.start.y(), r.start.z(), r.yaw,
               scenario.file.string());
  }
  for (const auto& t : team.robots) {
    bool found = false;
    for (const auto& r : scenario.spec.robots) found |= r.name == t.name;
    if (!found) failFile(team.file, "robot '{}' is not in scenario {}", t.name, scenario.file.string());
  }
}

}  // namespace brigade::app
