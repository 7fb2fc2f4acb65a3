#include "brigade/io/octomap_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <octomap/OcTree.h>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"

namespace brigade::io {
namespace {

constexpr int kTreeDepth = 16;  // liboctomap's fixed depth

// Walks the node stream as liboctomap will read it, without building anything; returns the
// number of nodes, or throws when the stream is truncated or deeper than the tree can be.
std::size_t scanNodes(std::string_view data, std::size_t& pos, int depth,
                      const std::filesystem::path& source) {
  if (pos + 2 > data.size()) failFile(source, "tree data is truncated at byte {}", pos);
  const auto lo = static_cast<unsigned char>(data[pos]);
  const auto hi = static_cast<unsigned char>(data[pos + 1]);
  pos += 2;
  std::size_t nodes = 1;
  for (int i = 0; i < 8; ++i) {
    const unsigned bits = i < 4 ? (lo >> (2 * i)) & 3u : (hi >> (2 * (i - 4))) & 3u;
    if (bits == 3u) {
      if (depth + 1 >= kTreeDepth) {
        failFile(source, "tree data nests deeper than the {} levels of an OctoMap", kTreeDepth);
      }
      nodes += scanNodes(data, pos, depth + 1, source);
    } else if (bits != 0u) {
      ++nodes;
    }
  }
  return nodes;
}

}  // namespace

std::size_t OctomapLeaves::occupiedCellCount() const {
  std::size_t n = 0;
  for (const auto& l : occupied) {
    const auto side = static_cast<std::size_t>(std::llround(l.size / resolution));
    n += side * side * side;
  }
  return n;
}

void OctomapLeaves::occupiedBounds(Eigen::Vector3d& min, Eigen::Vector3d& max) const {
  min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  max = -min;
  for (const auto& l : occupied) {
    min = min.cwiseMin(l.center - Eigen::Vector3d::Constant(l.size / 2));
    max = max.cwiseMax(l.center + Eigen::Vector3d::Constant(l.size / 2));
  }
}

OctomapLeaves parseOctomap(std::string_view bytes, const std::filesystem::path& source) {
  static constexpr std::string_view kMagic = "# Octomap OcTree binary file";
  if (bytes.substr(0, kMagic.size()) != kMagic) {
    if (bytes.substr(0, 21) == "# Octomap OcTree file") {
      failFile(source, "is a full OctoMap (.ot) file; only binary trees (.bt) are supported");
    }
    failFile(source, "not an OctoMap binary tree (missing '{}' on line 1)", kMagic);
  }
  std::size_t pos = bytes.find('\n');
  if (pos == std::string_view::npos) failFile(source, "header is truncated");
  ++pos;
  std::string id;
  double resolution = -1;
  std::size_t size = 0;
  bool have_size = false, have_data = false;
  while (!have_data) {
    const std::size_t nl = bytes.find('\n', pos);
    if (nl == std::string_view::npos) failFile(source, "header ends before its 'data' line");
    std::string_view line = bytes.substr(pos, nl - pos);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    const std::size_t sp = line.find(' ');
    const std::string_view key = line.substr(0, sp);
    const std::string_view value = sp == std::string_view::npos ? "" : line.substr(sp + 1);
    if (key == "id") {
      id = std::string(value);
    } else if (key == "size") {
      const auto r = std::from_chars(value.data(), value.data() + value.size(), size);
      if (r.ec != std::errc()) failFile(source, "header 'size {}' is not a count", value);
      have_size = true;
    } else if (key == "res") {
      const auto r = std::from_chars(value.data(), value.data() + value.size(), resolution);
      if (r.ec != std::errc()) failFile(source, "header 'res {}' is not a number", value);
    } else if (key == "data") {
      have_data = true;
    } else {
      failFile(source, "unknown header line '{}'", line.substr(0, 60));
    }
  }
  if (id != "OcTree") failFile(source, "tree type '{}' is not OcTree", id);
  if (!have_size) failFile(source, "header has no 'size' line");
  if (!(resolution > 1e-6 && resolution < 1e3)) failFile(source, "resolution {} is not usable", resolution);

  const std::string_view data = bytes.substr(pos);
  if (size > 0) {
    std::size_t scan = 0;
    const std::size_t nodes = scanNodes(data, scan, 0, source);
    if (nodes != size) failFile(source, "header says {} nodes, the data holds {}", size, nodes);
  }

  octomap::OcTree tree(resolution);
  if (size > 0) {
    std::istringstream in{std::string(data)};
    tree.readBinaryData(in);
    if (!in) failFile(source, "liboctomap could not read the tree data");
  }

  OctomapLeaves out;
  out.resolution = resolution;
  bool any = false;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::point3d c = it.getCoordinate();
    const OctomapLeaf leaf{Eigen::Vector3d(c.x(), c.y(), c.z()), it.getSize()};
    (tree.isNodeOccupied(*it) ? out.occupied : out.free).push_back(leaf);
    any = true;
  }
  if (any) {
    double x, y, z;
    tree.getMetricMin(x, y, z);
    out.metric_min = {x, y, z};
    tree.getMetricMax(x, y, z);
    out.metric_max = {x, y, z};
  }
  return out;
}

OctomapLeaves readOctomap(const std::filesystem::path& path) {
  return parseOctomap(readFileBytes(path), path);
}

void writeOctomap(const std::filesystem::path& path, double resolution,
                  const std::vector<Eigen::Vector3d>& occupied_centers,
                  const std::vector<Eigen::Vector3d>& free_centers) {
  if (!(resolution > 0)) failFile(path, "cannot write a tree with resolution {}", resolution);
  octomap::OcTree tree(resolution);
  for (const auto& c : free_centers) {
    if (!c.allFinite()) failFile(path, "refusing to write a non-finite cell centre");
    tree.updateNode(octomap::point3d(c.x(), c.y(), c.z()), false);
  }
  for (const auto& c : occupied_centers) {
    if (!c.allFinite()) failFile(path, "refusing to write a non-finite cell centre");
    tree.updateNode(octomap::point3d(c.x(), c.y(), c.z()), true);
  }
  std::ostringstream out;
  bool written = false;
  {
    // liboctomap writes " done." to the C stderr while it serialises; a command's stderr is ours.
    std::fflush(stderr);
    const int saved = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
    written = tree.writeBinary(out);
    std::fflush(stderr);
    if (saved >= 0) ::dup2(saved, STDERR_FILENO);
    if (null >= 0) ::close(null);
    if (saved >= 0) ::close(saved);
  }
  if (!written) failFile(path, "liboctomap could not serialise the tree");
  writeFileAtomically(path, out.str());
}

}  // namespace brigade::io
