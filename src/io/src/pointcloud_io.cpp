#include "brigade/io/pointcloud_io.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"

namespace brigade::io {
namespace {

// ---------------------------------------------------------------------------------------------
// Columns shared by PCD and PLY

enum class Scalar { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };
enum class Role { X, Y, Z, Intensity, Ring, Time, Other };

std::size_t sizeOf(Scalar s) {
  switch (s) {
    case Scalar::I8: case Scalar::U8: return 1;
    case Scalar::I16: case Scalar::U16: return 2;
    case Scalar::I32: case Scalar::U32: case Scalar::F32: return 4;
    default: return 8;
  }
}

Role roleOf(const std::string& name) {
  if (name == "x") return Role::X;
  if (name == "y") return Role::Y;
  if (name == "z") return Role::Z;
  if (name == "intensity" || name == "scalar_intensity" || name == "i") return Role::Intensity;
  if (name == "ring") return Role::Ring;
  if (name == "time" || name == "t" || name == "timestamp") return Role::Time;
  return Role::Other;
}

template <class T>
T loadAs(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap && sizeof(T) > 1) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

double decode(const char* p, Scalar s, bool swap) {
  switch (s) {
    case Scalar::I8: return loadAs<std::int8_t>(p, swap);
    case Scalar::U8: return loadAs<std::uint8_t>(p, swap);
    case Scalar::I16: return loadAs<std::int16_t>(p, swap);
    case Scalar::U16: return loadAs<std::uint16_t>(p, swap);
    case Scalar::I32: return loadAs<std::int32_t>(p, swap);
    case Scalar::U32: return loadAs<std::uint32_t>(p, swap);
    case Scalar::I64: return static_cast<double>(loadAs<std::int64_t>(p, swap));
    case Scalar::U64: return static_cast<double>(loadAs<std::uint64_t>(p, swap));
    case Scalar::F32: return loadAs<float>(p, swap);
    case Scalar::F64: return loadAs<double>(p, swap);
  }
  return 0;
}

struct Column {
  std::string name;
  Role role = Role::Other;
  Scalar type = Scalar::F32;
  std::size_t count = 1;   // elements per point (PCD COUNT)
  std::size_t offset = 0;  // bytes from the start of the row
};

// Collects decoded rows into a cloud, applying the non-finite policy.
class CloudBuilder {
 public:
  CloudBuilder(const std::vector<Column>& columns, const std::filesystem::path& source,
               PointCloudReadOptions options, std::size_t expected)
      : source_(&source), options_(options) {
    for (const auto& c : columns) {
      if (c.role == Role::Intensity) has_intensity_ = true;
      if (c.role == Role::Ring) has_ring_ = true;
      if (c.role == Role::Time) has_time_ = true;
    }
    cloud_.points.reserve(expected);
    if (has_intensity_) cloud_.intensity.reserve(expected);
    if (has_ring_) cloud_.ring.reserve(expected);
    if (has_time_) cloud_.time.reserve(expected);
  }
  // values[role] for the point with index `index` in the file.
  void add(const double (&v)[7], std::size_t index) {
    const double x = v[0], y = v[1], z = v[2];
    const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z) &&
                        std::abs(x) < 1e30 && std::abs(y) < 1e30 && std::abs(z) < 1e30;
    if (!finite) {
      if (options_.non_finite == NonFinitePoints::Drop) return;
      failFile(*source_, "point {} has a non-finite coordinate ({}, {}, {})", index, x, y, z);
    }
    cloud_.points.emplace_back(static_cast<float>(x), static_cast<float>(y),
                               static_cast<float>(z));
    if (has_intensity_) cloud_.intensity.push_back(static_cast<float>(v[3]));
    if (has_ring_) {
      if (!(v[4] >= 0 && v[4] <= 65535)) failFile(*source_, "point {} has ring {} outside 0..65535", index, v[4]);
      cloud_.ring.push_back(static_cast<std::uint16_t>(v[4]));
    }
    if (has_time_) cloud_.time.push_back(static_cast<float>(v[5]));
  }
  msgs::PointCloud take() { return std::move(cloud_); }

