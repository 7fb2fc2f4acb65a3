#pragma once
// The fires of a trial: heated plates on walls (facade and indoor fires, facades also with a gas
// flame) and hot discs on the ground (outdoor fires). A scenario fixes them or draws one site per
// kind and floor from the arena's candidate sites, under the seed. Ground truth: sim only.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"
#include "brigade/msgs/mission.hpp"

namespace brigade::sim {

struct World;

/// A fire as a file describes it (a scenario's fixed fires, or an arena's candidate site).
struct FireSpec {
  std::string name;
  std::string kind = "facade";  ///< facade, indoor or outdoor
  int floor = 0;                ///< 0 ground, 1 first, 2 second floor (outdoor fires: 0)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< centre of the hot face [m]
  Eigen::Vector3d normal{0.0, -1.0, 0.0};              ///< out of the wall (outdoor fires: up)
  double plate_m = 0.6;        ///< side of the square plate (outdoor fires use fire_targets.outdoor_disc_m)
  double celsius = 110.0;      ///< the paper: plates "reached temperatures up to 110"
  bool flame = false;          ///< a gas flame over the plate (the facade fires had one)
  double flame_celsius = 450.0;
  double flame_height_m = 0.5;
  void visit(ParamVisitor& v) {
    v.value("name", name, "fire name (default: <kind>_<floor>)");
    v.choice("kind", kind, "fire kind", {"facade", "indoor", "outdoor"});
    v.value("floor", floor, "floor: 0 ground, 1 first, 2 second", {.min = 0, .max = 2});
    v.value("position", position, "centre of the hot face [m]");
    v.value("normal", normal, "direction the hot face looks (out of the wall; up for outdoor fires)");
    v.value("plate_m", plate_m, "side of the square plate [m]", {.min = 0.05, .max = 3.0});
    v.value("celsius", celsius, "plate temperature [deg C]", {.min = -40.0, .max = 1000.0});
    v.value("flame", flame, "a gas flame burns over the plate");
    v.value("flame_celsius", flame_celsius, "flame temperature [deg C]", {.min = 0.0, .max = 2000.0});
    v.value("flame_height_m", flame_height_m, "flame height [m]", {.min = 0.0, .max = 3.0});
    v.check(normal.norm() > 1e-6, "normal", "must not be zero");
    v.check(kind != "outdoor" || floor == 0, "floor", "outdoor fires are on the ground (floor 0)");
  }
};

/// Target sizes of the rules, as scenario parameters.
struct FireTargetParams {
  double water_opening_m = 0.3;  ///< water counts when it enters this square opening at a plate's centre
  double outdoor_disc_m = 1.0;   ///< diameter of an outdoor fire
  double blanket_m = 1.5;        ///< side of a fire blanket
  void visit(ParamVisitor& v) {
    v.value("water_opening_m", water_opening_m, "side of the square opening that collects water [m]", {.min = 0.01, .max = 2.0});
    v.value("outdoor_disc_m", outdoor_disc_m, "diameter of an outdoor fire [m]", {.min = 0.1, .max = 5.0});
    v.value("blanket_m", blanket_m, "side of a fire blanket [m]", {.min = 0.1, .max = 5.0});
  }
};

/// A fire at run time, with the frame of its hot face.
struct Fire {
  std::string name;
  msgs::FireKind kind = msgs::FireKind::Facade;
  int floor = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();  ///< along the face, horizontal
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();  ///< along the face, n x u (up on walls)
  double half_size_m = 0.3;                           ///< half the plate side, or the disc radius
  double celsius = 110.0;
  bool flame = false;
  double flame_celsius = 450.0;
  double flame_height_m = 0.5;
  double opening_half_m = 0.15;  ///< water fires: half side of the opening

  bool isDisc() const { return kind == msgs::FireKind::Outdoor; }
  bool takesWater() const { return kind != msgs::FireKind::Outdoor; }
  /// Face coordinates of a point on the face plane.
  Eigen::Vector2d faceCoordinates(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - position;
    return {d.dot(u_axis), d.dot(v_axis)};
  }
  bool onHotFace(const Eigen::Vector2d& uv) const {
    return isDisc() ? uv.squaredNorm() <= half_size_m * half_size_m
                    : std::abs(uv.x()) <= half_size_m && std::abs(uv.y()) <= half_size_m;
  }
  bool inOpening(const Eigen::Vector2d& uv) const {
    return takesWater() && std::abs(uv.x()) <= opening_half_m && std::abs(uv.y()) <= opening_half_m;
  }
};

/// A rectangle lying on the ground (a landed blanket), for what it covers of an outdoor fire.
struct GroundCover {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  Eigen::Vector2d half_extents{0.75, 0.75};
  bool contains(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - centre;
    const double c = std::cos(yaw), s = std::sin(yaw);
    return std::abs(c * d.x() + s * d.y()) <= half_extents.x() && std::abs(-s * d.x() + c * d.y()) <= half_extents.y();
  }
};

/// The fraction of an outdoor fire's disc under any of `covers`, on a fixed 101 x 101 lattice
/// over the disc (resolution 1 %, deterministic).
double coveredFraction(const Fire& fire, const std::vector<GroundCover>& covers);

msgs::FireKind fireKindFromName(const std::string& name);
std::string fireKindName(msgs::FireKind kind);

/// A run-time fire from its description (normalises the normal, builds the face frame).
Fire makeFire(const FireSpec& spec, const FireTargetParams& targets);

/// The rules' set of fires: one facade and one indoor fire per floor and `outdoor_count` outdoor
/// fires, each site drawn uniformly from the candidates of its kind and floor (outdoor sites
/// without repetition). Throws brigade::Error when a kind/floor has no candidate.
std::vector<FireSpec> drawFires(const std::vector<FireSpec>& sites, int outdoor_count, const RandomStream& stream);

/// Why a fire cannot be where it is, or empty: its face inside the geometry, not on a surface
/// (wall fires need a wall right behind the plate, outdoor fires the ground below), a wall fire
/// with a vertical normal.
std::string fireProblem(const World& world, const Fire& fire);

}  // namespace brigade::sim
