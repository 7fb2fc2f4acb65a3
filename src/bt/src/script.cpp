#include "brigade/bt/script.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace brigade::bt {

namespace {

enum class Tok : std::uint8_t {
  End, Error, Integer, Real, String, Boolean, Identifier,
  Plus, Minus, Star, Slash, DotDot, Amp, Pipe, Caret, Tilde, Bang, AmpAmp, PipePipe,
  EqEq, BangEq, Less, Greater, LessEq, GreaterEq,
  ColonEq, Eq, PlusEq, MinusEq, StarEq, SlashEq, Question, Colon, LParen, RParen, Semicolon
};

struct Token {
  Tok type;
  std::string_view text;
  std::size_t pos;
};

bool identStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '@'; }
bool identChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  std::size_t i = 0;
  const std::size_t n = s.size();
  auto garbage = [&] {
    while (i < n && (identChar(s[i]) || s[i] == '.')) ++i;
  };
  while (i < n) {
    const char c = s[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
      continue;
    }
    const std::size_t start = i;
    if (c == '\'') {
      ++i;
      while (i < n && s[i] != '\'') ++i;
      if (i < n) {
        out.push_back({Tok::String, s.substr(start + 1, i - start - 1), start});
        ++i;
      } else {
        out.push_back({Tok::Error, s.substr(start), start});
      }
      continue;
    }
    if (digit(c)) {
      bool real = false, bad = false;
      if (c == '0' && i + 1 < n && (s[i + 1] == 'x' || s[i + 1] == 'X')) {
        i += 2;
        if (i >= n || !std::isxdigit(static_cast<unsigned char>(s[i]))) bad = true;
        while (i < n && std::isxdigit(static_cast<unsigned char>(s[i]))) ++i;
        if (i < n && (s[i] == '.' || identChar(s[i]))) bad = true, garbage();
      } else {
        while (i < n && digit(s[i])) ++i;
        if (i < n && s[i] == '.') {
          if (i + 1 < n && s[i + 1] == '.') {
            // "1..2": an integer followed by the concatenation operator
          } else if (i + 1 < n && digit(s[i + 1])) {
            real = true;
            ++i;
            while (i < n && digit(s[i])) ++i;
          } else {
            bad = true;
            ++i;
            garbage();
          }
        }
        if (!bad && i < n && (s[i] == 'e' || s[i] == 'E')) {
          real = true;
          ++i;
          if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
          if (i >= n || !digit(s[i])) bad = true;
          while (i < n && digit(s[i])) ++i;
        }
        if (!bad && i < n && identStart(s[i])) {
          bad = true;
          while (i < n && identChar(s[i])) ++i;
        }
      }
      out.push_back({bad ? Tok::Error : real ? Tok::Real : Tok::Integer, s.substr(start, i - start), start});
      continue;
    }
    if (identStart(c)) {
      ++i;
      while (i < n && identChar(s[i])) ++i;
      const std::string_view text = s.substr(start, i - start);
      out.push_back({(text == "true" || text == "false") ? Tok::Boolean : Tok::Identifier, text, start});
      continue;
    }
    if (i + 1 < n) {
      const char d = s[i + 1];
      Tok two = Tok::Error;
      if (c == '.' && d == '.') two = Tok::DotDot;
      else if (c == '&' && d == '&') two = Tok::AmpAmp;
      else if (c == '|' && d == '|') two = Tok::PipePipe;
      else if (c == '=' && d == '=') two = Tok::EqEq;
      else if (c == '!' && d == '=') two = Tok::BangEq;
      else if (c == '<' && d == '=') two = Tok::LessEq;
      else if (c == '>' && d == '=') two = Tok::GreaterEq;
      else if (c == ':' && d == '=') two = Tok::ColonEq;
      else if (c == '+' && d == '=') two = Tok::PlusEq;
      else if (c == '-' && d == '=') two = Tok::MinusEq;
      else if (c == '*' && d == '=') two = Tok::StarEq;
      else if (c == '/' && d == '=') two = Tok::SlashEq;
      if (two != Tok::Error) {
        out.push_back({two, s.substr(start, 2), start});
        i += 2;
        continue;
      }
    }
    Tok one = Tok::Error;
    switch (c) {
      case '+': one = Tok::Plus; break;
      case '-': one = Tok::Minus; break;
      case '*': one = Tok::Star; break;
      case '/': one = Tok::Slash; break;
      case '&': one = Tok::Amp; break;
      case '|': one = Tok::Pipe; break;
      case '^': one = Tok::Caret; break;
      case '~': one = Tok::Tilde; break;
      case '!': one = Tok::Bang; break;
      case '<': one = Tok::Less; break;
      case '>': one = Tok::Greater; break;
      case '=': one = Tok::Eq; break;
      case '?': one = Tok::Question; break;
      case ':': one = Tok::Colon; break;
      case '(': one = Tok::LParen; break;
      case ')': one = Tok::RParen; break;
      case ';': one = Tok::Semicolon; break;
      default: break;
    }
    out.push_back({one, s.substr(start, 1), start});
    ++i;
  }
  out.push_back({Tok::End, {}, n});
  return out;
}

