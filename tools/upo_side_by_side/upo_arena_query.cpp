// Side-by-side harness (built by build_and_run, not by CMake): UPO's planners on the arena .bt
// and the query, loaded the way its ROS node and Grid3d do it, without ROS or PCL.
#include <octomap/octomap.h>
#include <octomap/OcTree.h>
#include <nanoflann.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>
#include "Planners/AStar.hpp"
#include "Planners/LazyThetaStar.hpp"
#include "Planners/LazyThetaStarM1.hpp"
#include "Planners/LazyThetaStarM1Mod.hpp"
#include "utils/heuristic.hpp"

struct Cloud {
  std::vector<std::array<float,3>> pts;
  size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(size_t i, size_t d) const { return pts[i][d]; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3>;

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: upo_arena_query MAP.bt astar|lazythetastar|costlazythetastar [COST_WEIGHT [LOS_M [REPS]]]\n");
    return 2;
  }
  const std::string path = argv[1];
  const std::string algo = argv[2];
  const double cw = argc > 3 ? atof(argv[3]) : 0.0;
  const double los = argc > 4 ? atof(argv[4]) : 1000.0;
  const int reps = argc > 5 ? atoi(argv[5]) : 5;
  const double res = 0.2;
  auto* tree = new octomap::OcTree(0.1);
  if (!tree->readBinary(path)) {
    fprintf(stderr, "%s: not a binary OctoMap\n", path.c_str());
    return 2;
  }
  double minX, minY, minZ, maxX, maxY, maxZ;
  tree->getMetricMin(minX, minY, minZ);
  tree->getMetricMax(maxX, maxY, maxZ);
  fprintf(stderr, "min %.2f %.2f %.2f max %.2f %.2f %.2f res %.2f\n", minX, minY, minZ, maxX, maxY, maxZ, tree->getResolution());
  Cloud cloud;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it)
    if (tree->isNodeOccupied(*it)) cloud.pts.push_back({float(it.getX() - minX), float(it.getY() - minY), float(it.getZ() - minZ)});
  fprintf(stderr, "%zu occupied leaves\n", cloud.pts.size());
  std::unique_ptr<Planners::AlgorithmBase> a;
  if (algo == "astar") a = std::make_unique<Planners::AStar>(true);
  else if (algo == "lazythetastar") a = std::make_unique<Planners::LazyThetaStar>(true);
  else if (algo == "costlazythetastar") a = std::make_unique<Planners::LazyThetaStarM1>(true);
  else a = std::make_unique<Planners::LazyThetaStarM1Mod>(true);
  Planners::utils::Vec3i ws{int(std::floor(60 / res)), int(std::floor(60 / res)), int(std::floor(20 / res))};
  a->setWorldSize(ws, res);
  a->setHeuristic(Planners::Heuristic::euclidean);
  a->setInflationConfig(true, 1);  // inflation_size = resolution, as the launch file
  for (auto& p : cloud.pts)
    a->addCollision({int(std::round(p[0] / res)), int(std::round(p[1] / res)), int(std::round(p[2] / res))});
  if (cw > 0) {
    // Grid3d: its own grid spans the octomap box; cost 100 exp(-2 |d2 - 0.4|) with d2 the squared distance.
    Tree kd(3, cloud, {10});
    const int gx = int((maxX - minX) / res), gy = int((maxY - minY) / res), gz = int((maxZ - minZ) / res);
    for (int i = 0; i < ws.x; ++i)
      for (int j = 0; j < ws.y; ++j)
        for (int k = 0; k < ws.z; ++k) {
          float cost = 0;
          if (i < gx && j < gy && k < gz) {
            float q[3] = {float(i * res), float(j * res), float(k * res)};
            unsigned int idx; float d2;
            kd.knnSearch(q, 1, &idx, &d2);
            cost = float(100 * std::exp(-2.0 * std::fabs(d2 - 0.4)));
          }
          a->configureCellCost({i, j, k}, cost);
        }
  }
  a->setMaxLineOfSight(los);
  a->setCostFactor(cw);
  auto disc = [&](double x, double y, double z) {
    return Planners::utils::Vec3i{int(std::round((x - minX) / res)), int(std::round((y - minY) / res)), int(std::round((z - minZ) / res))};
  };
  const auto s = disc(-20, -10, 3), g = disc(25, 15, 12);
  for (int r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    auto d = a->findPath(s, g);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    printf("{\"algorithm\": \"%s\", \"cost_weight\": %.2f, \"los_m\": %.1f, \"solved\": %s, \"ms\": %.1f, \"expanded\": %zu, \"length_m\": %.4f, \"los_checks\": %u, \"time_spent_ms\": %.1f}\n",
           algo.c_str(), cw, los, std::get<bool>(d["solved"]) ? "true" : "false", ms, std::get<size_t>(d["explored_nodes"]),
           std::get<double>(d["path_length"]), std::get<unsigned int>(d["line_of_sight_checks"]), std::get<double>(d["time_spent"]) / 1000.0);
    fflush(stdout);
  }
}
