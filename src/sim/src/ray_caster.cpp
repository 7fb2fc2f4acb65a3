#include "brigade/sim/ray_caster.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade::sim {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::uint32_t> triangle_surface;

  RayHit finish(float tfar, unsigned prim, float nx, float ny, float nz, const Eigen::Vector3f& dir) const {
    RayHit h;
    if (prim == RTC_INVALID_GEOMETRY_ID) return h;
    h.t = tfar;
    h.triangle = prim;
    h.surface = triangle_surface[prim];
    Eigen::Vector3f n(nx, ny, nz);
    n.normalize();
    if (n.dot(dir) > 0) n = -n;
    h.normal = n;
    return h;
  }
};

RayCaster::RayCaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.triangles.empty()) throw Error("cannot cast rays into an empty world (no triangles)");
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw Error(fmt::format("Embree: cannot create a device (error {})", static_cast<int>(rtcGetDeviceError(nullptr))));
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    v[3 * i] = mesh.vertices[i].x();
    v[3 * i + 1] = mesh.vertices[i].y();
    v[3 * i + 2] = mesh.vertices[i].z();
  }
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles[i][k] >= mesh.vertices.size()) throw Error("mesh triangle refers to a missing vertex");
      t[3 * i + k] = mesh.triangles[i][k];
    }
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  impl_->triangle_surface = mesh.triangle_surface;
}

RayCaster::~RayCaster() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

RayHit RayCaster::cast(const Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = ray.origin.x();
  rh.ray.org_y = ray.origin.y();
  rh.ray.org_z = ray.origin.z();
  rh.ray.dir_x = ray.direction.x();
  rh.ray.dir_y = ray.direction.y();
  rh.ray.dir_z = ray.direction.z();
  rh.ray.tnear = ray.t_min;
  rh.ray.tfar = ray.t_max;
  rh.ray.mask = static_cast<unsigned>(-1);  // Embree 3 skips geometry whose mask does not match
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return impl_->finish(rh.ray.tfar, rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? RTC_INVALID_GEOMETRY_ID : rh.hit.primID,
                       rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z, ray.direction);
}

void RayCaster::cast(std::span<const Ray> rays, std::span<RayHit> hits) const {
  if (rays.size() != hits.size()) throw Error("ray and hit buffers differ in size");
  constexpr std::size_t kPacket = 16;
  const std::size_t packets = (rays.size() + kPacket - 1) / kPacket;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, packets, 16), [&](const tbb::blocked_range<std::size_t>& range) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      alignas(64) RTCRayHit16 rh;
      alignas(64) int valid[kPacket];
      const std::size_t first = p * kPacket;
      for (std::size_t k = 0; k < kPacket; ++k) {
        const std::size_t i = first + k;
        valid[k] = i < rays.size() ? -1 : 0;
        const Ray& r = i < rays.size() ? rays[i] : rays[first];
        rh.ray.org_x[k] = r.origin.x();
        rh.ray.org_y[k] = r.origin.y();
        rh.ray.org_z[k] = r.origin.z();
        rh.ray.dir_x[k] = r.direction.x();
        rh.ray.dir_y[k] = r.direction.y();
        rh.ray.dir_z[k] = r.direction.z();
        rh.ray.tnear[k] = r.t_min;
        rh.ray.tfar[k] = r.t_max;
        rh.ray.mask[k] = static_cast<unsigned>(-1);
        rh.ray.flags[k] = 0;
        rh.ray.time[k] = 0;
        rh.ray.id[k] = static_cast<unsigned>(k);
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, impl_->scene, &ctx, &rh);
      for (std::size_t k = 0; k < kPacket && first + k < rays.size(); ++k) {
        const unsigned prim = rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? RTC_INVALID_GEOMETRY_ID : rh.hit.primID[k];
        hits[first + k] = impl_->finish(rh.ray.tfar[k], prim, rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k], rays[first + k].direction);
      }
    }
  });
}

bool RayCaster::occluded(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r{};
  const Eigen::Vector3f d = to - from;
  r.org_x = from.x();
  r.org_y = from.y();
  r.org_z = from.z();
  r.dir_x = d.x();
  r.dir_y = d.y();
  r.dir_z = d.z();
  r.tnear = 1e-4f;
  r.tfar = 1.0f - 1e-4f;
  r.mask = static_cast<unsigned>(-1);
  r.flags = 0;
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf on occlusion
}

}  // namespace brigade::sim
