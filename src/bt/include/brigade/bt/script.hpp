#pragma once
// BT.CPP's script language (Script, ScriptCondition, Precondition and the _skipIf/_post/...
// attributes): assignment (:= creates, = needs an existing entry, += -= *= /=), arithmetic,
// bitwise and logic operators, chained comparisons, string concatenation `..`, the ternary
// `c ? a : b`, several statements separated by ';'. Numbers compute as doubles and == compares
// within float epsilon, as BT.CPP does; && and || evaluate both sides (BT.CPP does not short-circuit).
//
// A script is parsed once when its node is created; blackboard entries it names are looked up on
// first use and then kept.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "brigade/bt/blackboard.hpp"
#include "brigade/bt/value.hpp"

namespace brigade::bt {

/// A parse or run-time error; what() is BT.CPP's wording ("Variable not found: x").
class ScriptError : public Error {
 public:
  using Error::Error;
};

/// Names a script may use as integer constants (BT.CPP's registered scripting enums).
using ScriptEnums = std::map<std::string, std::int64_t, std::less<>>;

struct ScriptContext {
  Blackboard* blackboard = nullptr;
  const ScriptEnums* enums = nullptr;
  Time now;  ///< stamps the entries a script writes
};

class Script {
 public:
  Script() = default;
  /// Parses `code`; throws ScriptError ("Parse error at position 3: ...", "Empty Script").
  static Script parse(std::string_view code);
  /// Runs every statement and returns the last one's value; throws ScriptError.
  Value evaluate(ScriptContext& ctx) const;
  /// evaluate() read as a condition: a non-zero number or a non-empty string.
  bool evaluateCondition(ScriptContext& ctx) const;
  const std::string& code() const { return code_; }
  bool empty() const { return statements_.empty(); }

 private:
  enum class Op : std::uint8_t {
    Literal, Name, Negate, Complement, Not,
    Plus, Minus, Times, Div, Concat, BitAnd, BitOr, BitXor, And, Or,
    Compare, Ternary, Assign
  };
  enum class Cmp : std::uint8_t { Eq, Ne, Lt, Gt, Le, Ge };
  enum class AssignOp : std::uint8_t { Create, Existing, Plus, Minus, Times, Div };
  struct Expr {
    Op op = Op::Literal;
    AssignOp assign = AssignOp::Create;
    Value literal;
    std::string name;
    int a = -1, b = -1, c = -1;
    std::vector<int> operands;  ///< chained comparison
    std::vector<Cmp> cmps;
    mutable Blackboard* cached_board = nullptr;  ///< the entry found on first use, per blackboard
    mutable Blackboard::Entry* cached_entry = nullptr;
  };
  friend class ScriptParser;
  Value eval(int i, ScriptContext& ctx) const;
  Value evalAssign(const Expr& e, ScriptContext& ctx) const;
  Blackboard::Entry* lookup(const Expr& e, ScriptContext& ctx) const;

  std::string code_;
  std::vector<Expr> nodes_;
  std::vector<int> statements_;
};

/// Parses `code` and reports the error, if any, without throwing (empty when valid).
std::string validateScript(std::string_view code);

}  // namespace brigade::bt
