#include "brigade/perception/fire_perception.hpp"

#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade::perception {

FirePerception::FirePerception(FirePerceptionParams params, const map::VoxelGrid* prior_map)
    : params_(params), map_(prior_map), tracker_(params.tracker, prior_map) {}

void FirePerception::addCamera(const std::string& name, const CameraModel& model, const ThermalCalibration& calibration) {
  if (cameras_.count(name)) throw Error(fmt::format("thermal camera '{}' is added twice", name));
  if (model.width != calibration.width || model.height != calibration.height) {
    throw Error(fmt::format("thermal camera '{}': the camera is {} x {} but its calibration ('{}') is for {} x {}", name,
                            model.width, model.height, calibration.camera, calibration.width, calibration.height));
  }
  if (!(model.intrinsics.fx > 0 && model.intrinsics.fy > 0)) {
    throw Error(fmt::format("thermal camera '{}': focal lengths must be positive", name));
  }
  cameras_[name] = Camera{model, calibration, std::nullopt};
}

const FirePerception::Camera& FirePerception::camera(const std::string& name) const {
  const auto it = cameras_.find(name);
  if (it == cameras_.end()) throw Error(fmt::format("no thermal camera '{}' in fire perception", name));
  return it->second;
}

bool FirePerception::inView(const std::string& name, const Viewpoint& view, const Eigen::Vector3d& p) const {
  const auto& cam = camera(name);
  const Eigen::Vector3d q = view.T_map_camera.inverse() * p;
  if (q.norm() > params_.max_view_range_m) return false;
  const auto px = cam.model.project(q);
  return px && cam.model.inImage(*px);
}

const CameraFrame& FirePerception::process(const std::string& name, const msgs::ThermalImage& image,
                                           const Viewpoint& view, const RangeInputs& inputs) {
  camera(name);  // throws for an unknown camera
  auto& cam = cameras_.at(name);
  CameraFrame frame;
  frame.stamp = image.header.stamp;
  frame.view = view;
  frame.segmentation = segmentFire(image, cam.calibration, params_.segmentation,
                                   fmt::format("thermal camera '{}'", name));
  RangeInputs in = inputs;
  if (!in.map) in.map = map_;
  auto measureAll = [&] {
    frame.measurements.clear();
    for (const auto& b : frame.segmentation.blobs) {
      frame.measurements.push_back(measureBlob(b, frame.segmentation, cam.model, view, in, params_.range));
    }
  };
  measureAll();
  // One fire, several blobs: group measurements closer than merge_distance_m (single linkage, in
  // blob order), merge their blobs and measure the merged blob once.
  const std::size_t n = frame.measurements.size();
  std::vector<int> group(n);
  for (std::size_t i = 0; i < n; ++i) group[i] = static_cast<int>(i);
  bool any = false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if ((frame.measurements[i].position - frame.measurements[j].position).norm() >= params_.merge_distance_m) continue;
      const int from = group[j], to = group[i];
      if (from == to) continue;
      for (auto& g : group)
        if (g == from) g = to;
      any = true;
    }
  if (any) {
    mergeBlobs(frame.segmentation, group);
    measureAll();
  }
  tracker_.update(frame.measurements, frame.stamp, [&](const Eigen::Vector3d& p) { return inView(name, view, p); });
  cam.latest = std::move(frame);
  return *cam.latest;
}

const CameraFrame* FirePerception::latest(const std::string& name) const {
  const auto& cam = camera(name);
  return cam.latest ? &*cam.latest : nullptr;
}

std::optional<FireBlob> FirePerception::blobOf(const std::string& name, const std::optional<Eigen::Vector3d>& target,
                                               double max_distance_px) const {
  const auto& cam = camera(name);
  if (!cam.latest || cam.latest->segmentation.blobs.empty()) return std::nullopt;
  const auto& seg = cam.latest->segmentation;
  if (!target) return seg.blobs.front();  // largest first
  return fireOfTarget(seg, cam.model, cam.latest->view.T_map_camera, *target, params_.target_radius_m, params_.target_search_m, max_distance_px);
}

}  // namespace brigade::perception
