#include "brigade/core/params.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace brigade {

template <class T>
std::string Range<T>::describe() const {
  if (min && max) return fmt::format("{}{}, {}]", exclusive_min ? "(" : "[", *min, *max);
  if (min) return fmt::format("{} {}", exclusive_min ? ">" : ">=", *min);
  if (max) return fmt::format("<= {}", *max);
  return "any";
}
template struct Range<double>;
template struct Range<std::int64_t>;

ParamError::ParamError(const std::filesystem::path& file, int line, const std::string& key,
                       const std::string& reason)
    : FileError(file, (line > 0 ? fmt::format("line {}: ", line) : std::string()) + "key '" +
                          key + "': " + reason),
      key_(key),
      line_(line) {}

namespace {

int lineOf(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const auto m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string scalarText(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Reader

struct YamlParamReader::State {
  struct Frame {
    YAML::Node node;  // a mapping, a sequence, or undefined (absent: defaults are kept)
    std::string path;
    std::set<std::string> read;
  };
  std::filesystem::path file;
  std::vector<Frame> stack;

  std::string keyPath(std::string_view key) const {
    const auto& p = stack.back().path;
    return p.empty() ? std::string(key) : p + "." + std::string(key);
  }
  // The node for `key` in the current mapping, or an undefined node when absent.
  YAML::Node lookup(std::string_view key) {
    auto& f = stack.back();
    if (!f.node.IsDefined() || !f.node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    f.read.insert(std::string(key));
    const YAML::Node& m = f.node;
    YAML::Node child = m[std::string(key)];
    if (child.IsDefined() && child.IsNull()) {
      throw ParamError(file, lineOf(child), keyPath(key), "has no value");
    }
    return child;
  }
  [[noreturn]] void fail(const YAML::Node& n, std::string_view key, const std::string& why) {
    const int line = lineOf(n) ? lineOf(n) : lineOf(stack.back().node);
    throw ParamError(file, line, keyPath(key), why);
  }
  void rejectUnknown(const Frame& f) {
    if (!f.node.IsDefined() || !f.node.IsMap()) return;
    for (const auto& kv : f.node) {
      const std::string k = kv.first.as<std::string>();
      if (!f.read.count(k)) {
        std::vector<std::string> known(f.read.begin(), f.read.end());
        const std::string full = f.path.empty() ? k : f.path + "." + k;
        throw ParamError(file, lineOf(kv.first), full,
                         "unknown key" + (known.empty() ? std::string()
                                                        : " (known here: " + join(known) + ")"));
      }
    }
  }
};

YamlParamReader::YamlParamReader(const YAML::Node& root, std::filesystem::path file)
    : state_(new State{std::move(file), {}}) {
  if (root.IsDefined() && !root.IsNull() && !root.IsMap()) {
    throw ParamError(state_->file, lineOf(root), "<document>",
                     "expected a mapping of parameters, got " + scalarText(root));
  }
  state_->stack.push_back({root.IsNull() ? YAML::Node(YAML::NodeType::Undefined) : root, "", {}});
}

YamlParamReader::~YamlParamReader() { delete state_; }

void YamlParamReader::finish() { state_->rejectUnknown(state_->stack.front()); }

void YamlParamReader::check(bool ok, std::string_view key, std::string_view reason) {
  if (ok) return;
  YAML::Node n = state_->stack.back().node;
  YAML::Node at = (n.IsDefined() && n.IsMap()) ? YAML::Node(n[std::string(key)]) : n;
  state_->fail(at.IsDefined() ? at : n, key, std::string(reason));
}

void YamlParamReader::onBool(std::string_view key, bool& v, std::string_view) {
  YAML::Node n = state_->lookup(key);
  if (!n.IsDefined()) return;
  bool out{};
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, out)) {
    state_->fail(n, key, "expected true or false, got " + scalarText(n));
  }
  v = out;
}

void YamlParamReader::onInteger(std::string_view key, std::int64_t& v, std::string_view,
                                const Range<std::int64_t>& range) {
  YAML::Node n = state_->lookup(key);
  if (!n.IsDefined()) return;
  std::int64_t out{};
  if (!n.IsScalar() || !YAML::convert<std::int64_t>::decode(n, out)) {
    state_->fail(n, key, "expected an integer, got " + scalarText(n));
  }
  if (!range.contains(out)) {
    state_->fail(n, key, fmt::format("value {} is out of range {}", out, range.describe()));
  }
  v = out;
}

void YamlParamReader::onReal(std::string_view key, double& v, std::string_view,
                             const Range<double>& range) {
  YAML::Node n = state_->lookup(key);
  if (!n.IsDefined()) return;
  double out{};
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, out)) {
    state_->fail(n, key, "expected a number, got " + scalarText(n));
  }
  if (!std::isfinite(out)) state_->fail(n, key, "expected a finite number, got " + scalarText(n));
  if (!range.contains(out)) {
    state_->fail(n, key, fmt::format("value {} is out of range {}", out, range.describe()));
  }
  v = out;
}

void YamlParamReader::onString(std::string_view key, std::string& v, std::string_view,
                               const std::vector<std::string>& allowed) {
  YAML::Node n = state_->lookup(key);
  if (!n.IsDefined()) return;
  if (!n.IsScalar()) state_->fail(n, key, "expected a string, got " + scalarText(n));
  std::string out = n.Scalar();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), out) == allowed.end()) {
    state_->fail(n, key, fmt::format("value '{}' is not one of: {}", out, join(allowed)));
  }
  v = std::move(out);
}