 private:
  const std::filesystem::path* source_;
  PointCloudReadOptions options_;
  bool has_intensity_ = false, has_ring_ = false, has_time_ = false;
  msgs::PointCloud cloud_;
};

void requireXyz(const std::vector<Column>& columns, const std::filesystem::path& source) {
  bool seen[3] = {false, false, false};
  for (const auto& c : columns) {
    if (c.role == Role::X || c.role == Role::Y || c.role == Role::Z) {
      const int k = static_cast<int>(c.role);
      if (seen[k]) failFile(source, "field '{}' appears twice", c.name);
      if (c.count != 1) failFile(source, "field '{}' must have COUNT 1, has {}", c.name, c.count);
      seen[k] = true;
    }
  }
  if (!seen[0] || !seen[1] || !seen[2]) failFile(source, "has no x, y and z fields");
}

bool parseNumber(std::string_view token, double& out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  if (r.ec == std::errc() && r.ptr == e) return true;
  // from_chars does not accept "nan"/"inf" spelled every way writers spell them.
  std::string t(token);
  for (auto& ch : t) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (t == "nan" || t == "-nan" || t == "+nan") { out = std::numeric_limits<double>::quiet_NaN(); return true; }
  if (t == "inf" || t == "+inf") { out = std::numeric_limits<double>::infinity(); return true; }
  if (t == "-inf") { out = -std::numeric_limits<double>::infinity(); return true; }
  return false;
}

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

// Reads the next line starting at `pos` (without the newline); false at the end.
bool nextLine(std::string_view bytes, std::size_t& pos, std::string_view& line) {
  if (pos >= bytes.size()) return false;
  const std::size_t nl = bytes.find('\n', pos);
  const std::size_t end = nl == std::string_view::npos ? bytes.size() : nl;
  line = bytes.substr(pos, end - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = nl == std::string_view::npos ? bytes.size() : nl + 1;
  return true;
}

std::size_t parseCount(std::string_view token, const std::filesystem::path& source,
                       std::string_view what) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
  if (r.ec != std::errc() || r.ptr != token.data() + token.size()) {
    failFile(source, "{} '{}' is not a non-negative integer", what, token);
  }
  if (v > (std::uint64_t{1} << 40)) failFile(source, "{} {} is absurdly large", what, v);
  return static_cast<std::size_t>(v);
}

// ---------------------------------------------------------------------------------------------
// LZF (liblzf's format, used by PCD binary_compressed)

bool lzfDecompress(const unsigned char* in, std::size_t in_len, unsigned char* out,
                   std::size_t out_len) {
  std::size_t ip = 0, op = 0;
  while (ip < in_len) {
    unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (ip + len > in_len || op + len > out_len) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_len) return false;
        len += in[ip++];
      }
      if (ip >= in_len) return false;
      const std::size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
      len += 2;
      if (back > op || op + len > out_len) return false;
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];
    }
  }
  return op == out_len;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// PCD

