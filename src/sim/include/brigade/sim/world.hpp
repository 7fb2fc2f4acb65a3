#pragma once
// The simulated world's geometry: one triangle mesh, each triangle tagged with the surface it
// belongs to, and each surface with a material (what the thermal camera sees). Only `sim`,
// scoring and evaluation may use this: it is ground truth.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/io/octomap_io.hpp"

namespace brigade::sim {

/// Thermal appearance of a surface class.
struct Material {
  std::string name;
  double celsius = 30.0;     ///< surface temperature
  double emissivity = 0.95;  ///< scales what a radiometric camera reads
};

/// A named piece of the world (a wall, a slab, a scaffold, a clutter box).
struct Surface {
  std::string name;
  std::uint32_t material = 0;  ///< index into World::materials
  bool in_prior_map = true;    ///< false for per-trial clutter the prior map does not have
};

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Matrix<std::uint32_t, 3, 1>> triangles;
  std::vector<std::uint32_t> triangle_surface;  ///< per triangle

  std::size_t size() const { return triangles.size(); }
  /// Two triangles per rectangle; corners in counter-clockwise order seen from the outside.
  void addQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
               const Eigen::Vector3f& d, std::uint32_t surface);
  /// The six faces of an axis-aligned box, facing out.
  void addBox(const Eigen::Vector3f& min, const Eigen::Vector3f& max, std::uint32_t surface);
};

/// An axis-aligned solid, kept besides the mesh for inside-geometry checks (spawn points, fires,
/// collisions) that a mesh alone answers slowly.
struct SolidBox {
  Eigen::Vector3d min, max;
  std::uint32_t surface = 0;
  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const {
    return (p.array() > min.array() - margin).all() && (p.array() < max.array() + margin).all();
  }
};

struct World {
  std::vector<Material> materials;
  std::vector<Surface> surfaces;
  TriangleMesh mesh;
  std::vector<SolidBox> solids;
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();
  double ground_z = 0.0;
  double ambient_celsius = 35.0;  ///< air temperature: what low-emissivity surfaces reflect
  double sky_celsius = -10.0;     ///< what a thermal camera reads for clear sky

  std::uint32_t addMaterial(Material m);
  std::uint32_t addSurface(Surface s);
  /// Adds a box to the mesh and to the solids.
  void addSolidBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max, std::uint32_t surface);
  /// True when `p` is inside a solid, grown by `margin` metres.
  bool insideSolid(const Eigen::Vector3d& p, double margin = 0.0) const;
};

/// A world from an OctoMap: occupied cells become geometry through greedy meshing of their
/// exposed faces (thousands of large quads instead of millions of voxel triangles), one surface
/// ("octomap", material "concrete" at `celsius`). Cells also become solids, merged into boxes.
World worldFromOctomap(const io::OctomapLeaves& leaves, double celsius = 30.0);

}  // namespace brigade::sim
