#pragma once
// Typed parameters. A parameter struct lists its fields once, in a visit() method, with a doc
// string and an allowed range; the same list then reads YAML (rejecting unknown keys, wrong types
// and out-of-range values with the file, line and key), writes the documented defaults, and
// validates. Declaring a parameter documents it, as in Nav2.
//
//   struct LidarParams {
//     double rate_hz = 10.0;
//     int rings = 16;
//     void visit(ParamVisitor& v) {
//       v.value("rate_hz", rate_hz, "scan rate [Hz]", {.min = 0.1, .max = 100.0});
//       v.value("rings", rings, "number of rings", {.min = 1});
//     }
//   };
//   auto p = loadParams<LidarParams>("lidar.yaml");

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "brigade/core/error.hpp"

namespace brigade {

/// Allowed values of a number: [min, max], either bound optional; `exclusive_min` makes the lower
/// bound strict (for rates, resolutions and other quantities that must be positive).
template <class T>
struct Range {
  std::optional<T> min = std::nullopt;
  std::optional<T> max = std::nullopt;
  bool exclusive_min = false;

  bool contains(T v) const {
    if (min && (exclusive_min ? !(v > *min) : !(v >= *min))) return false;
    if (max && !(v <= *max)) return false;
    return true;
  }
  std::string describe() const;
};

template <class T>
Range<T> positive() {
  return Range<T>{.min = T{0}, .max = std::nullopt, .exclusive_min = true};
}

/// A parameter file that breaks the rules. what() is "<file>:<line>: <key>: <reason>".
class ParamError : public FileError {
 public:
  ParamError(const std::filesystem::path& file, int line, const std::string& key,
             const std::string& reason);
  const std::string& key() const { return key_; }
  int line() const { return line_; }

 private:
  std::string key_;
  int line_;
};

class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;

  template <class T>
  void value(std::string_view key, T& v, std::string_view doc,
             std::type_identity_t<Range<T>> range = {}) {
    if constexpr (std::is_same_v<T, bool>) {
      onBool(key, v, doc);
    } else if constexpr (std::is_integral_v<T>) {
      std::int64_t wide = v;
      Range<std::int64_t> r{range.min ? std::optional<std::int64_t>(*range.min) : std::nullopt,
                            range.max ? std::optional<std::int64_t>(*range.max) : std::nullopt,
                            range.exclusive_min};
      if (!r.min && std::is_unsigned_v<T>) r.min = 0;
      onInteger(key, wide, doc, r);
      v = static_cast<T>(wide);
    } else if constexpr (std::is_floating_point_v<T>) {
      double wide = v;
      Range<double> r{range.min ? std::optional<double>(*range.min) : std::nullopt,
                      range.max ? std::optional<double>(*range.max) : std::nullopt,
                      range.exclusive_min};
      onReal(key, wide, doc, r);
      v = static_cast<T>(wide);
    } else {
      static_assert(sizeof(T) == 0, "unsupported parameter type");
    }
  }
  void value(std::string_view key, std::string& v, std::string_view doc) {
    onString(key, v, doc, {});
  }
  /// A string that must be one of `allowed`.
  void choice(std::string_view key, std::string& v, std::string_view doc,
              const std::vector<std::string>& allowed) {
    onString(key, v, doc, allowed);
  }
  /// A list of numbers; `size` (when > 0) is the required length; each element within `range`.
  void values(std::string_view key, std::vector<double>& v, std::string_view doc,
              Range<double> range = {}, std::size_t size = 0) {
    onReals(key, v, doc, range, size);
  }
  void value(std::string_view key, Eigen::Vector3d& v, std::string_view doc) {
    std::vector<double> tmp{v.x(), v.y(), v.z()};
    onReals(key, tmp, doc, {}, 3);
    v = Eigen::Vector3d(tmp[0], tmp[1], tmp[2]);
  }

