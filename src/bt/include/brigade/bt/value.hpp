#pragma once
// Values on the blackboard and in scripts, and the types ports declare.
//
// A Value holds nothing, a bool, an integer, a real, a string, or any other C++ object. Scripts
// compute in reals as BT.CPP does; entries keep the type their first port or script gave them,
// so writing 3.0 into an `int` entry stores 3 and writing 3.5 is an error, as in BT.CPP.

#include <any>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <typeinfo>
#include <variant>

#include <Eigen/Core>

#include "brigade/bt/status.hpp"
#include "brigade/core/error.hpp"

namespace brigade::bt {

/// Thrown for a value that cannot be converted; the message says from what to what.
class ConversionError : public Error {
 public:
  using Error::Error;
};

class Value {
 public:
  enum class Kind : std::uint8_t { Empty, Bool, Integer, Real, String, Other };

  Value() = default;
  Value(bool v) : data_(v) {}
  Value(std::int64_t v) : data_(v) {}
  Value(int v) : data_(std::int64_t{v}) {}
  Value(double v) : data_(v) {}
  Value(std::string v) : data_(std::move(v)) {}
  Value(const char* v) : data_(std::string(v)) {}
  /// Any other C++ object (a position, a path, a message).
  static Value object(std::any v) {
    Value out;
    out.data_ = std::move(v);
    return out;
  }

  Kind kind() const { return static_cast<Kind>(data_.index()); }
  bool empty() const { return kind() == Kind::Empty; }
  bool isNumber() const { return kind() == Kind::Bool || kind() == Kind::Integer || kind() == Kind::Real; }
  bool isString() const { return kind() == Kind::String; }

  bool asBool() const { return std::get<bool>(data_); }
  std::int64_t asInteger() const { return std::get<std::int64_t>(data_); }
  double asRealUnchecked() const { return std::get<double>(data_); }
  const std::string& asString() const { return std::get<std::string>(data_); }
  const std::any& asObject() const { return std::get<std::any>(data_); }

  /// A number as a real (bools are 0 and 1); throws ConversionError for anything else.
  double toReal() const;
  /// A short text for messages and loggers ("3", "2.5", "'text'", "<geometry type>").
  std::string describe() const;
  /// The text BT.CPP would show for the value (numbers and strings as they are).
  std::string toText() const;
  /// The name of the held type, for messages.
  std::string typeName() const;

  bool operator==(const Value& o) const;

 private:
  std::variant<std::monostate, bool, std::int64_t, double, std::string, std::any> data_;
};

/// A type a port or an entry declares. Known types convert literal strings and check
/// assignments; an unknown type name (a ROS message in Nav2's model) accepts any string.
struct TypeInfo {
  std::string name;                    ///< as models write it: "int", "double", "std::string", ...
  Value::Kind storage = Value::Kind::String;
  bool strongly_typed = true;          ///< false for "any" ports: every value goes
  bool is_integer = false;             ///< integer storage with the range below
  std::int64_t min = 0, max = 0;
  const std::type_info* object_type = nullptr;  ///< for Kind::Other
  /// Converts a literal (throws ConversionError); null: the string is kept as it is.
  std::function<Value(std::string_view)> from_string;

  /// Stores `v` as this type: numbers converted exactly, strings parsed; throws ConversionError.
  Value coerce(const Value& v) const;
};
using TypeRef = std::shared_ptr<const TypeInfo>;

/// The type that accepts everything (BT.CPP's AnyTypeAllowed).
TypeRef anyType();
/// The type for a name found in a TreeNodesModel; names this engine does not know become an
/// opaque string-holding type of that name.
TypeRef typeNamed(std::string_view name);

/// How C++ type T is declared on ports, converted from strings and read from values.
/// Specialise for your own types (name, fromString; values are held as objects).
template <class T, class Enable = void>
struct TypeTraits {
  static std::string name();
  static T fromString(std::string_view s);
};

/// The TypeInfo of C++ type T.
template <class T>
TypeRef typeOf();

/// Reads `v` as T; throws ConversionError.
template <class T>
T valueAs(const Value& v);
/// Makes a Value from T.
template <class T>
Value makeValue(T v);

// ---- implementation --------------------------------------------------------------------------

namespace detail {
std::int64_t parseInteger(std::string_view s, std::int64_t min, std::int64_t max, std::string_view type);
double parseReal(std::string_view s);
bool parseBool(std::string_view s);
TypeRef integerType(std::string name, std::int64_t min, std::int64_t max);
TypeRef realType(std::string name);
TypeRef boolType();
TypeRef stringType();
TypeRef statusType();
TypeRef millisecondsType();
TypeRef vector3Type();
std::int64_t integerOf(const Value& v, std::int64_t min, std::int64_t max, std::string_view type);
Eigen::Vector3d vector3FromString(std::string_view s);
}  // namespace detail

template <class T>
TypeRef typeOf() {
  if constexpr (std::is_same_v<T, bool>) {
    return detail::boolType();
  } else if constexpr (std::is_integral_v<T>) {
    constexpr std::int64_t hi = (std::is_unsigned_v<T> && sizeof(T) >= sizeof(std::int64_t)) ? std::numeric_limits<std::int64_t>::max()
                                                                                          : static_cast<std::int64_t>(std::numeric_limits<T>::max());
    static const TypeRef t = detail::integerType(TypeTraits<T>::name(), static_cast<std::int64_t>(std::numeric_limits<T>::min()), hi);
    return t;
  } else if constexpr (std::is_floating_point_v<T>) {
    static const TypeRef t = detail::realType(TypeTraits<T>::name());
    return t;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return detail::stringType();
  } else if constexpr (std::is_same_v<T, NodeStatus>) {
    return detail::statusType();
  } else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
    return detail::millisecondsType();
  } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
    return detail::vector3Type();
  } else if constexpr (std::is_same_v<T, Value>) {
    return anyType();
  } else {
    static const TypeRef t = [] {
      auto info = std::make_shared<TypeInfo>();
      info->name = TypeTraits<T>::name();
      info->storage = Value::Kind::Other;
      info->object_type = &typeid(T);
      info->from_string = [](std::string_view s) { return Value::object(std::any(TypeTraits<T>::fromString(s))); };
      return TypeRef(std::move(info));
    }();
    return t;
  }
}

