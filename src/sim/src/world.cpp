#include "brigade/sim/world.hpp"

#include <algorithm>

#include "brigade/core/error.hpp"
#include "brigade/map/voxel_grid.hpp"

namespace brigade::sim {

void TriangleMesh::addQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                           const Eigen::Vector3f& c, const Eigen::Vector3f& d,
                           std::uint32_t surface) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), {a, b, c, d});
  triangles.push_back({base, base + 1, base + 2});
  triangles.push_back({base, base + 2, base + 3});
  triangle_surface.insert(triangle_surface.end(), {surface, surface});
}

void TriangleMesh::addBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, std::uint32_t surface) {
  const auto v = [&](int x, int y, int z) {
    return Eigen::Vector3f(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z());
  };
  addQuad(v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0), surface);  // bottom (-z)
  addQuad(v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1), surface);  // top (+z)
  addQuad(v(0, 0, 0), v(1, 0, 0), v(1, 0, 1), v(0, 0, 1), surface);  // -y
  addQuad(v(0, 1, 0), v(0, 1, 1), v(1, 1, 1), v(1, 1, 0), surface);  // +y
  addQuad(v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0), surface);  // -x
  addQuad(v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1), surface);  // +x
}

std::uint32_t World::addMaterial(Material m) {
  materials.push_back(std::move(m));
  return static_cast<std::uint32_t>(materials.size() - 1);
}

std::uint32_t World::addSurface(Surface s) {
  if (s.material >= materials.size()) throw Error("surface '" + s.name + "' names a material that does not exist");
  surfaces.push_back(std::move(s));
  return static_cast<std::uint32_t>(surfaces.size() - 1);
}

void World::addSolidBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint32_t surface) {
  mesh.addBox(lo.cast<float>(), hi.cast<float>(), surface);
  solids.push_back({lo, hi, surface});
}

bool World::insideSolid(const Eigen::Vector3d& p, double margin) const {
  return std::any_of(solids.begin(), solids.end(), [&](const SolidBox& b) { return b.contains(p, margin); });
}

namespace {

// Greedy meshing: for each of the 6 face directions and each slice along that axis, mark the
// cells whose face in that direction is exposed, then cover the marks with maximal rectangles.
void greedyMesh(const map::VoxelGrid& grid, TriangleMesh& mesh, std::uint32_t surface) {
  const auto& g = grid.geometry();
  const Eigen::Vector3i n = g.size;
  auto solid = [&](Eigen::Vector3i c) { return g.contains(c) && grid.occupied(c); };
  const float res = static_cast<float>(g.resolution);
  const Eigen::Vector3f origin = g.origin.cast<float>();
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int sign : {-1, 1}) {
      std::vector<char> mask(static_cast<std::size_t>(n[u]) * n[v]);
      for (int s = 0; s < n[axis]; ++s) {
        for (int b = 0; b < n[v]; ++b)
          for (int a = 0; a < n[u]; ++a) {
            Eigen::Vector3i c;
            c[axis] = s;
            c[u] = a;
            c[v] = b;
            Eigen::Vector3i nb = c;
            nb[axis] += sign;
            mask[static_cast<std::size_t>(b) * n[u] + a] = solid(c) && !solid(nb);
          }
        for (int b = 0; b < n[v]; ++b) {
          for (int a = 0; a < n[u];) {
            if (!mask[static_cast<std::size_t>(b) * n[u] + a]) {
              ++a;
              continue;
            }
            int w = 1;
            while (a + w < n[u] && mask[static_cast<std::size_t>(b) * n[u] + a + w]) ++w;
            int h = 1;
            for (; b + h < n[v]; ++h) {
              bool full = true;
              for (int k = 0; k < w && full; ++k) full = mask[static_cast<std::size_t>(b + h) * n[u] + a + k];
              if (!full) break;
            }
            for (int j = 0; j < h; ++j)
              for (int k = 0; k < w; ++k) mask[static_cast<std::size_t>(b + j) * n[u] + a + k] = 0;
            const float plane = origin[axis] + res * static_cast<float>(sign > 0 ? s + 1 : s);
            auto corner = [&](int da, int db) {
              Eigen::Vector3f p;
              p[axis] = plane;
              p[u] = origin[u] + res * static_cast<float>(a + da);
              p[v] = origin[v] + res * static_cast<float>(b + db);
              return p;
            };
            // Counter-clockwise seen from the side the face looks at.
            if (sign > 0) mesh.addQuad(corner(0, 0), corner(w, 0), corner(w, h), corner(0, h), surface);
            else mesh.addQuad(corner(0, 0), corner(0, h), corner(w, h), corner(w, 0), surface);
            a += w;
          }
        }
      }
    }
  }
}

// Merges occupied cells into boxes (runs along x, then equal runs stacked along y), so that
// inside-geometry checks test thousands of boxes, not a hundred thousand cells.
void mergeSolids(const map::VoxelGrid& grid, World& world, std::uint32_t surface) {
  const auto& g = grid.geometry();
  std::vector<char> used(g.cellCount(), 0);
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        if (!grid.occupied(c) || used[g.indexOf(c)]) continue;
        int w = 1;
        while (x + w < g.size.x() && grid.occupied({x + w, y, z}) && !used[g.indexOf({x + w, y, z})]) ++w;
        int h = 1;
        for (; y + h < g.size.y(); ++h) {
          bool full = true;
          for (int k = 0; k < w && full; ++k) full = grid.occupied({x + k, y + h, z}) && !used[g.indexOf({x + k, y + h, z})];
          if (!full) break;
        }
        for (int j = 0; j < h; ++j)
          for (int k = 0; k < w; ++k) used[g.indexOf({x + k, y + j, z})] = 1;
        const Eigen::Vector3d lo = g.origin + Eigen::Vector3d(x, y, z) * g.resolution;
        const Eigen::Vector3d hi = lo + Eigen::Vector3d(w, h, 1) * g.resolution;
        world.solids.push_back({lo, hi, surface});
      }
}

}  // namespace

World worldFromOctomap(const io::OctomapLeaves& leaves, double celsius) {
  if (leaves.occupied.empty()) throw Error("the OctoMap has no occupied cells: nothing to build a world from");
  const auto grid = map::voxelGridFromOctomap(leaves);
  World w;
  const auto concrete = w.addMaterial({"concrete", celsius, 0.95});
  const auto surface = w.addSurface({"octomap", concrete, true});
  greedyMesh(grid, w.mesh, surface);
  mergeSolids(grid, w, surface);
  w.bounds_min = grid.geometry().origin;
  w.bounds_max = grid.geometry().maxCorner();
  w.ground_z = w.bounds_min.z();
  return w;
}

}  // namespace brigade::sim