  /// A nested parameter struct (a YAML mapping); absent in the file means: keep the defaults.
  template <class S>
  void group(std::string_view key, S& s, std::string_view doc) {
    if (enterGroup(key, doc)) {
      s.visit(*this);
      leaveGroup();
    }
  }
  /// A list of parameter structs (a YAML sequence of mappings); absent keeps the default list.
  template <class S>
  void list(std::string_view key, std::vector<S>& items, std::string_view doc) {
    const std::size_t n = enterList(key, doc, items.size());
    if (n != items.size()) items.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      enterElement(i);
      items[i].visit(*this);
      leaveElement();
    }
    leaveList();
  }

  /// A rule that involves several fields (max above min, ...): a reader throws ParamError naming
  /// `key` when `ok` is false; a writer ignores it.
  virtual void check(bool ok, std::string_view key, std::string_view reason) = 0;

 protected:
  virtual void onBool(std::string_view key, bool& v, std::string_view doc) = 0;
  virtual void onInteger(std::string_view key, std::int64_t& v, std::string_view doc,
                         const Range<std::int64_t>& range) = 0;
  virtual void onReal(std::string_view key, double& v, std::string_view doc,
                      const Range<double>& range) = 0;
  virtual void onString(std::string_view key, std::string& v, std::string_view doc,
                        const std::vector<std::string>& allowed) = 0;
  virtual void onReals(std::string_view key, std::vector<double>& v, std::string_view doc,
                       const Range<double>& range, std::size_t size) = 0;
  virtual bool enterGroup(std::string_view key, std::string_view doc) = 0;
  virtual void leaveGroup() = 0;
  virtual std::size_t enterList(std::string_view key, std::string_view doc,
                                std::size_t default_size) = 0;
  virtual void enterElement(std::size_t index) = 0;
  virtual void leaveElement() = 0;
  virtual void leaveList() = 0;
};

/// Reads a YAML document into parameter structs. Reading the same reader into a struct twice is
/// not supported; call finish() after visiting to reject keys nobody read.
class YamlParamReader final : public ParamVisitor {
 public:
  YamlParamReader(const YAML::Node& root, std::filesystem::path file);
  ~YamlParamReader() override;
  /// Throws ParamError for the first key in the document that no visit() read.
  void finish();
  void check(bool ok, std::string_view key, std::string_view reason) override;

 protected:
  void onBool(std::string_view key, bool& v, std::string_view doc) override;
  void onInteger(std::string_view key, std::int64_t& v, std::string_view doc,
                 const Range<std::int64_t>& range) override;
  void onReal(std::string_view key, double& v, std::string_view doc,
              const Range<double>& range) override;
  void onString(std::string_view key, std::string& v, std::string_view doc,
                const std::vector<std::string>& allowed) override;
  void onReals(std::string_view key, std::vector<double>& v, std::string_view doc,
               const Range<double>& range, std::size_t size) override;
  bool enterGroup(std::string_view key, std::string_view doc) override;
  void leaveGroup() override;
  std::size_t enterList(std::string_view key, std::string_view doc,
                        std::size_t default_size) override;
  void enterElement(std::size_t index) override;
  void leaveElement() override;
  void leaveList() override;

 private:
  struct State;
  State* state_;
};

/// Writes parameter structs as YAML with each field's doc and range as a comment.
class YamlParamWriter final : public ParamVisitor {
 public:
  YamlParamWriter();
  ~YamlParamWriter() override;
  /// The YAML written so far (closes the document on first call).
  std::string str();
  void check(bool, std::string_view, std::string_view) override {}

 protected:
  void onBool(std::string_view key, bool& v, std::string_view doc) override;
  void onInteger(std::string_view key, std::int64_t& v, std::string_view doc,
                 const Range<std::int64_t>& range) override;
  void onReal(std::string_view key, double& v, std::string_view doc,
              const Range<double>& range) override;
  void onString(std::string_view key, std::string& v, std::string_view doc,
                const std::vector<std::string>& allowed) override;
  void onReals(std::string_view key, std::vector<double>& v, std::string_view doc,
               const Range<double>& range, std::size_t size) override;
  bool enterGroup(std::string_view key, std::string_view doc) override;
  void leaveGroup() override;
  std::size_t enterList(std::string_view key, std::string_view doc,
                        std::size_t default_size) override;
  void enterElement(std::size_t index) override;
  void leaveElement() override;
  void leaveList() override;

 private:
  struct State;
  State* state_;
};

/// Parses a YAML file (or text, for `parseYamlText`), throwing FileError with the line on syntax
/// errors.
YAML::Node parseYamlFile(const std::filesystem::path& file);
YAML::Node parseYamlText(const std::string& text, const std::filesystem::path& source_name);

/// Reads a whole parameter struct from a YAML mapping, rejecting unknown keys.
template <class P>
P readParams(const YAML::Node& root, const std::filesystem::path& file) {
  P p{};
  YamlParamReader reader(root, file);
  p.visit(reader);
  reader.finish();
  return p;
}

template <class P>
P loadParams(const std::filesystem::path& file) {
  return readParams<P>(parseYamlFile(file), file);
}

/// The documented defaults of a parameter struct, as YAML.
template <class P>
std::string defaultParamsYaml() {
  P p{};
  YamlParamWriter writer;
  p.visit(writer);
  return writer.str();
}

}  // namespace brigade