// Binding powers, loosest first: assignment, ternary, ||, &&, comparison, | ^, &, + - .., * /, prefix.
constexpr int kAssignBP = 2, kTernaryBP = 4, kCompareBP = 10, kPrefixBP = 20;

int leftBP(Tok t) {
  switch (t) {
    case Tok::ColonEq: case Tok::Eq: case Tok::PlusEq: case Tok::MinusEq: case Tok::StarEq: case Tok::SlashEq: return kAssignBP;
    case Tok::Question: return kTernaryBP;
    case Tok::PipePipe: return 6;
    case Tok::AmpAmp: return 8;
    case Tok::EqEq: case Tok::BangEq: case Tok::Less: case Tok::Greater: case Tok::LessEq: case Tok::GreaterEq: return kCompareBP;
    case Tok::Pipe: case Tok::Caret: return 12;
    case Tok::Amp: return 14;
    case Tok::Plus: case Tok::Minus: case Tok::DotDot: return 16;
    case Tok::Star: case Tok::Slash: return 18;
    default: return -1;
  }
}

bool isComparison(Tok t) { return t == Tok::EqEq || t == Tok::BangEq || t == Tok::Less || t == Tok::Greater || t == Tok::LessEq || t == Tok::GreaterEq; }
bool isAssignment(Tok t) { return leftBP(t) == kAssignBP; }

std::string numberText(const Value& v) {
  // BT.CPP turns numbers into text with std::to_string ("1.000000" for a double).
  if (v.kind() == Value::Kind::Real) return std::to_string(v.asRealUnchecked());
  if (v.kind() == Value::Kind::Integer) return std::to_string(v.asInteger());
  if (v.kind() == Value::Kind::Bool) return v.asBool() ? "1" : "0";
  return v.asString();
}

double stringToDouble(const Value& v, const ScriptContext& ctx) {
  const std::string& s = v.asString();
  if (s == "true") return 1.0;
  if (s == "false") return 0.0;
  if (ctx.enums)
    if (auto it = ctx.enums->find(s); it != ctx.enums->end()) return static_cast<double>(it->second);
  try {
    return detail::parseReal(s);
  } catch (const ConversionError&) {
    throw ScriptError(fmt::format("Cannot convert the string '{}' to a number", s));
  }
}

std::int64_t toInteger(double d) {
  if (!std::isfinite(d) || std::floor(d) != d || std::abs(d) > 9.2e18) throw ConversionError("not an integer");
  return static_cast<std::int64_t>(d);
}

}  // namespace

class ScriptParser {
 public:
  ScriptParser(std::vector<Token> tokens, Script& out) : t_(std::move(tokens)), out_(out) {}

  void parseAll() {
    while (peek().type != Tok::End) {
      out_.statements_.push_back(expr(0));
      while (peek().type == Tok::Semicolon) advance();
    }
  }

