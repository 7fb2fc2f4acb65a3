// Re-tasking end to end (issue 13): in tests/data/trial/retask/, m210_1 flies past a facade fire
// its mission does not go for and reports it unclaimed; the station offers it, m210_2 (the only
// robot with a tree for it) bids its planner's path cost, is awarded it, attacks it and then
// resumes its own mission. Fast mode, the prior map from `map truth`.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "brigade/testing/testing.hpp"

namespace brigade {
namespace {

const std::filesystem::path kData = std::filesystem::path(BRIGADE_SOURCE_DIR) / "tests/data/trial/retask";

/// timeline.csv rows: robot -> "task outcome" in order.
std::map<std::string, std::vector<std::string>> timeline(const std::filesystem::path& out) {
  std::map<std::string, std::vector<std::string>> rows;
  std::ifstream in(out / "timeline.csv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    if (f.size() >= 5) rows[f[0]].push_back(f[1] + " " + f[4]);
  }
  return rows;
}

TEST(Retask, AFireOneRobotReportsIsAwardedToAnotherThatAttacksItAndResumesItsMission) {
  testing::TempDir dir;
  const std::string program = BRIGADE_PROGRAM;
  std::string text;
  ASSERT_EQ(testing::runCommand(program + " map truth --scenario " + (kData / "retask.yaml").string() + " --out " + (dir / "map").string(), text, true), 0)
      << text;
  ASSERT_EQ(testing::runCommand(program + " trial --scenario " + (kData / "retask.yaml").string() + " --fast --prior-map " + (dir / "map").string() +
                                    " --out " + (dir / "run").string() + " --json",
                                text),
            0)
      << text;
  const auto r = nlohmann::json::parse(text);

  // The award: the fire m210_1 reported went to m210_2, from a re-task.
  ASSERT_GE(r["retask"]["awards"].size(), 1u) << r["retask"].dump();
  const auto& award = r["retask"]["awards"][0];
  EXPECT_EQ(award["robot"], "m210_2");
  EXPECT_EQ(award["reported_by"], "m210_1");
  EXPECT_EQ(award["fire"], "facade_south_0");
  EXPECT_EQ(award["tree"], "OfferedFacadeFire");
  EXPECT_TRUE(award["accepted"].get<bool>());
  EXPECT_GT(award["path_cost_m"].get<double>(), 0.0);
  bool allocated = false;
  for (const auto& a : r["allocation"]["m210_2"])
    allocated = allocated || (a["fire"] == "facade_south_0" && a["retask"].get<bool>() && a["attacked"].get<bool>());
  EXPECT_TRUE(allocated) << r["allocation"].dump();
  EXPECT_TRUE(r["allocation"]["m210_1"].empty()) << "the reporter attacked nothing";

  // m210_2's FireExtinguish ran on that fire, and its own mission went on afterwards (home and
  // land); m210_1 finished its own mission.
  const auto rows = timeline(dir / "run");
  ASSERT_TRUE(rows.count("m210_2"));
  const auto& helper = rows.at("m210_2");
  const auto attack = std::find(helper.begin(), helper.end(), "fire_extinguish succeeded");
  ASSERT_NE(attack, helper.end()) << ::testing::PrintToString(helper);
  EXPECT_NE(std::find(attack, helper.end(), "go_to_goal succeeded"), helper.end()) << ::testing::PrintToString(helper);
  EXPECT_EQ(helper.back(), "land succeeded") << ::testing::PrintToString(helper);
  ASSERT_TRUE(rows.count("m210_1"));
  EXPECT_EQ(rows.at("m210_1").back(), "land succeeded");
  EXPECT_EQ(std::count(rows.at("m210_1").begin(), rows.at("m210_1").end(), "fire_extinguish succeeded"), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "run/m210_2.2.btlog")) << "the re-task mission's own log";

  // The fire's `by` names the second robot.
  ASSERT_EQ(r["fires"].size(), 1u);
  ASSERT_FALSE(r["fires"][0]["by"].empty());
  EXPECT_EQ(r["fires"][0]["by"][0]["robot"], "m210_2");
  EXPECT_GT(r["score"].get<double>(), 0.0);
  EXPECT_TRUE(r["collisions"].empty()) << r["collisions"].dump();
}

}  // namespace
}  // namespace brigade
