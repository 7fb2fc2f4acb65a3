// BT.CPP's script language: precedence, types, comparisons, assignments and errors
// (after BT.CPP's gtest_parse_script).
#include <gtest/gtest.h>

#include "brigade/bt/script.hpp"

namespace brigade::bt {
namespace {

struct ScriptTest : ::testing::Test {
  Blackboard::Ptr bb = Blackboard::create();
  ScriptEnums enums{{"RED", 1}, {"BLUE", 2}};
  Value run(const std::string& code) {
    ScriptContext ctx{bb.get(), &enums, {}};
    return Script::parse(code).evaluate(ctx);
  }
  double num(const std::string& code) { return run(code).toReal(); }
};

TEST_F(ScriptTest, ArithmeticAndPrecedence) {
  EXPECT_DOUBLE_EQ(num("1 + 2 * 3"), 7);
  EXPECT_DOUBLE_EQ(num("(1 + 2) * 3"), 9);
  EXPECT_DOUBLE_EQ(num("-2 * -3"), 6);
  EXPECT_DOUBLE_EQ(num("7 / 2"), 3.5);  // doubles, not integer division
  EXPECT_DOUBLE_EQ(num("0x10 + 1"), 17);
  EXPECT_DOUBLE_EQ(num("6 & 3"), 2);
  EXPECT_DOUBLE_EQ(num("6 | 3"), 7);
  EXPECT_DOUBLE_EQ(num("6 ^ 3"), 5);
  EXPECT_DOUBLE_EQ(num("~0"), -1);
  EXPECT_DOUBLE_EQ(num("1e3 + 0.5"), 1000.5);
  EXPECT_DOUBLE_EQ(num("RED + BLUE"), 3);
}

TEST_F(ScriptTest, ComparisonsLogicAndTernary) {
  EXPECT_EQ(num("1 < 2 < 3"), 1);    // chained: 1 < 2 and 2 < 3
  EXPECT_EQ(num("3 > 2 > 2"), 0);
  EXPECT_EQ(num("0.1 + 0.2 == 0.3"), 1);  // within float epsilon
  EXPECT_EQ(num("true && false || true"), 1);
  EXPECT_EQ(num("!true"), 0);
  EXPECT_EQ(num("'abc' < 'abd'"), 1);
  EXPECT_EQ(num("'2.5' == 2.5"), 1);  // a string compared with a number is read as a number
  EXPECT_EQ(run("1 > 2 ? 'yes' : 'no'").asString(), "no");
  EXPECT_EQ(run("'' ? 1 : 2").toReal(), 2);
}

TEST_F(ScriptTest, StringsAndConcatenation) {
  EXPECT_EQ(run("'a' + 'b'").asString(), "ab");
  EXPECT_EQ(run("'n=' .. 2").asString(), "n=2");
  EXPECT_EQ(run("'x=' .. 1.5").asString(), "x=1.500000");  // BT.CPP's std::to_string
  EXPECT_THROW(run("'a' - 'b'"), ScriptError);
  EXPECT_THROW(run("-'a'"), ScriptError);
}

TEST_F(ScriptTest, AssignmentsKeepTheEntryType) {
  run("x := 1; x += 2; x *= 2");
  EXPECT_EQ(bb->getEntry("x")->value.kind(), Value::Kind::Integer);
  EXPECT_EQ(bb->get<int>("x"), 6);
  EXPECT_THROW(run("x = 2.5"), ScriptError);  // an integer entry cannot hold 2.5
  run("s := 'a'; s += 'b'");
  EXPECT_EQ(bb->get<std::string>("s"), "ab");
  bb->createEntry("typed", typeOf<double>());
  run("typed := '3.25'");  // a string converted to the entry's type
  EXPECT_DOUBLE_EQ(*bb->get<double>("typed"), 3.25);
  EXPECT_EQ(run("y := 5").toReal(), 5);  // an assignment's value is the stored value
}

TEST_F(ScriptTest, ErrorsSayWhatIsWrong) {
  auto message = [&](const std::string& code) {
    try {
      run(code);
    } catch (const ScriptError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("missing + 1").find("Variable not found: missing"), std::string::npos);
  EXPECT_NE(message("nope = 1").find("doesn't exist, yet"), std::string::npos);
  EXPECT_NE(message("1 +").find("Expected operand at position 3"), std::string::npos);
  EXPECT_NE(message("(1 + 2").find("expected ')'"), std::string::npos);
  EXPECT_NE(message("'open").find("Invalid token"), std::string::npos);
  EXPECT_NE(message("3abc").find("Invalid token '3abc'"), std::string::npos);
  EXPECT_NE(message("1.5 & 1").find("not an integer"), std::string::npos);
  EXPECT_NE(message("").find("Empty Script"), std::string::npos);
  EXPECT_NE(message("1 = 2").find("not a blackboard entry"), std::string::npos);
  EXPECT_EQ(validateScript("a := 1; b := a * 2"), "");
  EXPECT_NE(validateScript("a := ;"), "");
}

TEST_F(ScriptTest, EmptyEntriesAreNotInitialized) {
  bb->createEntry("empty", anyType());
  EXPECT_THROW(run("empty + 1"), ScriptError);
}

}  // namespace
}  // namespace brigade::bt
