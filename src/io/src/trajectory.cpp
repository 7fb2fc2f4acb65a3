#include "brigade/io/trajectory.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"

namespace brigade::io {
namespace {

// Parses the numeric rows of a space-separated text file; every row must have `columns` values.
std::vector<std::vector<double>> readRows(const std::filesystem::path& path, std::size_t columns,
                                          const char* format_name) {
  const std::string text = readFileBytes(path);
  std::vector<std::vector<double>> rows;
  std::size_t pos = 0;
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) pos = 3;  // UTF-8 byte order mark
  int line_no = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string_view line(text.data() + pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',')) ++i;
      if (i >= line.size()) break;
      const char* b = line.data() + i;
      const char* e = line.data() + line.size();
      const char* tok_end = b;
      while (tok_end < e && *tok_end != ' ' && *tok_end != '\t' && *tok_end != ',') ++tok_end;
      double v = 0;
      const char* start = (*b == '+') ? b + 1 : b;
      const auto r = std::from_chars(start, tok_end, v);
      if (r.ec != std::errc() || r.ptr != tok_end) {
        failFile(path, "line {}: '{}' is not a number", line_no, std::string_view(b, tok_end - b));
      }
      if (!std::isfinite(v)) failFile(path, "line {}: value {} is not finite", line_no, v);
      row.push_back(v);
      i = static_cast<std::size_t>(tok_end - line.data());
    }
    if (row.size() != columns) {
      failFile(path, "line {}: {} values, a {} line has {}", line_no, row.size(), format_name, columns);
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) failFile(path, "holds no poses");
  return rows;
}

}  // namespace

TrajectoryFormat trajectoryFormatFromName(std::string_view name) {
  if (name == "kitti") return TrajectoryFormat::Kitti;
  if (name == "tum") return TrajectoryFormat::Tum;
  throw Error(fmt::format("unknown trajectory format '{}' (expected kitti or tum)", name));
}

Trajectory readKittiTrajectory(const std::filesystem::path& path) {
  Trajectory t;
  for (const auto& r : readRows(path, 12, "KITTI")) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.matrix().topRows<3>() << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10], r[11];
    t.poses.push_back(p);
  }
  return t;
}

Trajectory readTumTrajectory(const std::filesystem::path& path) {
  Trajectory t;
  int index = 0;
  for (const auto& r : readRows(path, 8, "TUM")) {
    Eigen::Quaterniond q(r[7], r[4], r[5], r[6]);
    const double n = q.norm();
    if (!(n > 1e-9)) failFile(path, "pose {} has a zero quaternion", index);
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = q.normalized().toRotationMatrix();
    p.translation() << r[1], r[2], r[3];
    if (!t.stamps.empty() && r[0] < t.stamps.back()) {
      failFile(path, "pose {} has timestamp {} before the previous one {}", index, r[0], t.stamps.back());
    }
    t.stamps.push_back(r[0]);
    t.poses.push_back(p);
    ++index;
  }
  return t;
}

Trajectory readTrajectory(const std::filesystem::path& path, TrajectoryFormat format) {
  return format == TrajectoryFormat::Kitti ? readKittiTrajectory(path) : readTumTrajectory(path);
}

void writeKittiTrajectory(const std::filesystem::path& path, const Trajectory& t) {
  std::string out;
  for (const auto& p : t.poses) {
    const auto& m = p.matrix();
    out += fmt::format("{:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e}\n", m(0, 0),
                       m(0, 1), m(0, 2), m(0, 3), m(1, 0), m(1, 1), m(1, 2), m(1, 3), m(2, 0),
                       m(2, 1), m(2, 2), m(2, 3));
  }
  writeFileAtomically(path, out);
}

void writeTumTrajectory(const std::filesystem::path& path, const Trajectory& t) {
  if (t.stamps.size() != t.poses.size()) {
    failFile(path, "a TUM trajectory needs one timestamp per pose ({} stamps, {} poses)", t.stamps.size(), t.poses.size());
  }
  std::string out;
  for (std::size_t i = 0; i < t.poses.size(); ++i) {
    const Eigen::Quaterniond q(t.poses[i].linear());
    const auto& x = t.poses[i].translation();
    out += fmt::format("{:.9f} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", t.stamps[i], x.x(),
                       x.y(), x.z(), q.x(), q.y(), q.z(), q.w());
  }
  writeFileAtomically(path, out);
}

}  // namespace brigade::io
