#include "brigade/io/movingai.hpp"

#include <sstream>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"

namespace brigade::io {

namespace {

std::vector<std::string> lines(const std::filesystem::path& file) {
  const std::string text = readFileBytes(file);
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  return out;
}

void checkCell(const std::filesystem::path& file, std::size_t line, const BenchmarkGrid& g, const Eigen::Vector3i& c,
               const char* what) {
  if (c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() >= g.width || c.y() >= g.height || c.z() >= g.depth)
    failFile(file, "line {}: {} ({}, {}, {}) lies outside the {} x {} x {} map", line, what, c.x(), c.y(), c.z(), g.width, g.height, g.depth);
}

}  // namespace

BenchmarkGrid readMovingAiMap(const std::filesystem::path& file) {
  const auto text = lines(file);
  BenchmarkGrid g;
  std::size_t i = 0;
  for (; i < text.size() && text[i] != "map"; ++i) {
    std::istringstream in(text[i]);
    std::string key;
    in >> key;
    if (key == "height") in >> g.height;
    else if (key == "width") in >> g.width;
    else if (key == "type") continue;
    else if (!key.empty()) failFile(file, "line {}: unexpected header '{}' (expected type, height, width, map)", i + 1, text[i]);
  }
  if (i == text.size()) failFile(file, "no 'map' line: not a Moving AI map");
  if (g.width <= 0 || g.height <= 0 || g.width > 100000 || g.height > 100000)
    failFile(file, "bad size {} x {} in the header", g.width, g.height);
  g.blocked.assign(static_cast<std::size_t>(g.width) * g.height, 1);
  for (int y = 0; y < g.height; ++y) {
    const std::size_t line = i + 1 + static_cast<std::size_t>(y);
    if (line >= text.size()) failFile(file, "the map has {} rows, the header says {}", y, g.height);
    const std::string& row = text[line];
    if (static_cast<int>(row.size()) < g.width) failFile(file, "line {}: row {} has {} cells, the header says {}", line + 1, y, row.size(), g.width);
    for (int x = 0; x < g.width; ++x) {
      const char c = row[static_cast<std::size_t>(x)];
      g.blocked[static_cast<std::size_t>(y) * g.width + x] = !(c == '.' || c == 'G' || c == 'S');
    }
  }
  return g;
}

std::vector<BenchmarkQuery> readMovingAiScenarios(const std::filesystem::path& file) {
  const auto text = lines(file);
  std::vector<BenchmarkQuery> out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i].empty() || text[i].rfind("version", 0) == 0) continue;
    std::istringstream in(text[i]);
    int bucket, w, h;
    std::string map;
    BenchmarkQuery q;
    if (!(in >> bucket >> map >> w >> h >> q.start.x() >> q.start.y() >> q.goal.x() >> q.goal.y() >> q.optimal))
      failFile(file, "line {}: expected 'bucket map width height sx sy gx gy length'", i + 1);
    q.start.z() = q.goal.z() = 0;
    out.push_back(q);
  }
  return out;
}

BenchmarkGrid readMovingAi3dMap(const std::filesystem::path& file) {
  const auto text = lines(file);
  BenchmarkGrid g;
  if (text.empty()) failFile(file, "empty file: not a Moving AI 3D map");
  {
    std::istringstream in(text[0]);
    std::string key;
    if (!(in >> key >> g.width >> g.height >> g.depth) || key != "voxel")
      failFile(file, "line 1: expected 'voxel X Y Z'");
  }
  if (g.width <= 0 || g.height <= 0 || g.depth <= 0 || static_cast<double>(g.width) * g.height * g.depth > 2e9)
    failFile(file, "line 1: bad size {} x {} x {}", g.width, g.height, g.depth);
  g.blocked.assign(static_cast<std::size_t>(g.width) * g.height * g.depth, 0);
  for (std::size_t i = 1; i < text.size(); ++i) {
    if (text[i].empty()) continue;
    std::istringstream in(text[i]);
    Eigen::Vector3i c;
    if (!(in >> c.x() >> c.y() >> c.z())) failFile(file, "line {}: expected 'x y z'", i + 1);
    checkCell(file, i + 1, g, c, "voxel");
    g.blocked[(static_cast<std::size_t>(c.z()) * g.height + c.y()) * g.width + c.x()] = 1;
  }
  return g;
}

std::vector<BenchmarkQuery> readMovingAi3dScenarios(const std::filesystem::path& file) {
  const auto text = lines(file);
  std::vector<BenchmarkQuery> out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i].empty() || text[i].rfind("version", 0) == 0) continue;
    std::istringstream in(text[i]);
    BenchmarkQuery q;
    double ratio;
    if (!(in >> q.start.x() >> q.start.y() >> q.start.z() >> q.goal.x() >> q.goal.y() >> q.goal.z() >> q.optimal >> ratio)) {
      if (out.empty() && text[i].find(' ') == std::string::npos) continue;  // the map name line
      failFile(file, "line {}: expected 'sx sy sz gx gy gz cost ratio'", i + 1);
    }
    out.push_back(q);
  }
  return out;
}

std::vector<BenchmarkQuery> readAnyaResults(const std::filesystem::path& file) {
  const auto text = lines(file);
  if (text.empty()) failFile(file, "empty file: not an Anya result CSV");
  std::vector<std::string> header;
  {
    std::istringstream in(text[0]);
    std::string field;
    while (std::getline(in, field, ';')) header.push_back(field);
  }
  auto column = [&](const std::string& name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    failFile(file, "line 1: no '{}' column", name);
  };
  const std::size_t start_col = column("start"), target_col = column("target"), length_col = column("length");
  std::vector<BenchmarkQuery> out;
  for (std::size_t i = 1; i < text.size(); ++i) {
    if (text[i].empty()) continue;
    std::vector<std::string> f;
    std::istringstream in(text[i]);
    std::string field;
    while (std::getline(in, field, ';')) f.push_back(field);
    BenchmarkQuery q;
    auto point = [&](std::size_t col, Eigen::Vector3i& p) {
      if (col >= f.size() || std::sscanf(f[col].c_str(), "(%d,%d)", &p.x(), &p.y()) != 2)
        failFile(file, "line {}: column {} is not a point '(x,y)'", i + 1, header[col]);
      p.z() = 0;
    };
    point(start_col, q.start);
    point(target_col, q.goal);
    if (length_col >= f.size()) failFile(file, "line {}: no length", i + 1);
    try {
      q.optimal = std::stod(f[length_col]);
    } catch (const std::exception&) {
      failFile(file, "line {}: length '{}' is not a number", i + 1, f[length_col]);
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace brigade::io
