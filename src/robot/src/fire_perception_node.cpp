#include "brigade/robot/fire_perception_node.hpp"

#include <chrono>
#include <cmath>

#include "brigade/core/error.hpp"

namespace brigade::robot {

namespace {
constexpr double kPoseHistoryS = 2.0;
constexpr double kMaxPoseGapS = 0.25;    ///< a frame farther than this from every pose is not placed
constexpr double kMaxSweepAgeS = 0.3;    ///< older sweeps give no range for a frame
constexpr double kMaxFrameAgeS = 0.6;    ///< a camera's latest frame older than this shows nothing
constexpr double kWetCoolingC = 8.0;     ///< a pixel this much cooler than the dry plate is wet
constexpr int kMinWetPixels = 3;
constexpr int kInteriorMarginPx = 2;     ///< plate pixels this far inside its edges can be compared
constexpr double kCorrectionGain = 0.7;  ///< the wet spot lies outside the opening: it overstates the miss

}  // namespace

FirePerceptionNode::FirePerceptionNode(comm::Bus& bus, std::string robot, const OnboardConfig& config,
                                       const map::VoxelGrid* prior_map, const RandomStream& latency_stream)
    : bus_(&bus),
      robot_(std::move(robot)),
      config_(config),
      perception_(config.fire.perception, prior_map),
      compute_(bus, config.fire.compute, latency_stream),
      lidar_mounting_(config.lidar.pose()) {
  if (config_.fire.cameras.empty()) throw Error("fire perception of " + robot_ + ": the onboard configuration has no thermal camera");
  for (const auto& cam : config_.fire.cameras) {
    perception_.addCamera(cam.name, cam.model(), cam.calibration);
    const ThermalCameraConfig* c = &cam;
    subscriptions_.push_back(bus.subscribe<msgs::ThermalImage>(robot_ + "/thermal/" + cam.name + "/image",
                                                                [this, c](const msgs::ThermalImage& m) { onImage(*c, m); }));
  }
  // Poses at the odometry's rate (map_to_odom x odom): the MCL's own poses come only after enough
  // motion, seconds apart while the robot hovers or aims; they still give the covariance.
  history_ = std::make_unique<MapPoseHistory>(bus, robot_, kPoseHistoryS);
  subscriptions_.push_back(bus.subscribe<msgs::Pose>(robot_ + "/pose", [this](const msgs::Pose& m) {
    if (!poses_.empty() && m.header.stamp < poses_.back().header.stamp) return;  // out of order
    poses_.push_back(m);
    while (poses_.size() > 2 && toSeconds(m.header.stamp - poses_.front().header.stamp) > kPoseHistoryS) poses_.pop_front();
  }));
  subscriptions_.push_back(bus.subscribe<msgs::Altitude>(robot_ + "/altitude", [this](const msgs::Altitude& m) { altitude_ = m; }));
  subscriptions_.push_back(bus.subscribe<msgs::PointCloud>(robot_ + "/lidar/points", [this](const msgs::PointCloud& m) { onSweep(m); }));
  if (config_.fire.pan_tilt.present)
    subscriptions_.push_back(bus.subscribe<msgs::PanTiltState>(robot_ + "/pan_tilt/state", [this](const msgs::PanTiltState& m) {
      pan_tilt_.push_back(m);
      while (pan_tilt_.size() > 2 && toSeconds(m.header.stamp - pan_tilt_.front().header.stamp) > kPoseHistoryS) pan_tilt_.pop_front();
    }));
}

std::optional<Pose3> FirePerceptionNode::poseAt(Time t) const { return history_->at(t, kMaxPoseGapS); }

std::optional<msgs::PanTiltState> FirePerceptionNode::panTiltAt(Time t) const {
  if (pan_tilt_.empty()) return std::nullopt;
  const msgs::PanTiltState* best = nullptr;
  for (const auto& s : pan_tilt_)
    if (!best || std::abs(toSeconds(s.header.stamp - t)) < std::abs(toSeconds(best->header.stamp - t))) best = &s;
  if (std::abs(toSeconds(best->header.stamp - t)) > kMaxPoseGapS) return std::nullopt;
  return *best;
}

std::optional<msgs::Pose> FirePerceptionNode::latestPose() const { return history_->latest(); }

void FirePerceptionNode::onSweep(const msgs::PointCloud& sweep) {
  // Each point with the pose of its own time (the sweep takes 0.1 s while the robot moves).
  auto out = std::make_shared<msgs::PointCloud>();
  out->header = {sweep.header.stamp, "map"};
  out->points.reserve(sweep.size());
  const bool timed = sweep.hasTime();
  Pose3 cached = Pose3::Identity();
  bool have_pose = false;
  float cached_time = -1.0f;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const float dt = timed ? sweep.time[i] : 0.0f;
    if (cached_time < 0 || std::abs(dt - cached_time) > 0.002f) {  // one pose per 2 ms of the sweep
      const auto p = poseAt(sweep.header.stamp + secondsToDuration(dt));
      have_pose = p.has_value();
      if (p) cached = *p;
      cached_time = dt;
    }
    if (!have_pose) continue;
    out->points.push_back((cached * (lidar_mounting_ * sweep.points[i].cast<double>())).cast<float>());
  }
  if (!out->points.empty()) cloud_map_ = std::move(out);
}