msgs::PointCloud parsePcd(std::string_view bytes, const std::filesystem::path& source,
                          PointCloudReadOptions options) {
  std::vector<std::string> names;
  std::vector<std::size_t> sizes, counts;
  std::vector<char> types;
  std::size_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false;
  std::string data;
  std::size_t pos = 0;
  std::string_view line;
  int line_no = 0;
  while (data.empty()) {
    if (!nextLine(bytes, pos, line)) failFile(source, "PCD header ends before its DATA line");
    ++line_no;
    const auto words = splitWords(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string key(words[0]);
    const std::vector<std::string_view> args(words.begin() + 1, words.end());
    if (line_no == 1 && key != "VERSION" && key != "FIELDS") {
      failFile(source, "not a PCD file (line 1 is '{}')", line.substr(0, 40));
    }
    if (key == "VERSION") {
    } else if (key == "FIELDS" || key == "COLUMNS") {
      for (auto a : args) names.emplace_back(a);
    } else if (key == "SIZE") {
      for (auto a : args) sizes.push_back(parseCount(a, source, "SIZE"));
    } else if (key == "TYPE") {
      for (auto a : args) {
        if (a.size() != 1 || (a[0] != 'F' && a[0] != 'I' && a[0] != 'U')) {
          failFile(source, "line {}: TYPE '{}' is not F, I or U", line_no, a);
        }
        types.push_back(a[0]);
      }
    } else if (key == "COUNT") {
      for (auto a : args) counts.push_back(parseCount(a, source, "COUNT"));
    } else if (key == "WIDTH") {
      if (args.size() != 1) failFile(source, "line {}: WIDTH needs one value", line_no);
      width = parseCount(args[0], source, "WIDTH");
      have_width = true;
    } else if (key == "HEIGHT") {
      if (args.size() != 1) failFile(source, "line {}: HEIGHT needs one value", line_no);
      height = parseCount(args[0], source, "HEIGHT");
    } else if (key == "POINTS") {
      if (args.size() != 1) failFile(source, "line {}: POINTS needs one value", line_no);
      points = parseCount(args[0], source, "POINTS");
      have_points = true;
    } else if (key == "VIEWPOINT") {
    } else if (key == "DATA") {
      if (args.size() != 1) failFile(source, "line {}: DATA needs one value", line_no);
      data = std::string(args[0]);
    } else {
      failFile(source, "line {}: unknown PCD header keyword '{}'", line_no, key);
    }
  }
  if (names.empty()) failFile(source, "PCD header has no FIELDS");
  if (counts.empty()) counts.assign(names.size(), 1);
  if (sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size()) {
    failFile(source, "PCD header lists {} FIELDS but {} SIZE, {} TYPE and {} COUNT entries",
             names.size(), sizes.size(), types.size(), counts.size());
  }
  if (!have_width) failFile(source, "PCD header has no WIDTH");
  if (height != 0 && width > std::numeric_limits<std::size_t>::max() / height) {
    failFile(source, "WIDTH x HEIGHT overflows");
  }
  if (!have_points) points = width * height;
  if (points != width * height) {
    failFile(source, "POINTS {} differs from WIDTH x HEIGHT = {} x {}", points, width, height);
  }

  std::vector<Column> columns;
  std::size_t row = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    Column c;
    c.name = names[i];
    c.role = names[i] == "_" ? Role::Other : roleOf(names[i]);
    c.count = counts[i];
    if (c.count == 0 || c.count > 4096) failFile(source, "field '{}' has COUNT {}", c.name, c.count);
    const std::size_t s = sizes[i];
    switch (types[i]) {
      case 'F':
        if (s != 4 && s != 8) failFile(source, "field '{}': TYPE F needs SIZE 4 or 8, not {}", c.name, s);
        c.type = s == 4 ? Scalar::F32 : Scalar::F64;
        break;
      case 'I':
      case 'U': {
        const bool u = types[i] == 'U';
        if (s == 1) c.type = u ? Scalar::U8 : Scalar::I8;
        else if (s == 2) c.type = u ? Scalar::U16 : Scalar::I16;
        else if (s == 4) c.type = u ? Scalar::U32 : Scalar::I32;
        else if (s == 8) c.type = u ? Scalar::U64 : Scalar::I64;
        else failFile(source, "field '{}': TYPE {} needs SIZE 1, 2, 4 or 8, not {}", c.name, types[i], s);
        break;
      }
    }
    c.offset = row;
    row += s * c.count;
    columns.push_back(c);
  }
  requireXyz(columns, source);

  const std::string_view body = bytes.substr(pos);
  CloudBuilder builder(columns, source, options, 0);
  double v[7] = {0, 0, 0, 0, 0, 0, 0};

  auto decodeRow = [&](const char* rowp, std::size_t index) {
    for (const auto& c : columns) {
      if (c.role != Role::Other) v[static_cast<int>(c.role)] = decode(rowp + c.offset, c.type, false);
    }
    builder.add(v, index);
  };

  if (data == "ascii") {
    if (points > body.size() / 2 + 1) failFile(source, "POINTS {} cannot fit in {} bytes of ascii data", points, body.size());
    builder = CloudBuilder(columns, source, options, points);
    std::size_t bpos = 0, index = 0;
    std::size_t values_per_row = 0;
    for (const auto& c : columns) values_per_row += c.count;
    while (index < points) {
      if (!nextLine(body, bpos, line)) failFile(source, "ascii data ends after {} of {} points", index, points);
      const auto words = splitWords(line);
      if (words.empty()) continue;
      if (words.size() != values_per_row) {
        failFile(source, "point {} has {} values, the header says {}", index, words.size(), values_per_row);
      }
      std::size_t w = 0;
      for (const auto& c : columns) {
        double x = 0;
        if (!parseNumber(words[w], x)) failFile(source, "point {}: '{}' is not a number", index, words[w]);
        if (c.role != Role::Other) v[static_cast<int>(c.role)] = x;
        w += c.count;
      }
      builder.add(v, index);
      ++index;
    }
  } else if (data == "binary") {
    if (row != 0 && points > body.size() / row) {
      failFile(source, "header promises {} points of {} bytes but only {} bytes follow", points, row, body.size());
    }
    builder = CloudBuilder(columns, source, options, points);
    for (std::size_t i = 0; i < points; ++i) decodeRow(body.data() + i * row, i);
  } else if (data == "binary_compressed") {
    if (body.size() < 8) failFile(source, "binary_compressed data is shorter than its 8-byte size header");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, body.data(), 4);
    std::memcpy(&uncompressed, body.data() + 4, 4);
    if (compressed > body.size() - 8) failFile(source, "compressed size {} exceeds the {} bytes that follow", compressed, body.size() - 8);
    if (row != 0 && points > std::numeric_limits<std::uint32_t>::max() / row) failFile(source, "POINTS {} too many for binary_compressed", points);
    if (uncompressed != points * row) {
      failFile(source, "uncompressed size {} differs from POINTS x row size = {}", uncompressed, points * row);
    }
    std::vector<unsigned char> raw(uncompressed);
    if (uncompressed > 0 &&
        !lzfDecompress(reinterpret_cast<const unsigned char*>(body.data() + 8), compressed, raw.data(), raw.size())) {
      failFile(source, "binary_compressed data is corrupt (LZF decompression failed)");
    }
    builder = CloudBuilder(columns, source, options, points);
    // Column-major after decompression: all values of field 0, then field 1, ...
    std::vector<std::size_t> start(columns.size());
    std::size_t acc = 0;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      start[k] = acc;
      acc += points * sizeOf(columns[k].type) * columns[k].count;
    }
    const char* base = reinterpret_cast<const char*>(raw.data());
    for (std::size_t i = 0; i < points; ++i) {
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const auto& c = columns[k];
        const std::size_t elem = sizeOf(c.type) * c.count;
        if (c.role != Role::Other) v[static_cast<int>(c.role)] = decode(base + start[k] + i * elem, c.type, false);
      }
      builder.add(v, i);
    }
  } else {
    failFile(source, "DATA '{}' is not ascii, binary or binary_compressed", data);
  }
  return builder.take();
}

