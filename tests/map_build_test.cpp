// The prior-map workflow as a user runs it: `brigade map build` on the default arena for a short
// flight writes the map, the trajectories and the calibrations, whose known answers the simulator
// has (the GPS frame is the arena's ENU; the compass offset is minus its bias and mean distortion).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "brigade/io/octomap_io.hpp"
#include "brigade/map/likelihood_grid.hpp"
#include "brigade/map/prior_map_calibration.hpp"
#include "brigade/map/voxel_grid.hpp"
#include "brigade/testing/testing.hpp"

namespace brigade {
namespace {

const std::filesystem::path kSource = BRIGADE_SOURCE_DIR;

/// Runs the program; returns its exit code and fills `out` with its stdout (and its stderr when
/// `with_stderr`).
int run(const std::string& args, std::string& out, bool with_stderr = false) {
  return testing::runCommand(std::string(BRIGADE_PROGRAM) + " " + args, out, with_stderr);
}

TEST(MapBuild, AShortFlightWritesTheMapAndCalibrationsNearTheirKnownAnswers) {
  testing::TempDir dir;
  std::string out;
  const int code = run("map build --scenario " + (kSource / "scenarios/mbzirc2020_c3/default.yaml").string() + " --out " +
                           (dir / "prior").string() + " --max-seconds 20 --json",
                       out);
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out);
  for (const char* f : {"map.bt", "map.pcd", "trajectory_est.tum", "trajectory_true.tum", "calibration.yaml"})
    EXPECT_TRUE(std::filesystem::exists(dir / "prior" / f)) << f;
  const auto leaves = io::readOctomap(dir / "prior/map.bt");
  EXPECT_GT(leaves.occupied.size(), 1000u);
  EXPECT_GT(leaves.free.size(), 1000u);  // ray insertion
  const auto cal = map::loadPriorMapCalibration(dir / "prior/calibration.yaml");
  // 20 s of fixes with metres of noise along a short path: the transform to a few decimetres.
  EXPECT_LT(cal.gps_to_map_xy.norm(), 0.6);
  EXPECT_LT(std::abs(cal.gps_to_map_yaw_rad), 0.05);
  EXPECT_NEAR(cal.compass_offset_rad, j["calibration"]["known_compass_offset_rad"].get<double>(), 0.01);
  // The prior-map workflow: the planners and the localization's likelihood grid read DIR/map.bt
  // as it is.
  const auto grid = map::voxelGridFromOctomap(leaves);
  const auto likelihood = map::LikelihoodGrid::build(grid, 0.1);
  EXPECT_GT(likelihood.geometry().cellCount(), 0u);
  std::string plan;
  EXPECT_EQ(run("plan --map " + (dir / "prior/map.bt").string() + " --from -4,-12,2 --to 6,-9,3 --json", plan), 0) << plan;
  EXPECT_NE(plan.find("\"found\": true"), std::string::npos) << plan;
  // Odometry over the first metres of both routes.
  EXPECT_LT(j["max_error_m"].get<double>(), 0.3);
  EXPECT_GT(j["map_points"].get<double>(), 10000);
  EXPECT_LT(j["map_accuracy_m"].get<double>(), 0.1);
}

TEST(MapBuild, ATeamFileThatDisagreesWithTheFieldIsRefusedBeforeAnySimulation) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "onboard");
  for (const char* p : {"m600", "m210", "siar"})
    std::filesystem::copy(kSource / "scenarios/mbzirc2020_c3/onboard" / (std::string(p) + ".yaml"), dir / "onboard" / (std::string(p) + ".yaml"));
  std::ofstream(dir / "team.yaml") << "datum: [24.4167, 54.4350, 5.0]\nrobots:\n"
                                      "  - {name: m600, onboard: onboard/m600.yaml, start: [-4.0, -12.0, 0.0], yaw: 1.5708}\n"
                                      "  - {name: m210_1, onboard: onboard/m210.yaml, start: [-1.0, -11.0, 0.0], yaw: 1.5708}\n"
                                      "  - {name: m210_2, onboard: onboard/m210.yaml, start: [2.0, -12.0, 0.0], yaw: 1.5708}\n"
                                      "  - {name: siar, onboard: onboard/siar.yaml, start: [-7.2, -8.0, 0.0], yaw: 1.5708}\n";
  std::string out;
  const int code = run("map build --scenario " + (kSource / "scenarios/mbzirc2020_c3/default.yaml").string() + " --team " +
                           (dir / "team.yaml").string() + " --out " + (dir / "prior").string(),
                       out, true);
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("team.yaml: robot 'm210_1': surveyed start"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "prior/map.bt"));
}

}  // namespace
}  // namespace brigade