 private:
  using Op = Script::Op;
  const Token& peek() const { return t_[i_]; }
  const Token& advance() {
    const Token& k = t_[i_];
    if (k.type != Tok::End) ++i_;
    return k;
  }
  [[noreturn]] void fail(const char* what) const {
    throw ScriptError(fmt::format("Parse error at position {}: {} (got '{}')", peek().pos, what, peek().text));
  }
  int add(Script::Expr e) {
    out_.nodes_.push_back(std::move(e));
    return static_cast<int>(out_.nodes_.size()) - 1;
  }
  int unary(Op op) {
    advance();
    Script::Expr e;
    e.op = op;
    e.a = expr(kPrefixBP);
    return add(std::move(e));
  }
  int prefix() {
    const Token tok = peek();
    switch (tok.type) {
      case Tok::Minus: return unary(Op::Negate);
      case Tok::Tilde: return unary(Op::Complement);
      case Tok::Bang: return unary(Op::Not);
      case Tok::LParen: {
        advance();
        const int e = expr(0);
        if (peek().type != Tok::RParen) fail("expected ')'");
        advance();
        return e;
      }
      case Tok::Boolean: {
        advance();
        Script::Expr e;
        e.literal = Value(tok.text == "true" ? 1.0 : 0.0);  // BT.CPP's booleans are the numbers 1 and 0
        return add(std::move(e));
      }
      case Tok::Integer: {
        advance();
        std::int64_t v = 0;
        const bool hex = tok.text.size() > 2 && tok.text[0] == '0' && (tok.text[1] == 'x' || tok.text[1] == 'X');
        const auto [p, ec] = hex ? std::from_chars(tok.text.data() + 2, tok.text.data() + tok.text.size(), v, 16)
                                 : std::from_chars(tok.text.data(), tok.text.data() + tok.text.size(), v, 10);
        if (ec != std::errc()) throw ScriptError(fmt::format("Integer out of range '{}' at position {}", tok.text, tok.pos));
        Script::Expr e;
        e.literal = Value(v);
        return add(std::move(e));
      }
      case Tok::Real: {
        advance();
        Script::Expr e;
        e.literal = Value(detail::parseReal(tok.text));
        return add(std::move(e));
      }
      case Tok::String: {
        advance();
        Script::Expr e;
        e.literal = Value(std::string(tok.text));
        return add(std::move(e));
      }
      case Tok::Identifier: {
        advance();
        Script::Expr e;
        e.op = Op::Name;
        e.name = std::string(tok.text);
        return add(std::move(e));
      }
      case Tok::Error: throw ScriptError(fmt::format("Invalid token '{}' at position {}", tok.text, tok.pos));
      default: throw ScriptError(fmt::format("Expected operand at position {} (got '{}')", tok.pos, tok.text));
    }
  }
  int expr(int min_bp) {
    int left = prefix();
    while (true) {
      const Tok type = peek().type;
      const int lbp = leftBP(type);
      if (lbp < 0 || lbp < min_bp) break;
      if (isAssignment(type)) {
        advance();
        Script::Expr e;
        e.op = Op::Assign;
        switch (type) {
          case Tok::ColonEq: e.assign = Script::AssignOp::Create; break;
          case Tok::Eq: e.assign = Script::AssignOp::Existing; break;
          case Tok::PlusEq: e.assign = Script::AssignOp::Plus; break;
          case Tok::MinusEq: e.assign = Script::AssignOp::Minus; break;
          case Tok::StarEq: e.assign = Script::AssignOp::Times; break;
          default: e.assign = Script::AssignOp::Div; break;
        }
        e.a = left;
        e.b = expr(0);
        left = add(std::move(e));
        break;
      }
      if (type == Tok::Question) {
        advance();
        Script::Expr e;
        e.op = Op::Ternary;
        e.a = left;
        e.b = expr(0);
        if (peek().type != Tok::Colon) fail("expected ':' in ternary expression");
        advance();
        e.c = expr(kTernaryBP);
        left = add(std::move(e));
        break;
      }
      if (isComparison(type)) {
        Script::Expr e;
        e.op = Op::Compare;
        e.operands.push_back(left);
        while (isComparison(peek().type)) {
          const Tok c = advance().type;
          e.cmps.push_back(c == Tok::EqEq ? Script::Cmp::Eq : c == Tok::BangEq ? Script::Cmp::Ne : c == Tok::Less ? Script::Cmp::Lt
                           : c == Tok::Greater ? Script::Cmp::Gt : c == Tok::LessEq ? Script::Cmp::Le : Script::Cmp::Ge);
          e.operands.push_back(expr(kCompareBP + 1));
        }
        left = add(std::move(e));
        continue;
      }
      advance();
      Script::Expr e;
      switch (type) {
        case Tok::Plus: e.op = Op::Plus; break;
        case Tok::Minus: e.op = Op::Minus; break;
        case Tok::Star: e.op = Op::Times; break;
        case Tok::Slash: e.op = Op::Div; break;
        case Tok::DotDot: e.op = Op::Concat; break;
        case Tok::Amp: e.op = Op::BitAnd; break;
        case Tok::Pipe: e.op = Op::BitOr; break;
        case Tok::Caret: e.op = Op::BitXor; break;
        case Tok::AmpAmp: e.op = Op::And; break;
        default: e.op = Op::Or; break;
      }
      e.a = left;
      e.b = expr(lbp + 1);
      left = add(std::move(e));
    }
    return left;
  }