msgs::PointCloud readPcd(const std::filesystem::path& path, PointCloudReadOptions options) {
  return parsePcd(readFileBytes(path), path, options);
}

// ---------------------------------------------------------------------------------------------
// PLY

namespace {

struct PlyProperty {
  std::string name;
  Scalar type = Scalar::F32;
  bool is_list = false;
  Scalar count_type = Scalar::U8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

Scalar plyScalar(std::string_view t, const std::filesystem::path& source) {
  if (t == "char" || t == "int8") return Scalar::I8;
  if (t == "uchar" || t == "uint8") return Scalar::U8;
  if (t == "short" || t == "int16") return Scalar::I16;
  if (t == "ushort" || t == "uint16") return Scalar::U16;
  if (t == "int" || t == "int32") return Scalar::I32;
  if (t == "uint" || t == "uint32") return Scalar::U32;
  if (t == "float" || t == "float32") return Scalar::F32;
  if (t == "double" || t == "float64") return Scalar::F64;
  failFile(source, "unknown PLY property type '{}'", t);
}

}  // namespace

msgs::PointCloud parsePly(std::string_view bytes, const std::filesystem::path& source,
                          PointCloudReadOptions options) {
  std::size_t pos = 0;
  std::string_view line;
  if (!nextLine(bytes, pos, line) || line != "ply") failFile(source, "not a PLY file (no 'ply' magic on line 1)");
  enum class Format { Ascii, Little, Big } format = Format::Ascii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  int line_no = 1;
  for (;;) {
    if (!nextLine(bytes, pos, line)) failFile(source, "PLY header has no end_header");
    ++line_no;
    const auto w = splitWords(line);
    if (w.empty()) continue;
    if (w[0] == "end_header") break;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3) failFile(source, "line {}: malformed format line", line_no);
      if (w[1] == "ascii") format = Format::Ascii;
      else if (w[1] == "binary_little_endian") format = Format::Little;
      else if (w[1] == "binary_big_endian") format = Format::Big;
      else failFile(source, "line {}: unknown PLY format '{}'", line_no, w[1]);
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) failFile(source, "line {}: malformed element line", line_no);
      elements.push_back({std::string(w[1]), parseCount(w[2], source, "element count"), {}});
    } else if (w[0] == "property") {
      if (elements.empty()) failFile(source, "line {}: property before any element", line_no);
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        p.count_type = plyScalar(w[2], source);
        p.type = plyScalar(w[3], source);
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        p.type = plyScalar(w[1], source);
        p.name = std::string(w[2]);
      } else {
        failFile(source, "line {}: malformed property line", line_no);
      }
      elements.back().properties.push_back(p);
    } else {
      failFile(source, "line {}: unknown PLY header keyword '{}'", line_no, w[0]);
    }
  }
  if (!have_format) failFile(source, "PLY header has no format line");

  const std::string_view body = bytes.substr(pos);
  const bool swap = (format == Format::Big) == (std::endian::native == std::endian::little);
  std::size_t bpos = 0;  // position in body
  for (const auto& el : elements) {
    const bool is_vertex = el.name == "vertex";
    std::vector<Column> columns;
    std::size_t row = 0;
    bool fixed = true;
    for (const auto& p : el.properties) {
      if (p.is_list) fixed = false;
      Column c{p.name, is_vertex ? roleOf(p.name) : Role::Other, p.type, 1, row};
      if (is_vertex && p.is_list && c.role != Role::Other) failFile(source, "vertex property '{}' is a list", p.name);
      row += sizeOf(p.type);
      columns.push_back(c);
    }
    if (is_vertex) requireXyz(columns, source);
    if (format != Format::Ascii) {
      if (fixed) {
        if (row != 0 && el.count > (body.size() - bpos) / row) {
          failFile(source, "element '{}' promises {} rows of {} bytes but only {} bytes follow", el.name, el.count, row, body.size() - bpos);
        }
      } else if (el.count > body.size() - bpos) {
        failFile(source, "element '{}' promises {} rows but only {} bytes follow", el.name, el.count, body.size() - bpos);
      }
    } else if (el.count > (body.size() - bpos) / 2 + 1) {
      failFile(source, "element '{}' promises {} rows that cannot fit in the ascii data", el.name, el.count);
    }
    if (!is_vertex) {
      // Skip the element.
      if (format == Format::Ascii) {
        for (std::size_t i = 0; i < el.count; ++i) {
          if (!nextLine(body, bpos, line)) failFile(source, "data ends inside element '{}'", el.name);
        }
      } else if (fixed) {
        bpos += el.count * row;
      } else {
        for (std::size_t i = 0; i < el.count; ++i) {
          for (const auto& p : el.properties) {
            std::size_t n = 1;
            if (p.is_list) {
              if (bpos + sizeOf(p.count_type) > body.size()) failFile(source, "data ends inside element '{}'", el.name);
              const double cnt = decode(body.data() + bpos, p.count_type, swap);
              if (!(cnt >= 0)) failFile(source, "element '{}' has a negative list length", el.name);
              n = static_cast<std::size_t>(cnt);
              bpos += sizeOf(p.count_type);
            }
            if (n > (body.size() - bpos) / sizeOf(p.type)) failFile(source, "data ends inside element '{}'", el.name);
            bpos += n * sizeOf(p.type);
          }
        }
      }
      continue;
    }
    CloudBuilder builder(columns, source, options, el.count);
    double v[7] = {0, 0, 0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < el.count; ++i) {
      if (format == Format::Ascii) {
        if (!nextLine(body, bpos, line)) failFile(source, "ascii data ends after {} of {} vertices", i, el.count);
        const auto words = splitWords(line);
        if (words.size() != columns.size()) failFile(source, "vertex {} has {} values, the header says {}", i, words.size(), columns.size());
        for (std::size_t k = 0; k < columns.size(); ++k) {
          double x = 0;
          if (!parseNumber(words[k], x)) failFile(source, "vertex {}: '{}' is not a number", i, words[k]);
          if (columns[k].role != Role::Other) v[static_cast<int>(columns[k].role)] = x;
        }
      } else {
        const char* rowp = body.data() + bpos;
        for (const auto& c : columns) {
          if (c.role != Role::Other) v[static_cast<int>(c.role)] = decode(rowp + c.offset, c.type, swap);
        }
        bpos += row;
      }
      builder.add(v, i);
    }
    return builder.take();
  }
  failFile(source, "PLY file has no vertex element");
}

