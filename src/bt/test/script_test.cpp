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

TEST_F(ScriptTest, CasesFromBtCppsScriptParserTest) {
  // The outcomes BT.CPP's own tests expect, checked here on our implementation.
  EXPECT_DOUBLE_EQ(num("x:= 3; y:=5; x+y"), 8.0);
  EXPECT_THROW(run("x /= 2"), ScriptError);  // 1.5 does not fit the integer entry x
  bb = Blackboard::create();
  run("x := 3; y := 5");
  EXPECT_DOUBLE_EQ(num("x += 1"), 4.0);
  EXPECT_DOUBLE_EQ(num("x *= 2"), 8.0);
  EXPECT_DOUBLE_EQ(num("y ^ x"), 5 ^ 8);
  EXPECT_THROW(run("y ^ 5.1"), ScriptError);
  EXPECT_EQ(run("A:='hello'; B:=' '; C:='world'; A+B+C").asString(), "hello world");
  EXPECT_THROW(run("x=A"), ScriptError);    // a string into a number
  EXPECT_THROW(run("x='msg'"), ScriptError);
  EXPECT_THROW(run("A=1.0"), ScriptError);  // a number into a string
  EXPECT_THROW(run(" 'hello' = 'world' "), ScriptError);
  const auto before = bb->keys().size();
  EXPECT_THROW(run("new_var=69"), ScriptError);
  EXPECT_EQ(bb->keys().size(), before);  // `=` does not create
  EXPECT_EQ(num(" par1:='3'; par2:=3; par1==par2"), 1);
  EXPECT_EQ(num(" par1:='3'; par2:=4; par1!=par2"), 1);
  run("v1 := true; v2 := false");
  EXPECT_EQ(bb->get<int>("v1"), 1);
  EXPECT_EQ(num(" v2 = !v2 "), 1);
  EXPECT_EQ(num("v1 && v2"), 1);
  EXPECT_EQ(run(" 'true' ").asString(), "true");
  for (const char* bad : {"0X100g", "0X100.", "3foo", "65.", "65.43foo"}) EXPECT_NE(validateScript(bad), "") << bad;
  run("E1 := RED; E2 := RED; E3 := BLUE");
  EXPECT_EQ(num("E1 == E2"), 1);
  EXPECT_EQ(num("E1 != E3"), 1);
}

TEST_F(ScriptTest, EmptyEntriesAreNotInitialized) {
  bb->createEntry("empty", anyType());
  EXPECT_THROW(run("empty + 1"), ScriptError);
}

}  // namespace
}  // namespace brigade::bt