  std::vector<Token> t_;
  std::size_t i_ = 0;
  Script& out_;
};

Script Script::parse(std::string_view code) {
  Script s;
  s.code_ = std::string(code);
  ScriptParser p(tokenize(s.code_), s);
  p.parseAll();
  if (s.statements_.empty()) throw ScriptError("Empty Script");
  // Tokens point into code_: nothing keeps them after parsing, the names were copied.
  return s;
}

std::string validateScript(std::string_view code) {
  try {
    Script::parse(code);
    return {};
  } catch (const Error& e) {
    return e.what();
  }
}

Blackboard::Entry* Script::lookup(const Expr& e, ScriptContext& ctx) const {
  if (e.cached_board == ctx.blackboard && e.cached_entry) return e.cached_entry;
  Blackboard::Entry* entry = ctx.blackboard ? ctx.blackboard->getEntry(e.name) : nullptr;
  if (entry) {
    e.cached_board = ctx.blackboard;
    e.cached_entry = entry;
  }
  return entry;
}

namespace {
const char* opText(int op) {
  static const char* names[] = {"", "", "-", "~", "!", "+", "-", "*", "/", "..", "&", "|", "^", "&&", "||"};
  return op >= 0 && op < 15 ? names[op] : "";
}
std::string notInit(const char* side, const char* op) { return fmt::format("The {} operand of the operator [{}] is not initialized", side, op); }
}  // namespace