template <> struct TypeTraits<bool> { static std::string name() { return "bool"; } };
template <> struct TypeTraits<int> { static std::string name() { return "int"; } };
template <> struct TypeTraits<unsigned> { static std::string name() { return "unsigned int"; } };
template <> struct TypeTraits<long> { static std::string name() { return "long"; } };
template <> struct TypeTraits<unsigned long> { static std::string name() { return "unsigned long"; } };
template <> struct TypeTraits<long long> { static std::string name() { return "long long"; } };
template <> struct TypeTraits<std::uint16_t> { static std::string name() { return "uint16"; } };
template <> struct TypeTraits<std::uint8_t> { static std::string name() { return "uint8"; } };
template <> struct TypeTraits<double> { static std::string name() { return "double"; } };
template <> struct TypeTraits<float> { static std::string name() { return "float"; } };

template <class T>
T valueAs(const Value& v) {
  if constexpr (std::is_same_v<T, Value>) {
    return v;
  } else if constexpr (std::is_same_v<T, bool>) {
    switch (v.kind()) {
      case Value::Kind::Bool: return v.asBool();
      case Value::Kind::Integer: return v.asInteger() != 0;
      case Value::Kind::Real: return v.asRealUnchecked() != 0.0;
      case Value::Kind::String: return detail::parseBool(v.asString());
      default: throw ConversionError("cannot read " + v.typeName() + " as bool");
    }
  } else if constexpr (std::is_integral_v<T>) {
    const TypeRef t = typeOf<T>();
    return static_cast<T>(detail::integerOf(v, t->min, t->max, t->name));
  } else if constexpr (std::is_floating_point_v<T>) {
    if (v.kind() == Value::Kind::String) return static_cast<T>(detail::parseReal(v.asString()));
    return static_cast<T>(v.toReal());
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (v.kind() == Value::Kind::Empty || v.kind() == Value::Kind::Other) throw ConversionError("cannot read " + v.typeName() + " as a string");
    return v.toText();
  } else if constexpr (std::is_same_v<T, NodeStatus>) {
    if (v.kind() == Value::Kind::String) {
      if (auto s = parseNodeStatus(v.asString())) return *s;
      throw ConversionError("'" + v.asString() + "' is not a NodeStatus (IDLE, RUNNING, SUCCESS, FAILURE, SKIPPED)");
    }
    if (v.kind() == Value::Kind::Integer && v.asInteger() >= 0 && v.asInteger() <= 4) return static_cast<NodeStatus>(v.asInteger());
    throw ConversionError("cannot read " + v.typeName() + " as a NodeStatus");
  } else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
    return std::chrono::milliseconds(detail::integerOf(v, std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max(), "milliseconds"));
  } else {
    if (v.kind() == Value::Kind::Other) {
      if (const T* p = std::any_cast<T>(&v.asObject())) return *p;
      throw ConversionError("the entry holds " + v.typeName() + ", not " + typeOf<T>()->name);
    }
    if (v.kind() == Value::Kind::String) {
      if constexpr (std::is_same_v<T, Eigen::Vector3d>) return detail::vector3FromString(v.asString());
      else return TypeTraits<T>::fromString(v.asString());
    }
    throw ConversionError("cannot read " + v.typeName() + " as " + typeOf<T>()->name);
  }
}

template <class T>
Value makeValue(T v) {
  if constexpr (std::is_same_v<T, Value>) return v;
  else if constexpr (std::is_same_v<T, bool>) return Value(v);
  else if constexpr (std::is_integral_v<T>) return Value(static_cast<std::int64_t>(v));
  else if constexpr (std::is_floating_point_v<T>) return Value(static_cast<double>(v));
  else if constexpr (std::is_same_v<T, std::string>) return Value(std::move(v));
  else if constexpr (std::is_same_v<T, NodeStatus>) return Value(std::string(toString(v)));
  else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) return Value(static_cast<std::int64_t>(v.count()));
  else return Value::object(std::any(std::move(v)));
}

}  // namespace brigade::bt
