#include "brigade/sim/thermal_camera.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

#include "brigade/sim/world.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace brigade::sim {

namespace {
/// The pixel box [u0, u1] x [v0, v1], inside the image, that corners project into (camera frame x
/// forward, y left, z up): nothing when every corner is behind the camera or the box is off the
/// image, the whole image when the corners straddle the camera plane.
struct PixelBox {
  int u0, u1, v0, v1;
};
std::optional<PixelBox> projectedBounds(const std::vector<Eigen::Vector3d>& corners, const Pose3& world_to_camera,
                                        const msgs::CameraIntrinsics& k, int w, int h) {
  PixelBox b{w, -1, h, -1};
  std::size_t behind = 0;
  for (const auto& c : corners) {
    const Eigen::Vector3d q = world_to_camera * c;
    if (q.x() <= 1e-3) {
      ++behind;
      continue;
    }
    const double uf = k.fx * (-q.y() / q.x()) + k.cx;
    const double vf = k.fy * (-q.z() / q.x()) + k.cy;
    b.u0 = std::min(b.u0, static_cast<int>(std::floor(uf)));
    b.u1 = std::max(b.u1, static_cast<int>(std::floor(uf)));
    b.v0 = std::min(b.v0, static_cast<int>(std::floor(vf)));
    b.v1 = std::max(b.v1, static_cast<int>(std::floor(vf)));
  }
  if (behind == corners.size()) return std::nullopt;
  if (behind > 0) return PixelBox{0, w - 1, 0, h - 1};
  b = {std::max(b.u0, 0), std::min(b.u1, w - 1), std::max(b.v0, 0), std::min(b.v1, h - 1)};
  if (b.u0 > b.u1 || b.v0 > b.v1) return std::nullopt;
  return b;
}
}  // namespace


namespace {

/// Sample positions of the coarse background grid along one image axis, and for each pixel its
/// nearest sample and the sample at or below it.
struct SampleAxis {
  std::vector<int> at;                 ///< pixel coordinate of sample k
  std::vector<int> nearest, lower;     ///< per pixel
  SampleAxis(int size, int step) {
    for (int p = 0; p < size; p += step) at.push_back(p);
    if (at.back() != size - 1) at.push_back(size - 1);
    nearest.resize(size);
    lower.resize(size);
    std::size_t k = 0;
    for (int p = 0; p < size; ++p) {
      while (k + 1 < at.size() && at[k + 1] <= p) ++k;
      lower[p] = static_cast<int>(k);
      const bool next_closer = k + 1 < at.size() && at[k + 1] - p < p - at[k];
      nearest[p] = static_cast<int>(next_closer ? k + 1 : k);
    }
  }
};

}  // namespace

double FireAppearance::coolingAt(const Eigen::Vector2d& uv, double half_size_m) const {
  if (cooling_cells <= 0 || cooling.size() < static_cast<std::size_t>(cooling_cells) * cooling_cells) return 0.0;
  const auto cell = [&](double c) {
    return std::clamp(static_cast<int>(std::floor((c / half_size_m + 1) * 0.5 * cooling_cells)), 0, cooling_cells - 1);
  };
  return cooling[static_cast<std::size_t>(cell(uv.y())) * cooling_cells + cell(uv.x())];
}

ThermalCamera::ThermalCamera(ThermalCameraParams params, const RandomStream& stream)
    : params_(std::move(params)), stream_(stream) {
  const int w = params_.width, h = params_.height;
  const double f = (w / 2.0) / std::tan(params_.hfov_deg * kPi / 360.0);
  intrinsics_ = {f, f, w / 2.0, h / 2.0};
  rays_.resize(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      // Optical (x right, y down, z forward) to camera frame (x forward, y left, z up).
      const double xo = (u + 0.5 - intrinsics_.cx) / f, yo = (v + 0.5 - intrinsics_.cy) / f;
      rays_[static_cast<std::size_t>(v) * w + u] = Eigen::Vector3f(1.0f, static_cast<float>(-xo), static_cast<float>(-yo)).normalized();
    }
  const std::size_t pixels = rays_.size();
  const auto dead = static_cast<std::size_t>(std::llround(params_.dead_pixel_fraction * static_cast<double>(pixels)));
  auto rng = stream_.child("dead_pixels").at(0);
  for (std::size_t i = 0; i < dead; ++i) dead_pixels_.push_back(static_cast<std::uint32_t>(rng.below(pixels)));
}

