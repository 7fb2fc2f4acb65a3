#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "brigade/core/params.hpp"

namespace brigade {
namespace {

using ::testing::HasSubstr;

struct SensorParams {
  double rate_hz = 10.0;
  int rings = 16;
  bool enabled = true;
  std::string model = "os1-16";
  Eigen::Vector3d offset = Eigen::Vector3d(0, 0, 0.1);
  void visit(ParamVisitor& v) {
    v.value("rate_hz", rate_hz, "scan rate [Hz]", {.min = 0.1, .max = 100.0});
    v.value("rings", rings, "rings", {.min = 1, .max = 128});
    v.value("enabled", enabled, "on or off");
    v.choice("model", model, "sensor model", {"os1-16", "os1-64"});
    v.value("offset", offset, "mount offset [m]");
  }
};

struct RobotParams {
  std::string name = "m600";
  double min_height = 0.5;
  double max_height = 20.0;
  SensorParams lidar;
  void visit(ParamVisitor& v) {
    v.value("name", name, "robot name");
    v.value("min_height", min_height, "lowest flight height [m]", {.min = 0.0});
    v.value("max_height", max_height, "highest flight height [m]", {.min = 0.0});
    v.check(max_height > min_height, "max_height", "must be above min_height");
    v.group("lidar", lidar, "3D LIDAR");
  }
};

struct TeamParams {
  std::vector<RobotParams> robots{RobotParams{}};
  void visit(ParamVisitor& v) { v.list("robots", robots, "the team"); }
};

TeamParams parse(const std::string& text) {
  return readParams<TeamParams>(parseYamlText(text, "team.yaml"), "team.yaml");
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Params, ReadsNestedValuesAndKeepsDefaults) {
  const auto t = parse("robots:\n  - name: a\n    lidar: {rate_hz: 20}\n  - name: b\n");
  ASSERT_EQ(t.robots.size(), 2u);
  EXPECT_EQ(t.robots[0].name, "a");
  EXPECT_EQ(t.robots[0].lidar.rate_hz, 20.0);
  EXPECT_EQ(t.robots[1].lidar.rate_hz, 10.0);
  EXPECT_EQ(t.robots[1].lidar.offset.z(), 0.1);
  EXPECT_EQ(parse("").robots.size(), 1u);
}

TEST(Params, OutOfRangeNamesFileLineKeyAndRange) {
  const auto e = errorOf("robots:\n  - name: a\n    lidar:\n      rate_hz: -3\n");
  EXPECT_THAT(e, HasSubstr("team.yaml"));
  EXPECT_THAT(e, HasSubstr("line 4"));
  EXPECT_THAT(e, HasSubstr("robots[0].lidar.rate_hz"));
  EXPECT_THAT(e, HasSubstr("[0.1, 100]"));
}

TEST(Params, UnknownKeysAreErrors) {
  EXPECT_THAT(errorOf("robots:\n  - nmae: a\n"), HasSubstr("robots[0].nmae': unknown key"));
  EXPECT_THAT(errorOf("robot: []\n"), HasSubstr("'robot': unknown key"));
}

TEST(Params, WrongTypesAreErrors) {
  EXPECT_THAT(errorOf("robots:\n  - lidar: {rings: 3.5}\n"), HasSubstr("expected an integer"));
  EXPECT_THAT(errorOf("robots:\n  - lidar: {enabled: maybe}\n"), HasSubstr("true or false"));
  EXPECT_THAT(errorOf("robots:\n  - lidar: {rate_hz: .nan}\n"), HasSubstr("finite"));
  EXPECT_THAT(errorOf("robots:\n  - lidar: {offset: [1, 2]}\n"), HasSubstr("expected 3 numbers"));
  EXPECT_THAT(errorOf("robots:\n  - lidar: {model: os2}\n"), HasSubstr("not one of: os1-16"));
  EXPECT_THAT(errorOf("robots: 3\n"), HasSubstr("expected a list"));
  EXPECT_THAT(errorOf("robots:\n  - lidar:\n"), HasSubstr("has no value"));
}

TEST(Params, CrossFieldChecks) {
  EXPECT_THAT(errorOf("robots:\n  - {min_height: 5, max_height: 2}\n"),
              HasSubstr("'robots[0].max_height': must be above min_height"));
}

TEST(Params, SyntaxErrorsNameTheLine) {
  try {
    parseYamlText("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.yaml: line"));
  }
  EXPECT_THROW(parseYamlFile("/nonexistent/file.yaml"), FileError);
}

TEST(Params, WrittenDefaultsReadBackTheSame) {
  const std::string yaml = defaultParamsYaml<TeamParams>();
  EXPECT_THAT(yaml, HasSubstr("scan rate [Hz]; range [0.1, 100]"));
  const auto t = parse(yaml);
  ASSERT_EQ(t.robots.size(), 1u);
  EXPECT_EQ(t.robots[0].lidar.rings, 16);
  EXPECT_EQ(t.robots[0].lidar.model, "os1-16");
}

}  // namespace
}  // namespace brigade
