// The .btlog file logger against BT.CPP's FileLogger2 layout, read back by our reader; the
// console logger's lines.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "brigade/bt/console_logger.hpp"
#include "brigade/bt/file_logger.hpp"
#include "brigade/testing/testing.hpp"
#include "bt_test_nodes.hpp"

namespace brigade::bt {
namespace {

TEST(FileLogger, WritesBtCppLayoutInTreeTime) {
  brigade::testing::TempDir dir;
  BehaviorTreeFactory f;
  auto s = testing::registerTestLeaves(f);
  (*s)["a"].running_ticks = 1;
  SimClock clock(Time::fromSeconds(100.0));
  Tree tree = f.createTreeFromText(testing::wrap(R"(<Sequence><Leaf id="a"/><AlwaysSuccess/></Sequence>)"));
  tree.setClock(&clock);
  const auto path = dir / "run.btlog";
  {
    FileLogger logger(tree, path);
    tree.tickOnce();
    clock.advance(secondsToDuration(0.25));
    tree.tickOnce();
    EXPECT_EQ(logger.transitions(), 8u);
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  ASSERT_EQ(bytes.substr(0, 18), "BTCPP4-FileLogger2");
  EXPECT_EQ(static_cast<int>(bytes[18]), 1);
  std::uint32_t xml_size = 0;
  std::memcpy(&xml_size, bytes.data() + 19, 4);
  const std::string xml = bytes.substr(23, xml_size);
  EXPECT_NE(xml.find(R"(<Sequence name="Sequence" _uid="1">)"), std::string::npos) << xml;
  EXPECT_NE(xml.find(R"(_uid="3")"), std::string::npos);
  EXPECT_NE(xml.find("<TreeNodesModel>"), std::string::npos);  // with the built-in models, as BT.CPP writes it
  std::int64_t start = 0;
  std::memcpy(&start, bytes.data() + 23 + xml_size, 8);
  EXPECT_EQ(start, 100'000'000);
  EXPECT_EQ(bytes.size(), 23 + xml_size + 8 + 8 * 9);

  const BtLog log = readBtLog(path);
  EXPECT_EQ(log.tree_xml, xml);
  EXPECT_EQ(log.start_us, 100'000'000);
  ASSERT_EQ(log.transitions.size(), 8u);
  // tick 1: Sequence RUNNING, Leaf RUNNING; tick 2 (at +0.25 s): Leaf SUCCESS, AlwaysSuccess
  // SUCCESS, Sequence SUCCESS, the resets to IDLE.
  EXPECT_EQ(log.transitions[0].uid, 1);
  EXPECT_EQ(log.transitions[0].status, NodeStatus::Running);
  EXPECT_EQ(log.transitions[0].offset_us, 0);
  EXPECT_EQ(log.transitions[1].uid, 2);
  EXPECT_EQ(log.transitions[2].uid, 2);
  EXPECT_EQ(log.transitions[2].status, NodeStatus::Success);
  EXPECT_EQ(log.transitions[2].offset_us, 250'000);
  EXPECT_EQ(log.transitions.back().uid, 1);
  EXPECT_EQ(log.transitions.back().status, NodeStatus::Idle);
}

TEST(FileLogger, RejectsBadFilesWithAMessage) {
  brigade::testing::TempDir dir;
  BehaviorTreeFactory f;
  Tree tree = f.createTreeFromText(testing::wrap("<AlwaysSuccess/>"));
  EXPECT_THROW(FileLogger(tree, dir / "run.log"), FileError);
  {
    FileLogger logger(tree, dir / "ok.btlog");
    tree.tickOnce();
  }
  std::string bytes;
  {
    std::ifstream in(dir / "ok.btlog", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
  }
  std::ofstream(dir / "cut.btlog", std::ios::binary) << bytes.substr(0, bytes.size() - 4);
  try {
    readBtLog(dir / "cut.btlog");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated transition record"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "junk.btlog", std::ios::binary) << "hello";
  EXPECT_THROW(readBtLog(dir / "junk.btlog"), FileError);
}

TEST(ConsoleLogger, PrintsTransitions) {
  BehaviorTreeFactory f;
  Tree tree = f.createTreeFromText(testing::wrap(R"(<Inverter name="not"><AlwaysFailure/></Inverter>)"));
  std::ostringstream out;
  {
    ConsoleLogger logger(tree, out);
    tree.tickOnce();
  }
  EXPECT_NE(out.str().find("not                       IDLE -> RUNNING"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("AlwaysFailure             IDLE -> FAILURE"), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("-> IDLE"), std::string::npos);
}

}  // namespace
}  // namespace brigade::bt
