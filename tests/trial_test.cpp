// brigade trial end to end on small trials (fast mode, the prior map from `map truth` so the
// default run stays short): a one-UAV trial scores, collides with nothing and leaves a complete
// timeline; the same seed gives the same result.json and .btlog files; a 60 s outage between the
// station and the robots does not stop two UAVs from finishing apart.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "brigade/testing/testing.hpp"

namespace brigade {
namespace {

const std::filesystem::path kData = std::filesystem::path(BRIGADE_SOURCE_DIR) / "tests/data/trial/short";

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `brigade trial` on `scenario` into `out` with a prior map made by `map truth`.
nlohmann::json trial(const testing::TempDir& dir, const std::string& scenario, const std::filesystem::path& out, int threads = 0) {
  const std::string program = BRIGADE_PROGRAM;
  std::string text;
  if (!std::filesystem::exists(dir / "map/map.bt")) {
    const int code = testing::runCommand(program + " map truth --scenario " + (kData / scenario).string() + " --out " + (dir / "map").string(), text, true);
    EXPECT_EQ(code, 0) << text;
  }
  const int code = testing::runCommand(program + " trial --scenario " + (kData / scenario).string() + " --fast --prior-map " + (dir / "map").string() +
                                           " --out " + out.string() + " --threads " + std::to_string(threads) + " --json",
                                       text);
  EXPECT_EQ(code, 0) << text;
  return code == 0 ? nlohmann::json::parse(text) : nlohmann::json::object();
}

/// timeline.csv rows: robot -> the tasks it ran with their outcomes.
std::map<std::string, std::vector<std::string>> timeline(const std::filesystem::path& out) {
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream in(readFile(out / "timeline.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "robot,task,start_s,end_s,outcome,message");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    EXPECT_GE(f.size(), 5u) << line;
    if (f.size() >= 5) rows[f[0]].push_back(f[1] + " " + f[4]);
  }
  return rows;
}

TEST(Trial, AOneUavTrialScoresWithoutCollisionAndLeavesACompleteTimeline) {
  testing::TempDir dir;
  const auto r = trial(dir, "short.yaml", dir / "run");
  ASSERT_TRUE(r.contains("score"));
  EXPECT_GT(r["score"].get<double>(), 5.0);  // the facade fire (weight 14) mostly hit
  EXPECT_TRUE(r["collisions"].empty()) << r["collisions"].dump();
  ASSERT_EQ(r["fires"].size(), 1u);
  EXPECT_EQ(r["fires"][0]["by"][0]["robot"], "m210_1");
  EXPECT_LT(r["localization_rmse_m"]["m210_1"].get<double>(), 0.3);
  const auto rows = timeline(dir / "run");
  const std::vector<std::string> expected = {"take_off succeeded", "fire_detection_3d succeeded", "follow_path preempted",
                                             "go_to_goal succeeded", "fire_extinguish succeeded", "go_to_goal succeeded", "land succeeded"};
  EXPECT_EQ(rows.at("m210_1"), expected);
  for (const char* f : {"result.json", "timing.json", "m210_1.btlog", "trajectory_est_m210_1.tum", "trajectory_true_m210_1.tum"})
    EXPECT_TRUE(std::filesystem::exists(dir / "run" / f)) << f;
}

TEST(Trial, TheSameSeedGivesTheSameResultAndBtlogsWithOneAndTwoThreads) {
  testing::TempDir dir;
  auto a = trial(dir, "short.yaml", dir / "a", 1);
  auto b = trial(dir, "short.yaml", dir / "b", 2);
  for (auto* j : {&a, &b}) {
    j->erase("wall_seconds");
    j->erase("out");
  }
  EXPECT_EQ(a, b);
  EXPECT_EQ(readFile(dir / "a/m210_1.btlog"), readFile(dir / "b/m210_1.btlog"));
  EXPECT_EQ(readFile(dir / "a/timeline.csv"), readFile(dir / "b/timeline.csv"));
}

TEST(Trial, TwoUavsFinishAndKeepApartThroughASixtySecondStationOutage) {
  testing::TempDir dir;
  const auto r = trial(dir, "outage.yaml", dir / "run");
  ASSERT_TRUE(r.contains("score"));
  EXPECT_TRUE(r["collisions"].empty()) << r["collisions"].dump();
  ASSERT_FALSE(r["min_uav_separation_m"].is_null());
  EXPECT_GE(r["min_uav_separation_m"].get<double>(), 3.0);
  // One UAV in the take-off zone at a time: the second launched after the first.
  ASSERT_EQ(r["launches"].size(), 2u);
  EXPECT_EQ(r["launches"][0]["robot"], "m210_1");
  EXPECT_GT(r["launches"][1]["time_s"].get<double>(), r["launches"][0]["time_s"].get<double>() + 3.0);
  // Both finished their missions (they ended on the ground) while the station was cut off.
  const auto rows = timeline(dir / "run");
  for (const char* robot : {"m210_1", "m210_2"}) {
    ASSERT_TRUE(rows.count(robot)) << robot;
    EXPECT_EQ(rows.at(robot).back(), "land succeeded") << robot;
  }
  EXPECT_GT(r["score"].get<double>(), 5.0);
}

}  // namespace
}  // namespace brigade
