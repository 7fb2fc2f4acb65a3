#include "brigade/bt/value.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

#include <fmt/format.h>

namespace brigade::bt {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string formatReal(double v) {
  // Shortest text that reads back to the same double, as BT.CPP's toStr prints numbers.
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : fmt::format("{}", v);
}

}  // namespace

double Value::toReal() const {
  switch (kind()) {
    case Kind::Bool: return asBool() ? 1.0 : 0.0;
    case Kind::Integer: return static_cast<double>(asInteger());
    case Kind::Real: return asRealUnchecked();
    default: throw ConversionError("cannot read " + typeName() + " as a number");
  }
}

std::string Value::toText() const {
  switch (kind()) {
    case Kind::Empty: return "";
    case Kind::Bool: return asBool() ? "true" : "false";
    case Kind::Integer: return std::to_string(asInteger());
    case Kind::Real: return formatReal(asRealUnchecked());
    case Kind::String: return asString();
    case Kind::Other: return "<" + typeName() + ">";
  }
  return "";
}

std::string Value::describe() const {
  if (kind() == Kind::String) return "'" + asString() + "'";
  if (kind() == Kind::Empty) return "(empty)";
  return toText();
}

std::string Value::typeName() const {
  switch (kind()) {
    case Kind::Empty: return "nothing";
    case Kind::Bool: return "bool";
    case Kind::Integer: return "integer";
    case Kind::Real: return "double";
    case Kind::String: return "std::string";
    case Kind::Other: return asObject().type().name();
  }
  return "?";
}

bool Value::operator==(const Value& o) const {
  if (kind() != o.kind()) return false;
  switch (kind()) {
    case Kind::Empty: return true;
    case Kind::Bool: return asBool() == o.asBool();
    case Kind::Integer: return asInteger() == o.asInteger();
    case Kind::Real: return asRealUnchecked() == o.asRealUnchecked();
    case Kind::String: return asString() == o.asString();
    case Kind::Other: return false;
  }
  return false;
}

Value TypeInfo::coerce(const Value& v) const {
  if (!strongly_typed || v.empty()) return v;
  if (v.kind() == Value::Kind::String) {
    if (storage == Value::Kind::String || !from_string) return v;
    return from_string(v.asString());
  }
  switch (storage) {
    case Value::Kind::Bool:
      if (v.kind() == Value::Kind::Bool) return v;
      if (v.isNumber()) {
        const double d = v.toReal();
        if (d == 0.0 || d == 1.0) return Value(d == 1.0);
      }
      break;
    case Value::Kind::Integer:
      if (v.isNumber()) return Value(detail::integerOf(v, min, max, name));
      break;
    case Value::Kind::Real:
      if (v.isNumber()) return Value(v.toReal());
      break;
    case Value::Kind::String:
      if (v.isNumber()) return Value(v.toText());
      break;
    case Value::Kind::Other:
      if (v.kind() == Value::Kind::Other && object_type && v.asObject().type() == *object_type) return v;
      break;
    case Value::Kind::Empty: return v;
  }
  throw ConversionError(fmt::format("cannot convert {} ({}) to {}", v.describe(), v.typeName(), name));
}

