#include "brigade/sim/arena.hpp"

#include <algorithm>
#include <map>

#include "brigade/core/error.hpp"

namespace brigade::sim {

ArenaSpec loadArenaSpec(const std::filesystem::path& file) { return loadParams<ArenaSpec>(file); }

namespace {

void checkInside(const ArenaSpec& spec, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                 const std::string& what, const std::filesystem::path& source) {
  if ((lo.array() < spec.bounds_min.array() - 1e-9).any() || (hi.array() > spec.bounds_max.array() + 1e-9).any()) {
    failFile(source, "{} reaches outside the arena bounds [{}, {}, {}] .. [{}, {}, {}]", what, spec.bounds_min.x(),
             spec.bounds_min.y(), spec.bounds_min.z(), spec.bounds_max.x(), spec.bounds_max.y(), spec.bounds_max.z());
  }
}

}  // namespace

World buildWorld(const ArenaSpec& spec, const std::filesystem::path& source) {
  World w;
  std::map<std::string, std::uint32_t> materials;
  for (const auto& m : spec.materials) {
    if (materials.count(m.name)) failFile(source, "material '{}' is defined twice", m.name);
    materials[m.name] = w.addMaterial({m.name, m.celsius, m.emissivity});
  }
  auto material = [&](const std::string& name, const std::string& user) {
    const auto it = materials.find(name);
    if (it == materials.end()) failFile(source, "{}: unknown material '{}'", user, name);
    return it->second;
  };
  w.bounds_min = spec.bounds_min;
  w.bounds_max = spec.bounds_max;
  w.ground_z = spec.ground_z;
  w.ambient_celsius = spec.ambient_celsius;
  w.sky_celsius = spec.sky_celsius;
  // The ground: a thin slab over the whole arena floor.
  const auto ground = w.addSurface({"ground", material(spec.ground_material, "ground"), true});
  w.addSolidBox({spec.bounds_min.x(), spec.bounds_min.y(), spec.ground_z - 0.1},
                {spec.bounds_max.x(), spec.bounds_max.y(), spec.ground_z}, ground);

  for (const auto& b : spec.boxes) {
    const std::string what = "box '" + b.name + "'";
    checkInside(spec, b.min, b.max, what, source);
    w.addSolidBox(b.min, b.max, w.addSurface({b.name, material(b.material, what), b.in_prior_map}));
  }

  for (const auto& wall : spec.walls) {
    const std::string what = "wall '" + wall.name + "'";
    const int along = wall.from[1] == wall.to[1] ? 0 : 1;  // axis the wall runs along
    const int across = 1 - along;
    const double start = std::min(wall.from[along], wall.to[along]);
    const double length = std::abs(wall.to[along] - wall.from[along]);
    const bool reversed = wall.to[along] < wall.from[along];
    const double centre = wall.from[across];
    const auto surface = w.addSurface({wall.name, material(wall.material, what), true});
    // Openings as intervals along [0, length] measured from `from`, converted to [start, start+length].
    struct Hole { double s0, s1, z0, z1; };
    std::vector<Hole> holes;
    for (const auto& o : wall.openings) {
      if (o.at + o.width > length + 1e-9) failFile(source, "{}: opening '{}' ends {} m along a {} m wall", what, o.name, o.at + o.width, length);
      if (o.bottom < wall.bottom - 1e-9 || o.top > wall.top + 1e-9) failFile(source, "{}: opening '{}' reaches above or below the wall", what, o.name);
      const double a = reversed ? length - o.at - o.width : o.at;
      holes.push_back({start + a, start + a + o.width, o.bottom, o.top});
    }
    // The wall runs half a thickness past both ends of its centre line, so corners close.
    std::vector<double> cuts{start - wall.thickness / 2, start + length + wall.thickness / 2};
    for (const auto& h : holes) cuts.insert(cuts.end(), {h.s0, h.s1});
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double s0 = cuts[i], s1 = cuts[i + 1];
      // Heights of this segment not taken by an opening.
      std::vector<std::pair<double, double>> spans{{wall.bottom, wall.top}};
      for (const auto& h : holes) {
        if (h.s0 > s0 + 1e-9 || h.s1 < s1 - 1e-9) continue;  // the hole does not cover the segment
        std::vector<std::pair<double, double>> next;
        for (const auto& [z0, z1] : spans) {
          if (h.z1 <= z0 || h.z0 >= z1) {
            next.emplace_back(z0, z1);
            continue;
          }
          if (h.z0 > z0) next.emplace_back(z0, h.z0);
          if (h.z1 < z1) next.emplace_back(h.z1, z1);
        }
        spans = std::move(next);
      }
      for (const auto& [z0, z1] : spans) {
        Eigen::Vector3d lo, hi;
        lo[along] = s0;
        hi[along] = s1;
        lo[across] = centre - wall.thickness / 2;
        hi[across] = centre + wall.thickness / 2;
        lo.z() = z0;
        hi.z() = z1;
        checkInside(spec, lo, hi, what, source);
        w.addSolidBox(lo, hi, surface);
      }
    }
  }
  return w;
}

}  // namespace brigade::sim