Value Script::eval(int i, ScriptContext& ctx) const {
  const Expr& e = nodes_[static_cast<std::size_t>(i)];
  switch (e.op) {
    case Op::Literal: return e.literal;
    case Op::Name: {
      if (ctx.enums)
        if (auto it = ctx.enums->find(e.name); it != ctx.enums->end()) return Value(static_cast<double>(it->second));
      const Blackboard::Entry* entry = lookup(e, ctx);
      if (!entry) throw ScriptError("Variable not found: " + e.name);
      return entry->value;
    }
    case Op::Negate:
    case Op::Complement:
    case Op::Not: {
      const Value v = eval(e.a, ctx);
      if (v.isNumber()) {
        const double d = v.toReal();
        if (e.op == Op::Negate) return Value(-d);
        if (e.op == Op::Not) return Value(d == 0.0 ? 1.0 : 0.0);
        if (d > 9.2e18 || d < -9.2e18) throw ScriptError("Number out of range for bitwise operation");
        return Value(static_cast<double>(~static_cast<std::int64_t>(d)));
      }
      if (v.isString()) throw ScriptError("Invalid operator for std::string");
      throw ScriptError("ExprUnaryArithmetic: undefined");
    }
    case Op::Plus: case Op::Minus: case Op::Times: case Op::Div: case Op::Concat:
    case Op::BitAnd: case Op::BitOr: case Op::BitXor: case Op::And: case Op::Or: {
      const Value l = eval(e.a, ctx);
      const Value r = eval(e.b, ctx);
      const char* op = opText(static_cast<int>(e.op));
      if (l.empty()) throw ScriptError(notInit("left", op));
      if (r.empty()) throw ScriptError(notInit("right", op));
      if (l.isNumber() && r.isNumber()) {
        const double lv = l.toReal(), rv = r.toReal();
        switch (e.op) {
          case Op::Plus: return Value(lv + rv);
          case Op::Minus: return Value(lv - rv);
          case Op::Times: return Value(lv * rv);
          case Op::Div: return Value(lv / rv);
          case Op::BitAnd: case Op::BitOr: case Op::BitXor: {
            std::int64_t li = 0, ri = 0;
            try {
              li = toInteger(lv);
              ri = toInteger(rv);
            } catch (const ConversionError&) {
              throw ScriptError("Binary operators are not allowed if one of the operands is not an integer");
            }
            return Value(static_cast<double>(e.op == Op::BitAnd ? (li & ri) : e.op == Op::BitOr ? (li | ri) : (li ^ ri)));
          }
          case Op::And: return Value((lv != 0.0 && rv != 0.0) ? 1.0 : 0.0);
          case Op::Or: return Value((lv != 0.0 || rv != 0.0) ? 1.0 : 0.0);
          default: break;  // `..` on two numbers
        }
      } else if (l.isString() && r.isString() && e.op == Op::Plus) {
        return Value(l.asString() + r.asString());
      } else if (e.op == Op::Concat && (l.isString() || r.isString()) && (l.isString() || l.isNumber()) && (r.isString() || r.isNumber())) {
        return Value(numberText(l) + numberText(r));
      }
      throw ScriptError("Operation not permitted");
    }
    case Op::Compare: {
      Value l = eval(e.operands[0], ctx);
      for (std::size_t k = 0; k < e.cmps.size(); ++k) {
        Value r = eval(e.operands[k + 1], ctx);
        static const char* cmp_text[] = {"==", "!=", "<", ">", "<=", ">="};
        const char* op = cmp_text[static_cast<int>(e.cmps[k])];
        if (l.empty()) throw ScriptError(notInit("left", op));
        if (r.empty()) throw ScriptError(notInit("right", op));
        bool holds = false;
        auto test = [&](const auto& a, const auto& b, bool real) {
          const Cmp c = e.cmps[k];
          bool same;
          if constexpr (std::is_same_v<std::decay_t<decltype(a)>, double>) {
            same = real ? std::abs(a - b) <= static_cast<double>(std::numeric_limits<float>::epsilon()) : a == b;
          } else {
            same = a == b;
          }
          switch (c) {
            case Cmp::Eq: return same;
            case Cmp::Ne: return !same;
            case Cmp::Lt: return a < b;
            case Cmp::Gt: return a > b;
            case Cmp::Le: return a <= b;
            case Cmp::Ge: return a >= b;
          }
          return false;
        };
        if (l.isNumber() && r.isNumber()) holds = test(l.toReal(), r.toReal(), true);
        else if (l.isString() && r.isString()) holds = test(l.asString(), r.asString(), false);
        else if (l.isString() && r.isNumber()) holds = test(stringToDouble(l, ctx), r.toReal(), true);
        else if (l.isNumber() && r.isString()) holds = test(l.toReal(), stringToDouble(r, ctx), true);
        else
          throw ScriptError(fmt::format("Can't mix different types in Comparison. Left operand [{}] right operand [{}]", l.typeName(), r.typeName()));
        if (!holds) return Value(0.0);
        l = std::move(r);
      }
      return Value(1.0);
    }
    case Op::Ternary: {
      const Value c = eval(e.a, ctx);
      bool yes = false;
      if (c.isString()) yes = !c.asString().empty();
      else if (c.isNumber()) yes = c.toReal() != 0.0;
      else throw ScriptError("The condition of the ternary operator is not a number or a string");
      return eval(yes ? e.b : e.c, ctx);
    }
    case Op::Assign: return evalAssign(e, ctx);
  }
  return {};
}