namespace detail {

std::int64_t parseInteger(std::string_view s, std::int64_t min, std::int64_t max, std::string_view type) {
  const std::string_view t = trim(s);
  std::int64_t v = 0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (!t.empty() && t.front() == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || t.empty()) {
    // BT.CPP reads "3.0" into an int port as 3; anything else is an error.
    double d = 0;
    auto [p2, e2] = std::from_chars(t.data(), last, d);
    if (e2 == std::errc() && p2 == last && !t.empty() && std::floor(d) == d && std::abs(d) < 9.2e18) v = static_cast<std::int64_t>(d);
    else throw ConversionError(fmt::format("'{}' is not a valid {}", s, type));
  }
  if (v < min || v > max) throw ConversionError(fmt::format("'{}' is out of range for {} [{}, {}]", s, type, min, max));
  return v;
}

double parseReal(std::string_view s) {
  const std::string_view t = trim(s);
  double v = 0;
  const char* first = t.data();
  if (!t.empty() && t.front() == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size() || t.empty()) throw ConversionError(fmt::format("'{}' is not a valid number", s));
  return v;
}

bool parseBool(std::string_view s) {
  const std::string_view t = trim(s);
  if (t == "true" || t == "True" || t == "TRUE" || t == "1") return true;
  if (t == "false" || t == "False" || t == "FALSE" || t == "0") return false;
  throw ConversionError(fmt::format("'{}' is not a bool (true or false)", s));
}

std::int64_t integerOf(const Value& v, std::int64_t min, std::int64_t max, std::string_view type) {
  std::int64_t i = 0;
  switch (v.kind()) {
    case Value::Kind::Bool: i = v.asBool() ? 1 : 0; break;
    case Value::Kind::Integer: i = v.asInteger(); break;
    case Value::Kind::Real: {
      const double d = v.asRealUnchecked();
      if (!std::isfinite(d) || std::floor(d) != d || std::abs(d) > 9.2e18)
        throw ConversionError(fmt::format("{} is not an integer, cannot store it as {}", v.toText(), type));
      i = static_cast<std::int64_t>(d);
      break;
    }
    case Value::Kind::String: return parseInteger(v.asString(), min, max, type);
    default: throw ConversionError(fmt::format("cannot read {} as {}", v.typeName(), type));
  }
  if (i < min || i > max) throw ConversionError(fmt::format("{} is out of range for {} [{}, {}]", i, type, min, max));
  return i;
}

TypeRef integerType(std::string name, std::int64_t min, std::int64_t max) {
  auto t = std::make_shared<TypeInfo>();
  t->name = std::move(name);
  t->storage = Value::Kind::Integer;
  t->is_integer = true;
  t->min = min;
  t->max = max;
  t->from_string = [min, max, n = t->name](std::string_view s) { return Value(parseInteger(s, min, max, n)); };
  return t;
}

TypeRef realType(std::string name) {
  auto t = std::make_shared<TypeInfo>();
  t->name = std::move(name);
  t->storage = Value::Kind::Real;
  t->from_string = [](std::string_view s) { return Value(parseReal(s)); };
  return t;
}

TypeRef boolType() {
  static const TypeRef t = [] {
    auto info = std::make_shared<TypeInfo>();
    info->name = "bool";
    info->storage = Value::Kind::Bool;
    info->from_string = [](std::string_view s) { return Value(parseBool(s)); };
    return TypeRef(info);
  }();
  return t;
}

TypeRef stringType() {
  static const TypeRef t = [] {
    auto info = std::make_shared<TypeInfo>();
    info->name = "std::string";
    info->storage = Value::Kind::String;
    return TypeRef(info);
  }();
  return t;
}

TypeRef statusType() {
  static const TypeRef t = [] {
    auto info = std::make_shared<TypeInfo>();
    info->name = "BT::NodeStatus";
    info->storage = Value::Kind::String;
    info->from_string = [](std::string_view s) {
      if (!parseNodeStatus(trim(s))) throw ConversionError(fmt::format("'{}' is not a NodeStatus (IDLE, RUNNING, SUCCESS, FAILURE, SKIPPED)", s));
      return Value(std::string(trim(s)));
    };
    return TypeRef(info);
  }();
  return t;
}

TypeRef millisecondsType() {
  static const TypeRef t = integerType("std::chrono::milliseconds", std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
  return t;
}

Eigen::Vector3d vector3FromString(std::string_view s) {
  // BT.CPP's convention for composite literals: fields separated by ';' ("1.5;2;0"); commas
  // are accepted too ("1.5, 2, 0").
  Eigen::Vector3d v;
  std::size_t field = 0;
  std::string_view rest = s;
  while (true) {
    const auto semi = rest.find_first_of(";,");
    const std::string_view part = rest.substr(0, semi);
    if (field >= 3) throw ConversionError(fmt::format("'{}' is not a position: expected x;y;z", s));
    v[static_cast<Eigen::Index>(field++)] = parseReal(part);
    if (semi == std::string_view::npos) break;
    rest.remove_prefix(semi + 1);
  }
  if (field != 3) throw ConversionError(fmt::format("'{}' is not a position: expected x;y;z", s));
  return v;
}

TypeRef vector3Type() {
  static const TypeRef t = [] {
    auto info = std::make_shared<TypeInfo>();
    info->name = "Eigen::Vector3d";
    info->storage = Value::Kind::Other;
    info->object_type = &typeid(Eigen::Vector3d);
    info->from_string = [](std::string_view s) { return Value::object(std::any(vector3FromString(s))); };
    return TypeRef(info);
  }();
  return t;
}

}  // namespace detail

TypeRef anyType() {
  static const TypeRef t = [] {
    auto info = std::make_shared<TypeInfo>();
    info->name = "AnyTypeAllowed";
    info->storage = Value::Kind::Empty;
    info->strongly_typed = false;
    return TypeRef(info);
  }();
  return t;
}

TypeRef typeNamed(std::string_view raw) {
  const std::string name(trim(raw));
  static std::mutex mutex;
  static std::map<std::string, TypeRef, std::less<>> known;
  const std::lock_guard lock(mutex);
  if (known.empty()) {
    auto add = [&](std::initializer_list<const char*> names, TypeRef t) {
      for (const char* n : names) known.emplace(n, t);
    };
    add({"bool"}, typeOf<bool>());
    add({"int", "int32", "int32_t", "std::int32_t"}, typeOf<int>());
    add({"unsigned", "unsigned int", "uint32", "uint32_t", "std::uint32_t"}, typeOf<unsigned>());
    add({"long", "int64", "int64_t", "std::int64_t", "long long"}, typeOf<long>());
    add({"unsigned long", "uint64", "uint64_t", "std::uint64_t", "size_t", "std::size_t"}, typeOf<unsigned long>());
    add({"uint16", "uint16_t", "unsigned short", "std::uint16_t"}, typeOf<std::uint16_t>());
    add({"uint8", "uint8_t", "unsigned char", "std::uint8_t"}, typeOf<std::uint8_t>());
    add({"double", "float64"}, typeOf<double>());
    add({"float", "float32"}, typeOf<float>());
    add({"string", "std::string", "std::__cxx11::basic_string<char, std::char_traits<char>, std::allocator<char> >"}, typeOf<std::string>());
    add({"BT::NodeStatus", "NodeStatus"}, typeOf<NodeStatus>());
    add({"chrono::milliseconds", "std::chrono::milliseconds", "std::chrono::duration<long, std::ratio<1l, 1000l> >"}, typeOf<std::chrono::milliseconds>());
    add({"Eigen::Vector3d", "Position3D"}, typeOf<Eigen::Vector3d>());
    add({"AnyTypeAllowed", "BT::AnyTypeAllowed", "BT::Any", ""}, anyType());
  }
  if (auto it = known.find(name); it != known.end()) return it->second;
  auto t = std::make_shared<TypeInfo>();
  t->name = name;
  t->storage = Value::Kind::String;
  known.emplace(name, t);
  return t;
}

}  // namespace brigade::bt
