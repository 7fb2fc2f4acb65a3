// Fire perception on what the simulator's sensors see, in the default scenario with the scripted
// flight (45 s): at the default calibration every blob in the UAVs' front images lies on a fire
// (sun-heated walls and ground at 56-64 deg C, clutter and dead pixels make none), fires are
// seen, the blobs the target fire's projection selects are that fire's (a plate split by its
// water opening shows as two blobs), and the tracks confirm only real fires. Ground truth stands
// in for localization.
#include <deque>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "brigade/core/angles.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/perception/fire_perception.hpp"
#include "brigade/perception/range_association.hpp"
#include "brigade/perception/thermal_segmentation.hpp"
#include "brigade/sim/scripted_pilot.hpp"
#include "brigade/sim/simulation.hpp"

namespace brigade {
namespace {

// The body pose nearest to `t` in a truth history sorted by stamp.
const msgs::Odometry* truthAt(const std::deque<msgs::Odometry>& odo, Time t) {
  if (odo.empty()) return nullptr;
  auto it = std::lower_bound(odo.begin(), odo.end(), t, [](const msgs::Odometry& o, Time x) { return o.header.stamp < x; });
  if (it == odo.end()) --it;
  if (it != odo.begin() && (t - std::prev(it)->header.stamp) < (it->header.stamp - t)) --it;
  return std::abs((it->header.stamp - t).count()) < 20'000'000 ? &*it : nullptr;
}

TEST(FirePerceptionInSim, TracksFiresFromTheFrontCamerasWithLidarRanges) {
  // The whole pipeline per UAV on the simulator's images and OS1-16 sweeps: segmentation, LIDAR
  // range (the sweep deskewed with the true poses, as odometry would), tracker. Every blob must
  // lie on a fire, the target fire's projection must select its blobs, and every confirmed fire
  // must lie on a real one.
  const auto src = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3";
  auto scenario = sim::loadScenario(src / "default.yaml");
  std::map<std::string, Pose3> camera_on_body;
  for (const auto& r : scenario.spec.robots)
    for (const auto& c : r.loaded.thermal_cameras)
      if (c.name == "front" && c.mount == "body") {
        const Eigen::Vector3d rpy = c.roll_pitch_yaw_deg * M_PI / 180.0;
        Pose3 p = Pose3::Identity();
        p.linear() = rotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
        p.translation() = c.offset;
        camera_on_body[r.name] = p;
      }
  std::map<std::string, Eigen::Vector3d> lidar_on_body;
  for (const auto& r : scenario.spec.robots) lidar_on_body[r.name] = r.loaded.lidar_offset;
  comm::InProcessNetwork net(1);
  sim::Simulation simulation(std::move(scenario), net);
  comm::Bus bus(net, "test");
  Eigen::Matrix3d camera_from_optical;
  camera_from_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::map<std::string, std::unique_ptr<perception::FirePerception>> perceptions;
  std::map<std::string, std::deque<msgs::Odometry>> truth;
  std::map<std::string, msgs::PointCloud> cloud_in_map;  // the latest sweep, deskewed
  std::vector<comm::Subscription> subs;
  int measured = 0, lidar_ranged = 0;
  int frames_with_fire = 0, blobs = 0, with_centre = 0, selected_right = 0;
  for (const auto& [name, pose] : camera_on_body) {
    const std::string robot = name;
    perceptions[robot] = std::make_unique<perception::FirePerception>();
    perceptions[robot]->addCamera("front", perception::CameraModel{{558.0, 558.0, 160.0, 120.0}, 320, 240},
                                  perception::ThermalCalibration{});
    subs.push_back(bus.subscribe<msgs::Odometry>("/sim/" + robot + "/ground_truth", [&truth, robot](const msgs::Odometry& o) {
      truth[robot].push_back(o);
      if (truth[robot].size() > 4000) truth[robot].pop_front();
    }));
    subs.push_back(bus.subscribe<msgs::PointCloud>(robot + "/lidar/points", [&, robot](const msgs::PointCloud& c) {
      msgs::PointCloud out;
      out.header = c.header;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const auto* o = truthAt(truth[robot], c.header.stamp + Duration(static_cast<std::int64_t>((c.hasTime() ? c.time[i] : 0.0f) * 1e9)));
        if (!o) continue;
        out.points.push_back((o->pose * (lidar_on_body[robot] + c.points[i].cast<double>())).cast<float>());
      }
      cloud_in_map[robot] = std::move(out);
    }));
    subs.push_back(bus.subscribe<msgs::ThermalImage>(robot + "/thermal/front/image", [&, robot](const msgs::ThermalImage& m) {
      // The model configured above is the simulator's camera (320 px over 32 deg).
      EXPECT_NEAR(m.intrinsics.fx, 558.0, 0.5);
      const auto* o = truthAt(truth[robot], m.header.stamp);
      if (!o) return;
      perception::Viewpoint view;
      view.T_map_camera = o->pose * camera_on_body[robot];
      view.T_map_camera.linear() = view.T_map_camera.linear() * camera_from_optical;
      view.ground_z = 0.0;
      perception::RangeInputs in;
      const auto it = cloud_in_map.find(robot);
      if (it != cloud_in_map.end()) {
        in.cloud = &it->second;
        in.T_camera_lidar = view.T_map_camera.inverse();  // the "LIDAR frame" is the map here
      }
      const auto& frame = perceptions[robot]->process("front", m, view, in);
      for (const auto& meas : frame.measurements) {
        ++measured;
        lidar_ranged += meas.source == perception::RangeSource::Lidar;
      }
      const auto& seg = frame.segmentation;
      const perception::CameraModel cam{m.intrinsics, m.width, m.height};
      frames_with_fire += !seg.blobs.empty();
      for (const auto& b : seg.blobs) {
        ++blobs;
        // Some fire projects into (or just beside) this blob: a point of its plate, or of the flame
        // above it (a fire cut by the image border has its centre outside).
        bool on_a_fire = false;
        for (const auto& fire : simulation.fires()) {
          const Eigen::Vector2d lo = b.min_px.cast<double>() - Eigen::Vector2d(4, 4);
          const Eigen::Vector2d hi = b.max_px.cast<double>() + Eigen::Vector2d(5, 5);
          bool hit = false;
          for (double a = -1; a <= 1.01 && !hit; a += 0.25)
            for (double c = -1; c <= 1.01 + (fire.flame ? 2 * fire.flame_height_m / fire.half_size_m : 0) && !hit; c += 0.25) {
              const Eigen::Vector3d p = fire.position + fire.half_size_m * (a * fire.u_axis + c * fire.v_axis);
              const auto px = cam.project(view.T_map_camera.inverse() * p);
              hit = px && (px->array() >= lo.array()).all() && (px->array() <= hi.array()).all();
            }
          if (!hit) continue;
          on_a_fire = true;
          // When its centre is in the image, the fire's projection selects this blob.
          const auto centre = cam.project(view.T_map_camera.inverse() * fire.position);
          if (centre && cam.inImage(*centre)) {
            ++with_centre;
            // The target fire's blob(s) as the view gives them: this blob must be part of it.
            const auto chosen = perception::fireOfTarget(seg, cam, view.T_map_camera, fire.position, 0.5, 0.5, 60.0);
            selected_right += chosen && (chosen->min_px.array() <= b.min_px.array()).all() &&
                              (chosen->max_px.array() >= b.max_px.array()).all();
          }
        }
        EXPECT_TRUE(on_a_fire) << robot << " at t " << m.header.stamp.seconds() << ": blob at (" << b.centroid.x()
                               << ", " << b.centroid.y() << "), " << b.area << " px, peak " << b.peak_celsius
                               << " deg C is on no fire";
      }
    }));
  }
  simulation.start();
  sim::ScriptedPilots pilots(simulation, net);
  pilots.start();
  net.runUntil(Time::fromSeconds(45.0));
  int confirmed = 0;
  for (const auto& [robot, p] : perceptions) {
    for (const auto& d : p->detections(robot)) {
      ++confirmed;
      double nearest = 1e9;
      std::string which;
      for (const auto& f : simulation.fires()) {
        const double e = (f.position - d.position).norm();
        if (e < nearest) {
          nearest = e;
          which = f.name;
        }
      }
      std::printf("%s: fire %u at (%.2f %.2f %.2f), %u observations, confidence %.2f, kind %d: %.2f m from %s\n",
                  robot.c_str(), d.fire_id, d.position.x(), d.position.y(), d.position.z(), d.observations, d.confidence,
                  static_cast<int>(d.kind), nearest, which.c_str());
      EXPECT_LT(nearest, 1.0) << robot << " confirmed a fire where there is none";
    }
  }
  std::printf("%d frames with blobs, %d blobs, %d with the fire's centre in view, %d selected by its projection\n",
              frames_with_fire, blobs, with_centre, selected_right);
  std::printf("%d measurements, %d with a LIDAR range, %d confirmed fires\n", measured, lidar_ranged, confirmed);
  EXPECT_GE(frames_with_fire, 20);
  EXPECT_GE(selected_right, with_centre * 9 / 10);
  EXPECT_GE(confirmed, 1);  // facade_1, seen by m210_1 from about 25 s and 40 s
}

}  // namespace
}  // namespace brigade
