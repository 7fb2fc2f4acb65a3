#pragma once
// The Moving AI benchmark formats (Sturtevant 2012; 3D: Brewer & Sturtevant 2018):
//   2D map  (.map):   "type octile", "height H", "width W", "map", then H rows of W characters;
//                     '.', 'G' and 'S' are passable, every other character ('@', 'O', 'T', 'W') blocked.
//   2D scen (.scen):  "version 1", then "bucket map W H sx sy gx gy optimal_length" per line
//                     (x is the column, y the row; the length is 8-connected, no corner cutting).
//   3D map  (.3dmap): "voxel X Y Z", then "x y z" per blocked voxel.
//   3D scen (.3dscen): "version 1", the map name, then "sx sy sz gx gy gz optimal_cost ratio".
// Also the any-angle oracle results (Anya, semicolon CSV with start "(x,y)", target and length).

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace brigade::io {

/// A benchmark grid: blocked[(z * height + y) * width + x] (x fastest; depth 1 in 2D).
struct BenchmarkGrid {
  int width = 0, height = 0, depth = 1;
  std::vector<std::uint8_t> blocked;
  bool isBlocked(int x, int y, int z = 0) const {
    return blocked[(static_cast<std::size_t>(z) * height + y) * width + x] != 0;
  }
};

struct BenchmarkQuery {
  Eigen::Vector3i start = Eigen::Vector3i::Zero();
  Eigen::Vector3i goal = Eigen::Vector3i::Zero();
  double optimal = 0.0;  ///< the file's reference length (8- or 26-connected optimum)
};

BenchmarkGrid readMovingAiMap(const std::filesystem::path& file);
std::vector<BenchmarkQuery> readMovingAiScenarios(const std::filesystem::path& file);
BenchmarkGrid readMovingAi3dMap(const std::filesystem::path& file);
std::vector<BenchmarkQuery> readMovingAi3dScenarios(const std::filesystem::path& file);

/// Any-angle optimum per query from an Anya result CSV: start, goal (z = 0) and `length`.
std::vector<BenchmarkQuery> readAnyaResults(const std::filesystem::path& file);

}  // namespace brigade::io