msgs::PointCloud readPly(const std::filesystem::path& path, PointCloudReadOptions options) {
  return parsePly(readFileBytes(path), path, options);
}

msgs::PointCloud readPointCloud(const std::filesystem::path& path, PointCloudReadOptions options) {
  const std::string ext = extensionOf(path);
  if (ext == "pcd") return readPcd(path, options);
  if (ext == "ply") return readPly(path, options);
  failFile(path, "unknown point cloud extension '.{}' (expected .pcd or .ply)", ext);
}

// ---------------------------------------------------------------------------------------------
// Writers

namespace {

void checkWritable(const std::filesystem::path& path, const msgs::PointCloud& cloud) {
  if (!cloud.consistent()) failFile(path, "refusing to write a cloud whose columns differ in length");
}

template <class T>
void append(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// One point in the column order both writers declare: x y z [intensity] [ring] [time].
void appendRow(std::string& out, const msgs::PointCloud& cloud, std::size_t i, bool ascii) {
  const auto& p = cloud.points[i];
  if (ascii) {
    out += fmt::format("{} {} {}", p.x(), p.y(), p.z());
    if (cloud.hasIntensity()) out += fmt::format(" {}", cloud.intensity[i]);
    if (cloud.hasRing()) out += fmt::format(" {}", cloud.ring[i]);
    if (cloud.hasTime()) out += fmt::format(" {}", cloud.time[i]);
    out += '\n';
    return;
  }
  append(out, p.x());
  append(out, p.y());
  append(out, p.z());
  if (cloud.hasIntensity()) append(out, cloud.intensity[i]);
  if (cloud.hasRing()) append(out, cloud.ring[i]);
  if (cloud.hasTime()) append(out, cloud.time[i]);
}

}  // namespace

void writePcd(const std::filesystem::path& path, const msgs::PointCloud& cloud,
              PcdEncoding encoding) {
  checkWritable(path, cloud);
  std::string fields = "x y z", size = "4 4 4", type = "F F F", count = "1 1 1";
  if (cloud.hasIntensity()) { fields += " intensity"; size += " 4"; type += " F"; count += " 1"; }
  if (cloud.hasRing()) { fields += " ring"; size += " 2"; type += " U"; count += " 1"; }
  if (cloud.hasTime()) { fields += " time"; size += " 4"; type += " F"; count += " 1"; }
  std::string out = fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS {}\nSIZE {}\nTYPE {}\n"
      "COUNT {}\nWIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA {}\n",
      fields, size, type, count, cloud.size(), cloud.size(),
      encoding == PcdEncoding::Ascii ? "ascii" : "binary");
  for (std::size_t i = 0; i < cloud.size(); ++i) appendRow(out, cloud, i, encoding == PcdEncoding::Ascii);
  writeFileAtomically(path, out);
}

