#include "brigade/perception/range_association.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "brigade/map/voxel_traversal.hpp"

namespace brigade::perception {

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 1e-9)) return std::nullopt;
  return Eigen::Vector2d(intrinsics.fx * p.x() / p.z() + intrinsics.cx, intrinsics.fy * p.y() / p.z() + intrinsics.cy);
}

Eigen::Vector3d CameraModel::ray(const Eigen::Vector2d& pixel) const {
  return {(pixel.x() - intrinsics.cx) / intrinsics.fx, (pixel.y() - intrinsics.cy) / intrinsics.fy, 1.0};
}

std::optional<LidarRange> lidarRange(const FireBlob& blob, const Segmentation& seg, const CameraModel& camera,
                                     const msgs::PointCloud& cloud, const Eigen::Isometry3d& T_camera_lidar,
                                     const RangeParams& params) {
  // Only points projecting into the blob's box (grown by the margin) are looked at closely; the
  // box test in float on the raw transform is what keeps a 16k-point cloud well under 0.1 ms.
  const int m = params.margin_px;
  const float u_lo = static_cast<float>(blob.min_px.x() - m), u_hi = static_cast<float>(blob.max_px.x() + 1 + m);
  const float v_lo = static_cast<float>(blob.min_px.y() - m), v_hi = static_cast<float>(blob.max_px.y() + 1 + m);
  const Eigen::Matrix3f R = T_camera_lidar.linear().cast<float>();
  const Eigen::Vector3f t = T_camera_lidar.translation().cast<float>();
  const auto& K = camera.intrinsics;
  const float fx = static_cast<float>(K.fx), fy = static_cast<float>(K.fy), cx = static_cast<float>(K.cx),
              cy = static_cast<float>(K.cy);
  const float zmin = static_cast<float>(params.min_range_m) * 0.5f;
  std::vector<double> ranges;
  for (const auto& p : cloud.points) {
    const Eigen::Vector3f q = R * p + t;
    if (!(q.z() > zmin)) continue;
    const float u = fx * q.x() / q.z() + cx, v = fy * q.y() / q.z() + cy;
    if (!(u >= u_lo && u < u_hi && v >= v_lo && v < v_hi)) continue;
    // On the blob itself, or within the margin of one of its pixels.
    const int iu = static_cast<int>(std::floor(u)), iv = static_cast<int>(std::floor(v));
    bool on = false;
    for (int dv = -m; dv <= m && !on; ++dv) {
      const int y = iv + dv;
      if (y < 0 || y >= seg.height) continue;
      for (int du = -m; du <= m; ++du) {
        const int x = iu + du;
        if (x >= 0 && x < seg.width && seg.labelAt(x, y) == blob.label) {
          on = true;
          break;
        }
      }
    }
    if (!on) continue;
    const double r = q.cast<double>().norm();
    if (r < params.min_range_m || r > params.max_range_m) continue;
    ranges.push_back(r);
  }
  if (static_cast<int>(ranges.size()) < params.min_points) return std::nullopt;
  std::sort(ranges.begin(), ranges.end());
  // Clusters split at gaps wider than 0.5 m plus 5 % of the range; the nearest cluster holding at
  // least a quarter of the points is the fire's surface (farther returns went past its edge or
  // through a window beside it; a lone nearer return is a stray).
  std::size_t begin = 0, end = 0;
  const std::size_t needed = std::max<std::size_t>(static_cast<std::size_t>(params.min_points), (ranges.size() + 3) / 4);
  for (std::size_t b = 0; b < ranges.size();) {
    std::size_t e = b + 1;
    while (e < ranges.size() && ranges[e] - ranges[e - 1] < 0.5 + 0.05 * ranges[e - 1]) ++e;
    if (e - b >= needed) {
      begin = b;
      end = e;
      break;
    }
    b = e;
  }
  if (end == begin) return std::nullopt;
  const std::size_t n = end - begin;
  const double* r = ranges.data() + begin;
  LidarRange out;
  out.points = static_cast<int>(n);
  out.range_m = n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
  std::vector<double> dev(n);
  for (std::size_t i = 0; i < n; ++i) dev[i] = std::abs(r[i] - out.range_m);
  std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(n / 2), dev.end());
  out.spread_m = dev[n / 2];
  return out;
}