void FirePerceptionNode::onImage(const ThermalCameraConfig& camera, const msgs::ThermalImage& image) {
  const Time stamp = image.header.stamp;
  const auto body = poseAt(stamp);
  if (!body) {
    ++stats_.frames_without_pose;
    return;
  }
  double pan = 0, tilt = 0;
  if (camera.mount == "pan_tilt") {
    const auto joints = panTiltAt(stamp);
    if (!joints) {
      ++stats_.frames_without_pose;
      return;
    }
    pan = joints->pan;
    tilt = joints->tilt;
  }
  perception::Viewpoint view;
  view.T_map_camera = *body * camera.bodyFromOptical(config_.fire.pan_tilt, pan, tilt);
  const msgs::Pose latest = poses_.empty() ? msgs::Pose{} : poses_.back();
  const Eigen::Matrix3d position_cov = latest.covariance.topLeftCorner<3, 3>();
  if (position_cov.trace() > 0) view.position_covariance = position_cov + Eigen::Matrix3d::Identity() * 1e-4;
  if (latest.covariance(5, 5) > 0) view.attitude_sigma_rad = std::max(0.01, std::sqrt(latest.covariance(5, 5)));
  if (altitude_ && std::abs(toSeconds(altitude_->header.stamp - stamp)) < 0.5)
    view.ground_z = body->translation().z() - altitude_->height_m;
  else if (config_.kind == "ugv")
    view.ground_z = body->translation().z();  // a UGV's base_link is on its floor
  std::shared_ptr<const msgs::PointCloud> cloud;
  if (cloud_map_ && std::abs(toSeconds(cloud_map_->header.stamp - stamp)) < kMaxSweepAgeS) cloud = cloud_map_;
  // The job: done when the onboard computer would have finished it.
  auto shared_image = std::make_shared<const msgs::ThermalImage>(image);
  const Eigen::Vector2d joints(pan, tilt);
  compute_.runWhenDone([this, &camera, shared_image, joints, view, cloud] {
    const auto t0 = std::chrono::steady_clock::now();
    perception::RangeInputs in;
    if (cloud) {
      in.cloud = cloud.get();
      in.T_camera_lidar = view.T_map_camera.inverse();  // the sweep is already in the map
      ++stats_.frames_with_lidar;
    }
    try {
      perception_.process(camera.name, *shared_image, view, in);
      ++stats_.frames;
      extras_[camera.name] = FrameExtras{shared_image, joints};
    } catch (const Error& e) {
      ++stats_.errors;
      stats_.last_error = e.what();
    }
    stats_.total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  });
}

std::vector<msgs::FireDetection> FirePerceptionNode::tracks() const {
  auto d = perception_.detections(robot_);
  for (auto& f : d) f.header.stamp = bus_->now();
  return d;
}

std::optional<tasks::FireInImage> FirePerceptionNode::fire(const std::string& mount, const std::optional<Eigen::Vector3d>& target_map) const {
  const auto* cam = config_.fire.byMount(mount);
  if (!cam) return std::nullopt;
  const auto* frame = perception_.latest(cam->name);
  if (!frame || toSeconds(bus_->now() - frame->stamp) > kMaxFrameAgeS) return std::nullopt;
  const auto blob = perception_.blobOf(cam->name, target_map);
  if (!blob) return std::nullopt;
  const auto& seg = frame->segmentation;
  return tasks::FireInImage{blob->centroid, static_cast<std::size_t>(blob->area), frame->stamp,
                            seg.cutLeft(*blob), seg.cutRight(*blob), seg.cutTop(*blob), seg.cutBottom(*blob)};
}

