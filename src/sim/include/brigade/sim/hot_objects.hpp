#pragma once
// Hot things that are not fires, which the real arena had and a naive threshold takes for fires:
// sun-heated metal near 80 deg C (a car roof, a metal sheet), sun glints on metal or glass (hot-
// looking only near the sun's mirror direction, so from a moving robot they do not keep one place
// in the world) and a vehicle's or generator's exhaust (as hot as a fire, small, moving). Only the
// thermal camera sees them: they are not geometry, not scored and not in the prior map.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "brigade/core/clock.hpp"
#include "brigade/core/params.hpp"

namespace brigade::sim {

/// Where the sun is: it sets where glints show.
struct SunSpec {
  double azimuth_deg = 135.0;   ///< clockwise from north (south-east: a February morning in Abu Dhabi)
  double elevation_deg = 45.0;  ///< above the horizon
  void visit(ParamVisitor& v) {
    v.value("azimuth_deg", azimuth_deg, "sun azimuth, clockwise from north [deg]", {.min = -360.0, .max = 360.0});
    v.value("elevation_deg", elevation_deg, "sun elevation above the horizon [deg]", {.min = 0.0, .max = 90.0});
  }
  /// Unit vector towards the sun (ENU).
  Eigen::Vector3d direction() const;
};

struct HotObjectSpec {
  std::string name;
  std::string kind = "hot_plate";  ///< hot_plate, glint or exhaust
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< centre (exhaust: one end of its path)
  Eigen::Vector3d normal{0.0, 0.0, 1.0};               ///< plates and glints: the side that looks hot
  double width_m = 1.0;    ///< plates and glints: along the horizontal face axis (up-facing: along x)
  double height_m = 1.0;   ///< plates and glints: along the other face axis
  double radius_m = 0.06;  ///< exhaust: the hot pipe end and plume, seen as a sphere
  double celsius = 80.0;   ///< plate temperature; glint: apparent peak in the mirror direction; exhaust
  double glint_half_angle_deg = 4.0;  ///< flat glint: hot-looking within this angle of the mirror direction
  /// Glint on a curved body (a car's roof, a tank): > 0 makes the face a bulge of this radius, whose
  /// glint is a spot of radius_m that moves over the face as the viewpoint moves (0: flat).
  double curvature_radius_m = 0.0;
  Eigen::Vector3d path_to = Eigen::Vector3d::Zero();  ///< exhaust: the vehicle drives back and forth to here
  double speed_m_s = 0.0;  ///< exhaust: vehicle speed along the path (0: parked, a generator)
  void visit(ParamVisitor& v) {
    v.value("name", name, "object name");
    v.choice("kind", kind, "hot_plate (sun-heated metal), glint (sun mirror on metal or glass) or exhaust (moving)",
             {"hot_plate", "glint", "exhaust"});
    v.value("position", position, "centre of the face, or the exhaust's start [m]");
    v.value("normal", normal, "direction the face looks (plates and glints)");
    v.value("width_m", width_m, "face width [m]", positive<double>());
    v.value("height_m", height_m, "face height [m]", positive<double>());
    v.value("radius_m", radius_m, "exhaust radius [m]", positive<double>());
    v.value("celsius", celsius, "temperature, or a glint's apparent peak [deg C]", {.min = -40.0, .max = 1000.0});
    v.value("glint_half_angle_deg", glint_half_angle_deg, "glint cone half angle [deg]", {.min = 0.1, .max = 30.0});
    v.value("curvature_radius_m", curvature_radius_m, "glint: radius of the curved face (0: flat)", {.min = 0.0, .max = 100.0});
    v.value("path_to", path_to, "exhaust: other end of the vehicle's path [m]");
    v.value("speed_m_s", speed_m_s, "exhaust: vehicle speed [m/s]", {.min = 0.0, .max = 10.0});
    v.check(normal.norm() > 1e-6, "normal", "must not be zero");
  }
};

/// A hot object as one camera sees it at one instant: a rectangle or a sphere of one reading.
struct HotSpot {
  enum class Shape { Rectangle, Sphere };
  Shape shape = Shape::Rectangle;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< rectangles: unit
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
  double half_u = 0.5, half_v = 0.5;  ///< rectangles
  double radius = 0.06;               ///< spheres
  double celsius = 80.0;
};

/// A hot object at run time, with its face frame.
class HotObject {
 public:
  HotObject(const HotObjectSpec& spec, double ambient_celsius);
  const HotObjectSpec& spec() const { return spec_; }
  /// Where the exhaust is at `t` (back and forth along its path); the centre for the others.
  Eigen::Vector3d positionAt(Time t) const;
  /// How it looks at `t` from a camera at `camera`, or nothing (a glint seen off its mirror
  /// direction, a face seen from behind). A flat glint's reading falls from its peak at the mirror
  /// direction to the ambient at the cone's edge; a curved one is a spot where the face's normal
  /// halves the angle between the sun and the camera, gone when that point leaves the face.
  std::optional<HotSpot> seenFrom(const Eigen::Vector3d& camera, Time t, const SunSpec& sun) const;

 private:
  HotObjectSpec spec_;
  double ambient_celsius_;
  Eigen::Vector3d normal_, u_, v_;
};

}  // namespace brigade::sim