Value Script::evalAssign(const Expr& e, ScriptContext& ctx) const {
  const Expr& target = nodes_[static_cast<std::size_t>(e.a)];
  if (target.op != Op::Name) throw ScriptError("Assignment left operand not a blackboard entry");
  const std::string& key = target.name;
  static const char* assign_text[] = {":=", "=", "+=", "-=", "*=", "/="};
  const char* op = assign_text[static_cast<int>(e.assign)];
  Blackboard::Entry* entry = lookup(target, ctx);
  if (!entry) {
    if (e.assign != AssignOp::Create)
      throw ScriptError(fmt::format("The blackboard entry [{}] doesn't exist, yet.\nIf you want to create a new one, use the operator [:=] instead of [=]", key));
    if (!ctx.blackboard) throw ScriptError("no blackboard to create [" + key + "] in");
    entry = &ctx.blackboard->createEntry(key, anyType());
  }
  Value v = eval(e.b, ctx);
  if (v.empty()) throw ScriptError(notInit("right", op));
  Value& dst = entry->value;
  auto fail = [&](const std::string& why) {
    return ScriptError(fmt::format("Error assigning a value to entry [{}] with type [{}]. {}", key, entry->type->strongly_typed ? entry->type->name : dst.typeName(), why));
  };
  // An entry without a declared type keeps the kind of its first value, as BT.CPP's Any does.
  auto store = [&](const Value& val) {
    try {
      if (entry->type->strongly_typed) {
        dst = entry->type->coerce(val);
      } else if (dst.empty()) {
        dst = val;
      } else if (val.isString() && !dst.isString()) {
        if (!dst.isNumber()) throw ConversionError("The right operand is a string, can't convert to " + dst.typeName());
        dst = Value(stringToDouble(val, ctx));
      } else if (dst.kind() == Value::Kind::Integer && val.isNumber()) {
        dst = Value(toInteger(val.toReal()));
      } else if (dst.kind() == Value::Kind::Real && val.isNumber()) {
        dst = Value(val.toReal());
      } else if (dst.kind() == Value::Kind::Bool && val.isNumber()) {
        dst = Value(val.toReal() != 0.0);
      } else if (dst.kind() == val.kind()) {
        dst = val;
      } else {
        throw ConversionError(fmt::format("The right operand has type [{}] and can't be converted to [{}]", val.typeName(), dst.typeName()));
      }
    } catch (const ConversionError& ex) {
      throw fail(ex.what());
    }
    ++entry->sequence_id;
    entry->stamp = ctx.now;
  };
  if (e.assign == AssignOp::Create || e.assign == AssignOp::Existing) {
    store(v);
    return dst;
  }
  if (dst.empty()) throw ScriptError(notInit("left", op));
  if (v.isNumber()) {
    if (!dst.isNumber()) throw ScriptError("This Assignment operator can't be used with a non-numeric type");
    const double lv = dst.toReal(), rv = v.toReal();
    const double res = e.assign == AssignOp::Plus ? lv + rv : e.assign == AssignOp::Minus ? lv - rv : e.assign == AssignOp::Times ? lv * rv : lv / rv;
    store(Value(res));
  } else if (v.isString()) {
    if (e.assign != AssignOp::Plus || !dst.isString()) throw ScriptError("Operator not supported for strings");
    store(Value(dst.asString() + v.asString()));
  } else {
    throw ScriptError("Operation not permitted");
  }
  return dst;
}

Value Script::evaluate(ScriptContext& ctx) const {
  try {
    Value last;
    for (int s : statements_) last = eval(s, ctx);
    return last;
  } catch (const ScriptError& e) {
    throw ScriptError(fmt::format("Error in script [{}]\n{}", code_, e.what()));
  } catch (const ConversionError& e) {
    throw ScriptError(fmt::format("Error in script [{}]\n{}", code_, e.what()));
  }
}

bool Script::evaluateCondition(ScriptContext& ctx) const {
  const Value v = evaluate(ctx);
  if (v.isString()) return !v.asString().empty();
  if (v.isNumber()) return v.toReal() != 0.0;
  throw ScriptError(fmt::format("Error in script [{}]\nthe result is not a number or a string", code_));
}

}  // namespace brigade::bt
