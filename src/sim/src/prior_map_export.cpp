#include "brigade/sim/prior_map_export.hpp"

#include <cmath>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/core/geodesy.hpp"
#include "brigade/core/params.hpp"
#include "brigade/io/octomap_io.hpp"

namespace brigade::sim {

map::VoxelGrid priorMapGrid(const World& world, double resolution) {
  if (!(resolution > 0)) throw Error(fmt::format("map truth: resolution {} must be positive", resolution));
  if ((world.bounds_max.array() <= world.bounds_min.array()).any()) throw Error("map truth: the world has no extent");
  const auto geometry = map::GridGeometry::covering(world.bounds_min, world.bounds_max, resolution);
  map::VoxelGrid grid(geometry, map::CellState::Free);
  // Inside mapped solids: unknown (a LIDAR never sees into a wall).
  for (const auto& solid : world.solids) {
    if (!world.surfaces[solid.surface].in_prior_map) continue;
    const Eigen::Vector3i lo = geometry.cellOf(solid.min).cwiseMax(Eigen::Vector3i::Zero());
    const Eigen::Vector3i hi = geometry.cellOf(solid.max).cwiseMin(geometry.size - Eigen::Vector3i::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x)
          if (solid.contains(geometry.centerOf({x, y, z}))) grid.set({x, y, z}, map::CellState::Unknown);
  }
  // Surfaces: samples a quarter cell apart over each triangle. A face on a cell boundary (the
  // arena's geometry sits on multiples of 0.2 m) fills the cells on both sides, as a mapping
  // flight's noisy points would: one side only would move every surface half a cell into its
  // solid, and the LIDAR weight (distances to cell centres) would carry that as a bias.
  const double step = resolution / 4;
  const double nudge = resolution * 1e-3;
  const auto& mesh = world.mesh;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (!world.surfaces[mesh.triangle_surface[t]].in_prior_map) continue;
    const Eigen::Vector3d a = mesh.vertices[mesh.triangles[t][0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[mesh.triangles[t][1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[mesh.triangles[t][2]].cast<double>();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() < 1e-12) continue;  // degenerate
    const Eigen::Vector3d normal = cross.normalized() * nudge;
    const double longest = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / step)));
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n);
        for (const Eigen::Vector3d& q : {Eigen::Vector3d(p - normal), Eigen::Vector3d(p + normal)}) {
          const Eigen::Vector3i cell = geometry.cellOf(q);
          if (geometry.contains(cell)) grid.set(cell, map::CellState::Occupied);
        }
      }
    }
  }
  return grid;
}

map::PriorMapCalibration truthCalibration(const Scenario& scenario) {
  map::PriorMapCalibration c;
  c.source = "truth";
  const auto& robots = scenario.spec.robots;
  if (robots.empty()) throw Error(fmt::format("{}: map truth needs a robot (its sensors give the calibration)", scenario.file.string()));
  const RobotSpec* pick = &robots.front();
  for (const auto& r : robots) {
    if (r.loaded.kind == "uav") {
      pick = &r;
      break;
    }
  }
  const auto& prof = pick->loaded;
  c.gps_sigma_m = prof.gps.noise_m > 0 ? prof.gps.noise_m : 0.01;
  // The compass reads true yaw + bias + distortion + noise; map yaw = compass + offset.
  c.compass_offset_rad = -prof.imu.yaw_bias_rad;
  // a sin(kx) cos(ky) has an RMS of a / 2 over the plane.
  c.compass_sigma_rad = std::max(1e-3, std::hypot(prof.imu.yaw_distortion_rad / 2, prof.imu.yaw_noise_rad));
  // The GPS frame: ENU around the team file's datum; the simulator's GPS is ENU around the
  // scenario's geo origin (the map origin), so the map origin sits at enu(geo origin).
  auto team = scenario.file;
  team.replace_extension(".team.yaml");
  const auto& g = scenario.spec.geo_origin;
  if (std::filesystem::exists(team)) {
    const YAML::Node root = parseYamlFile(team);
    if (const auto d = root["datum"]; d && d.IsSequence() && d.size() == 3) {
      const LocalTangentPlane plane(GeoPoint{d[0].as<double>(), d[1].as<double>(), d[2].as<double>()});
      const Eigen::Vector3d origin_enu = plane.toEnu(GeoPoint{g[0], g[1], g[2]});
      c.gps_to_map_xy = Eigen::Vector2d::Zero() - origin_enu.head<2>();  // no -0 in the file
    } else {
      failFile(team, "datum: expected [latitude, longitude, altitude]");
    }
  }
  return c;
}

PriorMapExportReport exportPriorMapTruth(const Scenario& scenario, const std::filesystem::path& dir,
                                         double resolution) {
  const auto grid = priorMapGrid(scenario.world, resolution);
  PriorMapExportReport report;
  report.calibration = truthCalibration(scenario);
  std::vector<Eigen::Vector3d> occupied, free;
  const auto& geometry = grid.geometry();
  for (std::size_t i = 0; i < geometry.cellCount(); ++i) {
    const auto s = grid.cells()[i];
    if (s == map::CellState::Occupied) occupied.push_back(geometry.centerOf(geometry.cellAt(i)));
    if (s == map::CellState::Free) free.push_back(geometry.centerOf(geometry.cellAt(i)));
  }
  report.occupied_cells = occupied.size();
  report.free_cells = free.size();
  std::filesystem::create_directories(dir);
  io::writeOctomap(dir / "map.bt", resolution, occupied, free);
  map::savePriorMapCalibration(dir / "calibration.yaml", report.calibration);
  return report;
}

}  // namespace brigade::sim