void writePly(const std::filesystem::path& path, const msgs::PointCloud& cloud,
              PlyEncoding encoding) {
  checkWritable(path, cloud);
  const bool binary = encoding == PlyEncoding::BinaryLittleEndian;
  if (binary && std::endian::native != std::endian::little) {
    failFile(path, "binary little endian PLY writing needs a little-endian machine");
  }
  std::string out = fmt::format("ply\nformat {} 1.0\ncomment written by brigade\nelement vertex {}\n"
                                "property float x\nproperty float y\nproperty float z\n",
                                binary ? "binary_little_endian" : "ascii", cloud.size());
  if (cloud.hasIntensity()) out += "property float intensity\n";
  if (cloud.hasRing()) out += "property ushort ring\n";
  if (cloud.hasTime()) out += "property float time\n";
  out += "end_header\n";
  for (std::size_t i = 0; i < cloud.size(); ++i) appendRow(out, cloud, i, !binary);
  writeFileAtomically(path, out);
}

void writePointCloud(const std::filesystem::path& path, const msgs::PointCloud& cloud) {
  const std::string ext = extensionOf(path);
  if (ext == "pcd") return writePcd(path, cloud);
  if (ext == "ply") return writePly(path, cloud);
  failFile(path, "unknown point cloud extension '.{}' (expected .pcd or .ply)", ext);
}

}  // namespace brigade::io
