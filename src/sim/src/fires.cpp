#include "brigade/sim/fires.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/sim/world.hpp"

namespace brigade::sim {

msgs::FireKind fireKindFromName(const std::string& name) {
  if (name == "facade") return msgs::FireKind::Facade;
  if (name == "indoor") return msgs::FireKind::Indoor;
  if (name == "outdoor") return msgs::FireKind::Outdoor;
  throw Error("unknown fire kind '" + name + "' (facade, indoor or outdoor)");
}

std::string fireKindName(msgs::FireKind kind) {
  switch (kind) {
    case msgs::FireKind::Facade: return "facade";
    case msgs::FireKind::Indoor: return "indoor";
    case msgs::FireKind::Outdoor: return "outdoor";
    case msgs::FireKind::Unknown: break;
  }
  return "unknown";
}

Fire makeFire(const FireSpec& spec, const FireTargetParams& targets) {
  Fire f;
  f.kind = fireKindFromName(spec.kind);
  f.floor = spec.floor;
  f.name = spec.name.empty() ? fmt::format("{}_{}", spec.kind, spec.floor) : spec.name;
  f.position = spec.position;
  f.normal = spec.normal.normalized();
  // Face frame: u horizontal along the face, v = n x u (up on a wall, north-ish on the ground).
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  f.u_axis = std::abs(f.normal.dot(up)) > 0.9 ? Eigen::Vector3d::UnitX() : up.cross(f.normal).normalized();
  f.u_axis = (f.u_axis - f.u_axis.dot(f.normal) * f.normal).normalized();
  f.v_axis = f.normal.cross(f.u_axis);
  f.half_size_m = f.isDisc() ? targets.outdoor_disc_m / 2 : spec.plate_m / 2;
  f.celsius = spec.celsius;
  f.flame = spec.flame;
  f.flame_celsius = spec.flame_celsius;
  f.flame_height_m = spec.flame_height_m;
  f.opening_half_m = std::min(targets.water_opening_m / 2, f.half_size_m);
  return f;
}

std::vector<FireSpec> drawFires(const std::vector<FireSpec>& sites, int outdoor_count, const RandomStream& stream) {
  std::vector<FireSpec> fires;
  auto pick = [&](const std::string& kind, int floor, std::vector<std::size_t> exclude) -> std::size_t {
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < sites.size(); ++i)
      if (sites[i].kind == kind && sites[i].floor == floor && std::find(exclude.begin(), exclude.end(), i) == exclude.end())
        candidates.push_back(i);
    if (candidates.empty()) throw Error(fmt::format("no candidate site left for a {} fire on floor {}", kind, floor));
    auto rng = stream.child(kind).at(static_cast<std::uint64_t>(floor) * 16 + exclude.size());
    return candidates[rng.below(candidates.size())];
  };
  for (const char* kind : {"facade", "indoor"})
    for (int floor = 0; floor < 3; ++floor) {
      FireSpec f = sites[pick(kind, floor, {})];
      f.name = fmt::format("{}_{}", kind, floor);
      fires.push_back(f);
    }
  std::vector<std::size_t> used;
  for (int k = 0; k < outdoor_count; ++k) {
    const std::size_t i = pick("outdoor", 0, used);
    used.push_back(i);
    FireSpec f = sites[i];
    f.name = fmt::format("outdoor_{}", k);
    fires.push_back(f);
  }
  return fires;
}

double coveredFraction(const Fire& fire, const std::vector<GroundCover>& covers) {
  if (covers.empty()) return 0.0;
  constexpr int kSteps = 101;
  int inside = 0, covered = 0;
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps; ++j) {
      const Eigen::Vector2d uv(fire.half_size_m * (2.0 * i / (kSteps - 1) - 1), fire.half_size_m * (2.0 * j / (kSteps - 1) - 1));
      if (uv.squaredNorm() > fire.half_size_m * fire.half_size_m) continue;
      ++inside;
      const Eigen::Vector3d p = fire.position + uv.x() * fire.u_axis + uv.y() * fire.v_axis;
      for (const auto& c : covers)
        if (c.contains(p.head<2>())) {
          ++covered;
          break;
        }
    }
  return inside ? static_cast<double>(covered) / inside : 0.0;
}

std::string fireProblem(const World& world, const Fire& fire) {
  const auto solidAt = [&](const Eigen::Vector3d& p) -> const SolidBox* {
    for (const auto& s : world.solids)
      if (s.contains(p)) return &s;
    return nullptr;
  };
  const Eigen::Vector3d front = fire.position + 0.03 * fire.normal;
  if (const SolidBox* s = solidAt(front))
    return fmt::format("fire '{}' lies inside '{}': its hot face must be on the outside of a surface", fire.name,
                       world.surfaces[s->surface].name);
  if (fire.isDisc()) {
    if (fire.normal.z() < 0.9) return fmt::format("outdoor fire '{}' must face up (normal [0, 0, 1])", fire.name);
  } else if (std::abs(fire.normal.z()) > 0.3) {
    return fmt::format("{} fire '{}' is a plate on a wall: its normal must be horizontal", fireKindName(fire.kind), fire.name);
  }
  if (!solidAt(fire.position - 0.05 * fire.normal))
    return fmt::format("fire '{}' is not on a surface: nothing solid within 5 cm behind its face", fire.name);
  return {};
}

}  // namespace brigade::sim
