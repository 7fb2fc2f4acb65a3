#pragma once
// The team file against the scenario: what the team was told must match what the field is
// (robots, surveyed starts). The program checks it before any simulation starts.

#include "brigade/robot/team_config.hpp"
#include "brigade/sim/scenario.hpp"

namespace brigade::app {

/// Throws FileError naming the team file when a scenario robot is missing from it, a team robot
/// is not in the scenario, or a surveyed start is more than 5 cm or 0.01 rad off the true one.
void checkTeamAgainstScenario(const robot::TeamConfig& team, const sim::Scenario& scenario);

}  // namespace brigade::app