Pose3 ThermalCamera::mountPose() const {
  const Eigen::Vector3d rpy = params_.roll_pitch_yaw_deg * kPi / 180.0;
  Pose3 p = Pose3::Identity();
  p.linear() = rotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
  p.translation() = params_.offset;
  return p;
}

bool ThermalCamera::project(const Eigen::Vector3d& q, int& u, int& v) const {
  if (q.x() <= 1e-6) return false;
  const double uf = intrinsics_.fx * (-q.y() / q.x()) + intrinsics_.cx;
  const double vf = intrinsics_.fy * (-q.z() / q.x()) + intrinsics_.cy;
  if (uf < 0 || vf < 0 || uf >= params_.width || vf >= params_.height) return false;
  u = static_cast<int>(uf);
  v = static_cast<int>(vf);
  return true;
}

ThermalCamera::Frame ThermalCamera::render(const ThermalScene& scene, const Pose3& camera_pose, Time stamp,
                                           std::uint64_t frame_index, const std::string& frame_id) const {
  const int w = params_.width, h = params_.height;
  const World& world = *scene.world;
  const Eigen::Matrix3f rot = camera_pose.linear().cast<float>();
  const Eigen::Vector3f origin = camera_pose.translation().cast<float>();
  const float max_range = static_cast<float>(params_.max_range_m);

  // Background: one reading per surface (emissivity mixes in the reflected ambient).
  std::vector<float> surface_celsius(world.surfaces.size());
  for (std::size_t s = 0; s < world.surfaces.size(); ++s) {
    const Material& m = world.materials[world.surfaces[s].material];
    surface_celsius[s] = static_cast<float>(m.emissivity * m.celsius + (1 - m.emissivity) * world.ambient_celsius);
  }
  const SampleAxis su(w, params_.background_step), sv(h, params_.background_step);
  const std::size_t gw = su.at.size(), gh = sv.at.size();
  thread_local std::vector<Ray> scratch_rays;
  thread_local std::vector<RayHit> scratch_hits;
  auto& rays = scratch_rays;
  auto& hits = scratch_hits;
  rays.resize(gw * gh);
  hits.resize(gw * gh);
  for (std::size_t j = 0; j < gh; ++j)
    for (std::size_t i = 0; i < gw; ++i)
      rays[j * gw + i] = Ray{origin, rot * pixelRay(su.at[i], sv.at[j]), 0.0f, max_range};
  scene.caster->cast(rays, hits);
  std::vector<float> sample_celsius(gw * gh), sample_depth(gw * gh);
  const float sky = static_cast<float>(world.sky_celsius);
  for (std::size_t k = 0; k < gw * gh; ++k) {
    sample_depth[k] = hits[k].hit() ? hits[k].t : std::numeric_limits<float>::infinity();
    sample_celsius[k] = hits[k].hit() ? surface_celsius[hits[k].surface] : sky;
  }

  Frame frame;
  auto& img = frame.image;
  img.header = {stamp, frame_id};
  img.width = w;
  img.height = h;
  img.intrinsics = intrinsics_;
  img.celsius.resize(static_cast<std::size_t>(w) * h);
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v != rows.end(); ++v) {
      const float* row = &sample_celsius[static_cast<std::size_t>(sv.nearest[v]) * gw];
      float* out = &img.celsius[static_cast<std::size_t>(v) * w];
      for (int u = 0; u < w; ++u) out[u] = row[su.nearest[u]];
    }
  });

  // Hot objects, per pixel of their projected footprint.
  frame.fire_pixels.assign(scene.fires.size(), 0);
  const Pose3 world_to_camera = camera_pose.inverse();
  const Eigen::Vector3d o = camera_pose.translation();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // Occlusion of a hot surface at `depth` along pixel (u, v)'s ray `d`: from the coarse depth of
  // the four samples around the pixel; a real ray where they disagree (an occluder's edge).
  auto visibleAt = [&](int u, int v, const Eigen::Vector3d& d, double depth) {
    const float limit = static_cast<float>(depth) - static_cast<float>(0.05 + 0.02 * depth);
    const int i0 = su.lower[u], j0 = sv.lower[v];
    const int i1 = std::min<int>(i0 + 1, static_cast<int>(gw) - 1), j1 = std::min<int>(j0 + 1, static_cast<int>(gh) - 1);
    int nearer = 0;
    for (int j : {j0, j1})
      for (int i : {i0, i1}) nearer += sample_depth[static_cast<std::size_t>(j) * gw + i] < limit;
    if (nearer == 0) return true;
    return nearer < 4 && !scene.caster->cast(Ray{origin, d.cast<float>(), 0.0f, limit}).hit();
  };
  for (std::size_t fi = 0; fi < scene.fires.size(); ++fi) {
    const Fire& fire = scene.fires[fi];
    const FireAppearance* look = fi < scene.appearance.size() ? &scene.appearance[fi] : nullptr;
    if ((fire.position - o).norm() > params_.max_range_m + 2) continue;
    if ((o - fire.position).dot(fire.normal) <= 0) continue;  // behind the face: the surface hides it
    const bool flame = fire.flame && look && look->flame_height_m > 0;
    const Eigen::Vector3d flame_base = fire.position + 0.12 * fire.normal - 0.5 * fire.half_size_m * up;
    Eigen::Vector3d flame_normal = o - flame_base;
    flame_normal.z() = 0;
    if (flame_normal.norm() < 1e-6) flame_normal = fire.normal;
    flame_normal.normalize();
    const Eigen::Vector3d flame_lateral = up.cross(flame_normal);
    const double flame_half_width = fire.half_size_m * 0.5;
    const double flame_height = flame ? look->flame_height_m : 0.0;

    // Footprint: the plate's corners, and the flame's.
    std::vector<Eigen::Vector3d> corners;
    for (double a : {-1.0, 1.0})
      for (double b : {-1.0, 1.0}) corners.push_back(fire.position + fire.half_size_m * (a * fire.u_axis + b * fire.v_axis));
    if (flame)
      for (double a : {-1.0, 1.0})
        for (double z : {0.0, flame_height}) corners.push_back(flame_base + a * flame_half_width * flame_lateral + z * up);
    const auto box = projectedBounds(corners, world_to_camera, intrinsics_, w, h);
    if (!box) continue;
    const int u0 = box->u0, u1 = box->u1, v0 = box->v0, v1 = box->v1;
    const double plate_offset = (fire.position - o).dot(fire.normal);  // < 0: the camera is in front
    const double flame_offset = (flame_base - o).dot(flame_normal);
    std::atomic<int> visible_pixels{0};  // an integer sum: the same whatever the order
    tbb::parallel_for(tbb::blocked_range<int>(v0, v1 + 1, 8), [&](const tbb::blocked_range<int>& rows) {
    int counted = 0;
    for (int v = rows.begin(); v != rows.end(); ++v)
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector3d d = (rot * pixelRay(u, v)).cast<double>();
        double reading = -std::numeric_limits<double>::infinity();
        double depth = std::numeric_limits<double>::infinity();
        const double dn = d.dot(fire.normal);
        if (dn < -1e-9) {
          const double t = plate_offset / dn;
          const Eigen::Vector2d uv = fire.faceCoordinates(o + t * d);
          if (t > 0 && fire.onHotFace(uv) && !fire.inOpening(uv)) {
            bool covered = false;
            if (look)
              for (const auto& c : look->covers) covered = covered || c.contains((o + t * d).head<2>());
            if (!covered) reading = fire.celsius - (look ? look->coolingAt(uv, fire.half_size_m) : 0.0), depth = t;
          }
        }
        if (flame) {
          const double df = d.dot(flame_normal);
          if (df < -1e-9) {
            const double t = flame_offset / df;
            const Eigen::Vector3d q = o + t * d - flame_base;
            const double z = q.dot(up), x = std::abs(q.dot(flame_lateral));
            const double half = flame_half_width * (1 - z / flame_height);
            if (t > 0 && z >= 0 && z <= flame_height && x <= half) {
              const double core = look->flame_celsius * (1 - 0.6 * x / half) * (1 - 0.4 * z / flame_height);
              if (core > reading) reading = core, depth = std::min(depth, t);
            }
          }
        }
        if (!std::isfinite(depth) || depth > params_.max_range_m) continue;
        if (!visibleAt(u, v, d, depth)) continue;
        float& out = img.celsius[static_cast<std::size_t>(v) * w + u];
        out = std::max(out, static_cast<float>(reading));
        ++counted;
      }
    visible_pixels += counted;
    });
    frame.fire_pixels[fi] = visible_pixels.load();
  }

  // Hot things that are not fires: the same footprint, intersection and occlusion as the plates.
  const double tan_h = (w / 2.0) / intrinsics_.fx, tan_v = (h / 2.0) / intrinsics_.fy;
  const std::array<Eigen::Vector3d, 4> sides{Eigen::Vector3d(tan_h, -1, 0).normalized(), Eigen::Vector3d(tan_h, 1, 0).normalized(),
                                             Eigen::Vector3d(tan_v, 0, -1).normalized(), Eigen::Vector3d(tan_v, 0, 1).normalized()};
  for (const HotSpot& hs : scene.hot_spots) {
    const double reach = hs.shape == HotSpot::Shape::Sphere ? hs.radius : std::hypot(hs.half_u, hs.half_v);
    if ((hs.centre - o).norm() > params_.max_range_m + reach) continue;
    // Outside the view frustum by more than its bounding sphere: nothing to draw.
    const Eigen::Vector3d qc = world_to_camera * hs.centre;
    if (qc.x() < -reach || std::any_of(sides.begin(), sides.end(), [&](const Eigen::Vector3d& n) { return n.dot(qc) < -reach; })) continue;
    std::vector<Eigen::Vector3d> corners;
    if (hs.shape == HotSpot::Shape::Sphere) {
      for (double a : {-1.0, 1.0})
        for (double b : {-1.0, 1.0})
          for (double c : {-1.0, 1.0}) corners.push_back(hs.centre + hs.radius * Eigen::Vector3d(a, b, c));
    } else {
      for (double a : {-1.0, 1.0})
        for (double b : {-1.0, 1.0}) corners.push_back(hs.centre + a * hs.half_u * hs.u_axis + b * hs.half_v * hs.v_axis);
    }
    const auto box = projectedBounds(corners, world_to_camera, intrinsics_, w, h);
    if (!box) continue;
    const int u0 = box->u0, u1 = box->u1, v0 = box->v0, v1 = box->v1;
    tbb::parallel_for(tbb::blocked_range<int>(v0, v1 + 1, 8), [&](const tbb::blocked_range<int>& rows) {
      for (int v = rows.begin(); v != rows.end(); ++v)
        for (int u = u0; u <= u1; ++u) {
          const Eigen::Vector3d d = (rot * pixelRay(u, v)).cast<double>();
          double depth = std::numeric_limits<double>::infinity();
          if (hs.shape == HotSpot::Shape::Sphere) {
            const Eigen::Vector3d oc = o - hs.centre;
            const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - hs.radius * hs.radius);
            if (disc >= 0 && -b - std::sqrt(disc) > 0) depth = -b - std::sqrt(disc);
          } else {
            const double dn = d.dot(hs.normal);
            if (dn < -1e-9) {
              const double t = (hs.centre - o).dot(hs.normal) / dn;
              const Eigen::Vector3d q = o + t * d - hs.centre;
              if (t > 0 && std::abs(q.dot(hs.u_axis)) <= hs.half_u && std::abs(q.dot(hs.v_axis)) <= hs.half_v) depth = t;
            }
          }
          if (!std::isfinite(depth) || depth > params_.max_range_m) continue;
          if (!visibleAt(u, v, d, depth)) continue;
          float& out = img.celsius[static_cast<std::size_t>(v) * w + u];
          out = std::max(out, static_cast<float>(hs.celsius));
        }
    });
  }

  // Noise from the shared normal table (one reader per 65536 pixels), then saturation and dead
  // pixels.
  const float sigma = static_cast<float>(params_.noise_celsius);
  const float lo = static_cast<float>(params_.min_celsius), hi = static_cast<float>(params_.max_celsius);
  const auto& table = NormalTable::shared();
  for (std::size_t block = 0; block * NormalTable::kSize < img.celsius.size(); ++block) {
    auto rng = stream_.child("frame").child(frame_index).at(block);
    const auto normals = table.reader(rng);
    const std::size_t end = std::min(img.celsius.size(), (block + 1) * NormalTable::kSize);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(block * NormalTable::kSize, end, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) img.celsius[i] = std::clamp(img.celsius[i] + sigma * normals[i], lo, hi);
    });
  }
  for (auto p : dead_pixels_) img.celsius[p] = static_cast<float>(params_.dead_pixel_celsius);
  return frame;
}

}  // namespace brigade::sim
