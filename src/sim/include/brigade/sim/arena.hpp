#pragma once
// The arena described in YAML (scenarios/mbzirc2020_c3/arena.yaml): materials, solid boxes and
// axis-aligned walls with rectangular openings (windows, doors). Built into a World.

#include <filesystem>
#include <string>
#include <vector>

#include "brigade/core/params.hpp"
#include "brigade/sim/fires.hpp"
#include "brigade/sim/world.hpp"

namespace brigade::sim {

struct MaterialSpec {
  std::string name = "concrete";
  double celsius = 30.0;
  double emissivity = 0.95;
  void visit(ParamVisitor& v) {
    v.value("name", name, "material name, referred to by boxes and walls");
    v.value("celsius", celsius, "surface temperature [deg C]", {.min = -40.0, .max = 1000.0});
    v.value("emissivity", emissivity, "thermal emissivity", {.min = 0.0, .max = 1.0});
  }
};

struct BoxSpec {
  std::string name;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
  std::string material = "concrete";
  bool in_prior_map = true;
  void visit(ParamVisitor& v) {
    v.value("name", name, "what the box is");
    v.value("min", min, "minimum corner [m]");
    v.value("max", max, "maximum corner [m]");
    v.value("material", material, "material name");
    v.value("in_prior_map", in_prior_map, "false for clutter a prior map would not have");
    v.check((max.array() > min.array()).all(), "max", "must exceed min on every axis");
  }
};

/// A rectangular hole in a wall: `at` metres along the wall from its `from` end, `width` wide,
/// from `bottom` to `top` (absolute heights).
struct OpeningSpec {
  std::string name;
  double at = 0.0;
  double width = 1.0;
  double bottom = 0.0;
  double top = 1.0;
  void visit(ParamVisitor& v) {
    v.value("name", name, "what the opening is (window, door)");
    v.value("at", at, "start along the wall from its 'from' end [m]", {.min = 0.0});
    v.value("width", width, "width [m]", positive<double>());
    v.value("bottom", bottom, "sill height [m]");
    v.value("top", top, "lintel height [m]");
    v.check(top > bottom, "top", "must be above bottom");
  }
};

/// A wall along x or y between two points of its centre line.
struct WallSpec {
  std::string name;
  std::vector<double> from{0.0, 0.0};
  std::vector<double> to{1.0, 0.0};
  double bottom = 0.0;
  double top = 3.0;
  double thickness = 0.2;
  std::string material = "concrete";
  std::vector<OpeningSpec> openings;
  void visit(ParamVisitor& v) {
    v.value("name", name, "what the wall is");
    v.values("from", from, "start of the centre line [x, y] (m)", {}, 2);
    v.values("to", to, "end of the centre line [x, y] (m)", {}, 2);
    v.value("bottom", bottom, "bottom height [m]");
    v.value("top", top, "top height [m]");
    v.value("thickness", thickness, "thickness [m]", positive<double>());
    v.value("material", material, "material name");
    v.list("openings", openings, "windows and doors");
    v.check(top > bottom, "top", "must be above bottom");
    v.check(from[0] == to[0] || from[1] == to[1], "to", "walls must run along x or y (from and to share x or y)");
    v.check(from != to, "to", "must differ from 'from'");
  }
};

struct ArenaSpec {
  std::string name = "arena";
  Eigen::Vector3d bounds_min{-32.0, -22.0, -0.2};
  Eigen::Vector3d bounds_max{37.0, 27.0, 22.0};
  double ground_z = 0.0;
  std::string ground_material = "concrete";
  std::vector<MaterialSpec> materials{MaterialSpec{}};
  std::vector<BoxSpec> boxes;
  std::vector<WallSpec> walls;
  double ambient_celsius = 35.0;
  double sky_celsius = -10.0;
  std::vector<FireSpec> fire_sites;  ///< where the rules allow fires; a scenario draws from these
  void visit(ParamVisitor& v) {
    v.value("name", name, "arena name");
    v.value("bounds_min", bounds_min, "minimum corner of the arena volume [m]");
    v.value("bounds_max", bounds_max, "maximum corner of the arena volume [m]");
    v.value("ground_z", ground_z, "height of the ground [m]");
    v.value("ground_material", ground_material, "material of the ground");
    v.list("materials", materials, "surface materials and their temperatures");
    v.list("boxes", boxes, "solid boxes: slabs, scaffolds, obstacles");
    v.list("walls", walls, "walls with openings");
    v.value("ambient_celsius", ambient_celsius, "air temperature [deg C]", {.min = -40.0, .max = 60.0});
    v.value("sky_celsius", sky_celsius, "thermal reading of clear sky [deg C]", {.min = -100.0, .max = 60.0});
    v.list("fire_sites", fire_sites, "candidate fire positions by kind and floor (a scenario draws from them)");
    v.check((bounds_max.array() > bounds_min.array()).all(), "bounds_max", "must exceed bounds_min on every axis");
  }
};

ArenaSpec loadArenaSpec(const std::filesystem::path& file);

/// Builds the world; throws ParamError-like FileErrors naming `source` for unknown materials,
/// openings outside their wall and geometry outside the bounds.
World buildWorld(const ArenaSpec& spec, const std::filesystem::path& source);

}  // namespace brigade::sim