std::optional<tasks::LockOnZone> FirePerceptionNode::lockOnZone(const std::string& mount, const Eigen::Vector3d& target_map) const {
  const auto* cam = config_.fire.byMount(mount);
  const auto pose = latestPose();
  if (!cam || !pose) return std::nullopt;
  // In the level body frame: the jet model's gravity is along its z.
  const Eigen::Vector3d fire_body = yawOnly(pose->pose).inverse() * target_map;
  auto aim = lockOnZoneFor(config_.fire, *cam, fire_body);
  if (!aim) return std::nullopt;
  return aim->zone;
}

std::optional<Eigen::Vector3d> FirePerceptionNode::jetMiss(const std::string&, const Eigen::Vector3d& target_map,
                                                          const tasks::JetFlightConditions& conditions) const {
  const auto pose = latestPose();
  if (!pose) return std::nullopt;
  const Pose3 level = yawOnly(pose->pose);
  const Eigen::Vector3d fire_body = level.inverse() * target_map;
  const Eigen::Vector3d wind_body = conditions.wind ? Eigen::Vector3d(level.linear().transpose() * *conditions.wind) : Eigen::Vector3d::Zero();
  const Eigen::Matrix3d tilt = level.linear().transpose() * pose->pose.linear();
  const auto hit = bodyJetHit(config_.fire, fire_body, wind_body, conditions.carrier_velocity_body, tilt);
  if (!hit) return std::nullopt;
  return Eigen::Vector3d(0, hit->y() - fire_body.y(), hit->z() - fire_body.z());
}

std::optional<Eigen::Vector3d> FirePerceptionNode::fireSeenInMap(const ThermalCameraConfig& cam, const Eigen::Vector3d& target_map) const {
  const auto* frame = perception_.latest(cam.name);
  if (!frame || toSeconds(bus_->now() - frame->stamp) > kMaxFrameAgeS) return std::nullopt;
  const auto blob = perception_.blobOf(cam.name, target_map);
  if (!blob) return std::nullopt;
  const Eigen::Vector3d origin = frame->view.T_map_camera.translation();
  const Eigen::Vector3d ray = (frame->view.T_map_camera.linear() * cam.model().ray(blob->centroid)).normalized();
  return origin + ray * (target_map - origin).norm();
}

std::optional<Eigen::Vector3d> FirePerceptionNode::fireSeenInMap(const std::string& mount, const Eigen::Vector3d& target_map) const {
  const auto* cam = config_.fire.byMount(mount);
  return cam ? fireSeenInMap(*cam, target_map) : std::nullopt;
}

std::optional<Eigen::Vector3d> FirePerceptionNode::fireOnBody(const ThermalCameraConfig& cam, const Eigen::Vector3d& target_map) const {
  const auto fire_map = fireSeenInMap(cam, target_map);
  const auto* frame = perception_.latest(cam.name);
  if (!fire_map || !frame) return std::nullopt;
  const auto body = poseAt(frame->stamp);
  if (!body) return std::nullopt;
  return yawOnly(*body).inverse() * *fire_map;
}

std::optional<Eigen::Vector2d> FirePerceptionNode::aimJoints(const std::string& mount, const Eigen::Vector3d& target_map) const {
  const auto* cam = config_.fire.byMount(mount);
  if (!cam || cam->mount != "pan_tilt" || config_.fire.nozzle.mount != "pan_tilt") return std::nullopt;
  const auto fire_body = fireOnBody(*cam, target_map);
  if (!fire_body) return std::nullopt;
  const auto aim = lockOnZoneFor(config_.fire, *cam, *fire_body, 2.0, false);
  if (!aim) return std::nullopt;
  return Eigen::Vector2d(aim->pan, aim->tilt) + aim_correction_;
}