void YamlParamReader::onReals(std::string_view key, std::vector<double>& v, std::string_view,
                              const Range<double>& range, std::size_t size) {
  YAML::Node n = state_->lookup(key);
  if (!n.IsDefined()) return;
  if (!n.IsSequence()) state_->fail(n, key, "expected a list of numbers, got " + scalarText(n));
  if (size > 0 && n.size() != size) {
    state_->fail(n, key, fmt::format("expected {} numbers, got {}", size, n.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double x{};
    const YAML::Node e = n[i];
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, x) || !std::isfinite(x)) {
      state_->fail(e, fmt::format("{}[{}]", key, i), "expected a finite number, got " + scalarText(e));
    }
    if (!range.contains(x)) {
      state_->fail(e, fmt::format("{}[{}]", key, i),
                   fmt::format("value {} is out of range {}", x, range.describe()));
    }
    out.push_back(x);
  }
  v = std::move(out);
}

bool YamlParamReader::enterGroup(std::string_view key, std::string_view) {
  YAML::Node n = state_->lookup(key);
  if (n.IsDefined() && !n.IsMap()) state_->fail(n, key, "expected a mapping, got " + scalarText(n));
  state_->stack.push_back({n, state_->keyPath(key), {}});
  return true;
}

void YamlParamReader::leaveGroup() {
  state_->rejectUnknown(state_->stack.back());
  state_->stack.pop_back();
}

std::size_t YamlParamReader::enterList(std::string_view key, std::string_view,
                                       std::size_t default_size) {
  YAML::Node n = state_->lookup(key);
  if (n.IsDefined() && !n.IsSequence()) {
    state_->fail(n, key, "expected a list, got " + scalarText(n));
  }
  state_->stack.push_back({n, state_->keyPath(key), {}});
  return n.IsDefined() ? n.size() : default_size;
}

void YamlParamReader::enterElement(std::size_t index) {
  const auto& list = state_->stack.back();
  YAML::Node e = list.node.IsDefined() ? YAML::Node(list.node[index])
                                       : YAML::Node(YAML::NodeType::Undefined);
  const std::string path = fmt::format("{}[{}]", list.path, index);
  if (e.IsDefined() && !e.IsMap()) {
    throw ParamError(state_->file, lineOf(e), path, "expected a mapping, got " + scalarText(e));
  }
  state_->stack.push_back({e, path, {}});
}

void YamlParamReader::leaveElement() { leaveGroup(); }

void YamlParamReader::leaveList() { state_->stack.pop_back(); }

// ---------------------------------------------------------------------------------------------
// Writer

struct YamlParamWriter::State {
  YAML::Emitter out;
  bool closed = false;
};

YamlParamWriter::YamlParamWriter() : state_(new State) { state_->out << YAML::BeginMap; }
YamlParamWriter::~YamlParamWriter() { delete state_; }

std::string YamlParamWriter::str() {
  if (!state_->closed) {
    state_->out << YAML::EndMap;
    state_->closed = true;
  }
  return std::string(state_->out.c_str()) + "\n";
}

namespace {
template <class T>
void emit(YAML::Emitter& out, std::string_view key, const T& v, std::string_view doc,
          const std::string& range) {
  out << YAML::Key << std::string(key) << YAML::Value << v;
  std::string c(doc);
  if (!range.empty() && range != "any") c += (c.empty() ? "" : "; ") + std::string("range ") + range;
  if (!c.empty()) out << YAML::Comment(c);
}
}  // namespace

void YamlParamWriter::onBool(std::string_view key, bool& v, std::string_view doc) {
  emit(state_->out, key, v, doc, "");
}
void YamlParamWriter::onInteger(std::string_view key, std::int64_t& v, std::string_view doc,
                                const Range<std::int64_t>& range) {
  emit(state_->out, key, v, doc, range.describe());
}
void YamlParamWriter::onReal(std::string_view key, double& v, std::string_view doc,
                             const Range<double>& range) {
  emit(state_->out, key, v, doc, range.describe());
}
void YamlParamWriter::onString(std::string_view key, std::string& v, std::string_view doc,
                               const std::vector<std::string>& allowed) {
  emit(state_->out, key, v, doc, allowed.empty() ? "" : "one of " + join(allowed));
}
void YamlParamWriter::onReals(std::string_view key, std::vector<double>& v, std::string_view doc,
                              const Range<double>& range, std::size_t) {
  state_->out << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << v;
  std::string c(doc);
  if (range.describe() != "any") c += "; each " + range.describe();
  if (!c.empty()) state_->out << YAML::Comment(c);
}
bool YamlParamWriter::enterGroup(std::string_view key, std::string_view doc) {
  state_->out << YAML::Key << std::string(key);
  if (!doc.empty()) state_->out << YAML::Comment(std::string(doc));
  state_->out << YAML::Value << YAML::BeginMap;
  return true;
}
void YamlParamWriter::leaveGroup() { state_->out << YAML::EndMap; }
std::size_t YamlParamWriter::enterList(std::string_view key, std::string_view doc,
                                       std::size_t default_size) {
  state_->out << YAML::Key << std::string(key);
  if (!doc.empty()) state_->out << YAML::Comment(std::string(doc));
  state_->out << YAML::Value << YAML::BeginSeq;
  return default_size;
}
void YamlParamWriter::enterElement(std::size_t) { state_->out << YAML::BeginMap; }
void YamlParamWriter::leaveElement() { state_->out << YAML::EndMap; }
void YamlParamWriter::leaveList() { state_->out << YAML::EndSeq; }

// ---------------------------------------------------------------------------------------------

YAML::Node parseYamlText(const std::string& text, const std::filesystem::path& source_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(source_name, fmt::format("line {}, column {}: {}", e.mark.line + 1,
                                             e.mark.column + 1, e.msg));
  }
}

YAML::Node parseYamlFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file, "cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseYamlText(ss.str(), file);
}

}  // namespace brigade