std::optional<double> castRay(const map::VoxelGrid& grid, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                              double max_range_m) {
  const auto& g = grid.geometry();
  if (g.cellCount() == 0) return std::nullopt;
  // Clip the ray to the grid's box first, so a camera outside the map still finds it.
  double t0 = 0, t1 = max_range_m;
  const Eigen::Vector3d lo = g.origin, hi = g.maxCorner();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (origin[a] < lo[a] || origin[a] >= hi[a]) return std::nullopt;
      continue;
    }
    double ta = (lo[a] - origin[a]) / dir[a], tb = (hi[a] - origin[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return std::nullopt;
  const Eigen::Vector3d start = origin + dir * (t0 + 1e-9);
  const Eigen::Vector3i first = g.cellOf(start).cwiseMax(Eigen::Vector3i::Zero()).cwiseMin(g.size - Eigen::Vector3i::Ones());
  std::optional<double> hit;
  map::traverseVoxels(g, origin, dir, t0 + 1e-9, first, [&](const Eigen::Vector3i& c, double t) {
    if (t > t1 || !g.contains(c)) return false;
    if (grid.occupied(c)) {
      hit = t;
      return false;
    }
    return true;
  });
  return hit;
}

double faceIncidenceCosine(const map::VoxelGrid& grid, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double range_m) {
  const auto& g = grid.geometry();
  const double eps = 0.05 * g.resolution;
  const Eigen::Vector3i before = g.cellOf(origin + dir * (range_m - eps)), at = g.cellOf(origin + dir * (range_m + eps));
  const Eigen::Vector3i step = (at - before).cwiseAbs();
  if (step.sum() != 1) return 1.0;  // through an edge or a corner, or no change
  int axis = 0;
  step.maxCoeff(&axis);
  return std::abs(dir[axis]);
}

const char* toString(RangeSource s) {
  switch (s) {
    case RangeSource::Lidar: return "lidar";
    case RangeSource::Map: return "map";
    case RangeSource::Ground: return "ground";
    case RangeSource::None: return "none";
  }
  return "none";
}

Eigen::Matrix<double, 3, 2> acrossRay(const Eigen::Vector3d& ray) {
  const Eigen::Vector3d any = std::abs(ray.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  Eigen::Matrix<double, 3, 2> across;
  across.col(0) = ray.cross(any).normalized();
  across.col(1) = ray.cross(across.col(0));
  return across;
}

Eigen::Matrix3d measurementCovariance(const Eigen::Vector3d& ray, double range_m, double range_sigma_m,
                                      double angle_sigma_rad, const Viewpoint& view) {
  // An orthonormal basis with the ray first; across the ray the error is range times the angle
  // (pixel noise and attitude), along it the range source's own.
  const Eigen::Vector3d e0 = ray.normalized();
  const Eigen::Matrix<double, 3, 2> across = acrossRay(e0);
  const double cross = range_m * angle_sigma_rad;
  const Eigen::Vector3d e1 = across.col(0), e2 = across.col(1);
  Eigen::Matrix3d cov = range_sigma_m * range_sigma_m * e0 * e0.transpose() + cross * cross * (e1 * e1.transpose() + e2 * e2.transpose());
  return cov + view.position_covariance;
}

bool openGround(const map::VoxelGrid& grid, const Eigen::Vector3d& p) {
  const auto& g = grid.geometry();
  // The map's ground in the cell at or just under p, and nothing over it (no slab, roof or eave:
  // outdoors; a camera at a window is under the ceiling it looks beneath).
  bool ground = false;
  for (const double dz : {0.5 * g.resolution, 0.0, -g.resolution}) {
    const Eigen::Vector3i c = g.cellOf(p + Eigen::Vector3d(0, 0, dz));
    ground = ground || (g.contains(c) && grid.occupied(c));
  }
  if (!ground) return false;
  const Eigen::Vector3d above = p + Eigen::Vector3d(0, 0, 1.5 * g.resolution);
  return !castRay(grid, above, Eigen::Vector3d::UnitZ(), std::max(0.0, g.maxCorner().z() - above.z()));
}

FireMeasurement measureBlob(const FireBlob& blob, const Segmentation& seg, const CameraModel& camera,
                            const Viewpoint& view, const RangeInputs& inputs, const RangeParams& params) {
  FireMeasurement m;
  m.pixel = blob.centroid;
  m.peak_celsius = blob.peak_celsius;
  m.area_px = blob.area;
  const Eigen::Vector3d ray_optical = camera.ray(blob.centroid);
  const Eigen::Vector3d dir = (view.T_map_camera.linear() * ray_optical).normalized();
  const Eigen::Vector3d origin = view.T_map_camera.translation();
  m.camera_position = origin;
  // Angular noise of the centroid: the pixel noise plus a share of the blob's extent (a large,
  // flickering blob's centroid wanders), and the attitude.
  const double f = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy);
  double pixel_sigma = std::hypot(params.pixel_sigma_px, 0.1 * std::sqrt(static_cast<double>(blob.area)));
  // A blob the border cuts may go on outside: its centroid can be off by half what shows (a
  // facade fire swept past drifts 0.3 m from entry to exit, and the tracker took it for moving).
  if (seg.clipped(blob)) pixel_sigma = std::max(pixel_sigma, 0.5 * (blob.max_px - blob.min_px).cast<double>().maxCoeff());
  const double angle_sigma = std::hypot(pixel_sigma / f, view.attitude_sigma_rad);

  double range = 0, range_sigma = 0;
  // Along a ray that meets its surface at incidence i, an angle error e moves the hit r e tan(i).
  auto grazing = [&](double r) {
    if (!inputs.map) return 0.0;
    const double c = std::max(0.1, faceIncidenceCosine(*inputs.map, origin, dir, r));
    return std::sqrt(1 - c * c) / c;
  };
  double tan_incidence = 0;
  if (inputs.cloud) {
    if (auto lr = lidarRange(blob, seg, camera, *inputs.cloud, inputs.T_camera_lidar, params)) {
      // The range was measured along the points' own rays; the centroid ray's length to the same
      // surface is that depth scaled by the ray's obliquity, taken as equal here (within a blob).
      range = lr->range_m;
      range_sigma = params.lidar_sigma_m + params.lidar_sigma_per_m * range + lr->spread_m;
      m.source = RangeSource::Lidar;
      // The surface's orientation from the map, when the map has it where the LIDAR saw it.
      if (inputs.map)
        if (const auto r = castRay(*inputs.map, origin, dir, range + 1.0); r && std::abs(*r - range) < 0.5) tan_incidence = grazing(*r);
    }
  }
  if (m.source == RangeSource::None && inputs.map) {
    if (auto r = castRay(*inputs.map, origin, dir, params.max_map_ray_m)) {
      range = *r;
      tan_incidence = grazing(range);
      range_sigma = std::hypot(params.map_sigma_m + params.map_sigma_per_m * range, range * angle_sigma * tan_incidence);
      m.source = RangeSource::Map;
    }
  }
  // A hit on open ground: onto the altimeter's plane (RangeParams::ground_snap_m).
  if ((m.source == RangeSource::Lidar || m.source == RangeSource::Map) && params.ground_snap_m > 0 && view.ground_z && inputs.map &&
      dir.z() < -0.05 && origin.z() > *view.ground_z + 0.5 && std::abs((origin + range * dir).z() - *view.ground_z) < params.ground_snap_m) {
    const double on_plane = (origin.z() - *view.ground_z) / -dir.z();
    if (openGround(*inputs.map, origin + on_plane * dir)) {
      range = on_plane;
      range_sigma = params.ground_sigma_m / -dir.z();
      tan_incidence = std::sqrt(1 - dir.z() * dir.z()) / std::max(0.1, -dir.z());
      m.source = RangeSource::Ground;
    }
  }
  if (m.source == RangeSource::None && view.ground_z && dir.z() < -0.05 && origin.z() > *view.ground_z) {
    range = (origin.z() - *view.ground_z) / -dir.z();
    // A height error dh moves the hit by dh / sin(elevation) along the ray.
    range_sigma = params.ground_sigma_m / -dir.z();
    m.source = RangeSource::Ground;
    tan_incidence = std::sqrt(1 - dir.z() * dir.z()) / std::max(0.1, -dir.z());
  }
  if (m.source == RangeSource::None) {
    range = params.no_range_default_m;
    range_sigma = params.no_range_sigma_m;
  }
  m.range_m = range;
  if (m.source != RangeSource::None) {
    m.shared_sigma_m = params.shared_angle_sigma_rad * range * (1 + std::min(tan_incidence, 10.0));
    m.area_m2 = blob.area * (range / camera.intrinsics.fx) * (range / camera.intrinsics.fy);
  }
  m.position = origin + range * dir;
  m.covariance = measurementCovariance(dir, range, range_sigma, angle_sigma, view);
  return m;
}

const FireBlob* blobOfTarget(const Segmentation& seg, const CameraModel& camera, const Eigen::Isometry3d& T_map_camera,
                             const Eigen::Vector3d& target_map, double max_distance_px) {
  const auto px = camera.project(T_map_camera.inverse() * target_map);
  if (!px) return nullptr;
  return nearestBlob(seg, *px, max_distance_px);
}

std::optional<FireBlob> fireOfTarget(const Segmentation& seg, const CameraModel& camera,
                                     const Eigen::Isometry3d& T_map_camera, const Eigen::Vector3d& target_map,
                                     double radius_m, double search_radius_m, double max_distance_px) {
  const Eigen::Vector3d q = T_map_camera.inverse() * target_map;
  const auto px = camera.project(q);
  if (!px) return std::nullopt;
  const double px_per_m = 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy) / q.z();
  std::vector<const FireBlob*> members;
  for (const auto& b : seg.blobs)
    if ((b.centroid - *px).norm() <= px_per_m * radius_m) members.push_back(&b);
  if (!members.empty()) return combineBlobs(members);
  const FireBlob* b = nearestBlob(seg, *px, std::max(max_distance_px, px_per_m * search_radius_m));
  return b ? std::optional<FireBlob>(*b) : std::nullopt;
}

}  // namespace brigade::perception