void FirePerceptionNode::rememberDryPlate(const std::string& mount, const Eigen::Vector3d& target_map) {
  dry_.reset();
  const auto* cam = config_.fire.byMount(mount);
  if (!cam) return;
  const auto* frame = perception_.latest(cam->name);
  const auto extra = extras_.find(cam->name);
  const auto blob = perception_.blobOf(cam->name, target_map);
  if (!frame || extra == extras_.end() || !blob) return;
  DryPlate d;
  d.image = extra->second.image;
  d.joints = extra->second.joints;
  const int w = d.image->width, h = d.image->height;
  const auto& seg = frame->segmentation;
  d.interior.assign(static_cast<std::size_t>(w) * h, 0);
  const int m = kInteriorMarginPx;
  for (int v = std::max(blob->min_px.y(), m); v <= std::min(blob->max_px.y(), h - 1 - m); ++v)
    for (int u = std::max(blob->min_px.x(), m); u <= std::min(blob->max_px.x(), w - 1 - m); ++u) {
      bool inside = true;
      for (int dv = -m; dv <= m && inside; ++dv)
        for (int du = -m; du <= m && inside; ++du) inside = seg.mask[static_cast<std::size_t>(v + dv) * w + u + du] != 0;
      d.interior[static_cast<std::size_t>(v) * w + u] = inside;
    }
  d.box_centre = 0.5 * (blob->min_px + blob->max_px).cast<double>() + Eigen::Vector2d(0.5, 0.5);
  dry_ = std::move(d);
}

bool FirePerceptionNode::learnFromWetSpot(const std::string& mount, const Eigen::Vector3d& target_map) {
  const auto* cam = config_.fire.byMount(mount);
  if (!cam || !dry_) return false;
  const auto* frame = perception_.latest(cam->name);
  const auto extra = extras_.find(cam->name);
  const auto blob = perception_.blobOf(cam->name, target_map);
  if (!frame || extra == extras_.end() || !blob) return false;
  const auto& now_image = *extra->second.image;
  const auto& dry = *dry_->image;
  if (now_image.width != dry.width || now_image.height != dry.height) return false;
  // The plate's box then and now: the same place up to the sighting tolerance; compare the
  // pixels of the plate with that shift taken out.
  const Eigen::Vector2d box_now = 0.5 * (blob->min_px + blob->max_px).cast<double>() + Eigen::Vector2d(0.5, 0.5);
  const Eigen::Vector2i shift = (box_now - dry_->box_centre).array().round().cast<int>();
  const int w = dry.width, h = dry.height;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int wet = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!dry_->interior[static_cast<std::size_t>(v) * w + u]) continue;
      const int un = u + shift.x(), vn = v + shift.y();
      if (un < 0 || vn < 0 || un >= w || vn >= h) continue;
      if (dry.at(u, v) - now_image.at(un, vn) < kWetCoolingC) continue;
      sum += Eigen::Vector2d(u + 0.5, v + 0.5);
      ++wet;
    }
  // Whatever it shows, this frame is the plate the next shot is compared with (an old wet spot
  // fades for tens of seconds: it must not count again).
  auto rereference = [&] { rememberDryPlate(mount, target_map); };
  if (wet < kMinWetPixels) return rereference(), false;
  // The water landed at the wet spot instead of the opening: in the plate's plane at the fire's
  // depth, that is a miss of `miss` on the body. Aim as if at the fire less the miss.
  const Eigen::Vector2d miss_px = sum / wet - dry_->box_centre;
  const auto model = cam->model();
  const Eigen::Vector3d origin = frame->view.T_map_camera.translation();
  const double depth = (target_map - origin).norm();
  const Eigen::Vector3d miss_optical(miss_px.x() / model.intrinsics.fx * depth, miss_px.y() / model.intrinsics.fy * depth, 0);
  const auto body = poseAt(frame->stamp);
  const auto fire_body = fireOnBody(*cam, target_map);
  if (!body || !fire_body) return false;
  const Eigen::Vector3d miss_body = yawOnly(*body).linear().transpose() * (frame->view.T_map_camera.linear() * miss_optical);
  const auto aim = lockOnZoneFor(config_.fire, *cam, *fire_body, 2.0, false);
  const auto corrected = lockOnZoneFor(config_.fire, *cam, *fire_body - kCorrectionGain * miss_body, 2.0, false);
  rereference();
  if (!aim || !corrected) return false;
  aim_correction_ += Eigen::Vector2d(corrected->pan - aim->pan, corrected->tilt - aim->tilt);
  ++stats_.wet_spots;
  stats_.last_miss_m = miss_body;
  if (std::getenv("BRIGADE_WET_DEBUG"))
    std::fprintf(stderr, "wet spot: %d px, miss %.1f %.1f px, body %.3f %.3f %.3f m, correction %.4f %.4f (shift %d %d)\n", wet,
                 miss_px.x(), miss_px.y(), miss_body.x(), miss_body.y(), miss_body.z(), corrected->pan - aim->pan,
                 corrected->tilt - aim->tilt, shift.x(), shift.y());
  return true;
}

}  // namespace brigade::robot
