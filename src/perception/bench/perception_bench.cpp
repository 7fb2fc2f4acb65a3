// Segmentation plus range association on one 320 x 240 frame, one thread (the budget:
// 2 ms; five cameras run at once in a trial). The frame: 35 deg C background with noise, a fire
// plate, a second fire, sun-heated metal below the threshold; the cloud: an OS1-16 sweep
// (16 x 1024) of a wall 8 m ahead.

#include <cmath>

#include <benchmark/benchmark.h>

#include "brigade/perception/range_association.hpp"
#include "brigade/perception/thermal_segmentation.hpp"
#include "../test/test_images.hpp"

namespace brigade::perception {
namespace {

struct Frame {
  msgs::ThermalImage image;
  msgs::PointCloud cloud;
  CameraModel camera{{400, 400, 160, 120}, 320, 240};
  Eigen::Isometry3d T_camera_lidar = Eigen::Isometry3d::Identity();
  map::VoxelGrid grid;

  Frame() {
    image = testing::backgroundImage(320, 240, 35.0f, 0.3);
    testing::paintDisc(image, 140, 70, 10, 120.0f);
    testing::paintDisc(image, 220, 90, 6, 140.0f);
    testing::paintRect(image, 10, 150, 120, 230, 78.0f);
    Eigen::Matrix3d optical_from_body;
    optical_from_body << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    T_camera_lidar.linear() = optical_from_body;
    for (int ring = 0; ring < 16; ++ring) {
      const double el = (-16.6 + ring * 33.2 / 15) * M_PI / 180;
      for (int col = 0; col < 1024; ++col) {
        const double az = -M_PI + col * 2 * M_PI / 1024;
        const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        cloud.points.push_back((d.x() > 0.2 ? d * (8.0 / d.x()) : d * 20.0).cast<float>());
      }
    }
  }
};

void BM_SegmentAndRange(benchmark::State& state) {
  Frame f;
  ThermalCalibration cal;
  Viewpoint view;
  view.T_map_camera = f.T_camera_lidar.inverse();
  RangeInputs in;
  in.cloud = &f.cloud;
  in.T_camera_lidar = f.T_camera_lidar;
  std::size_t measured = 0;
  for (auto _ : state) {
    const auto seg = segmentFire(f.image, cal);
    for (const auto& b : seg.blobs) {
      const auto m = measureBlob(b, seg, f.camera, view, in);
      benchmark::DoNotOptimize(m.position);
      ++measured;
    }
  }
  state.counters["blobs_per_frame"] = static_cast<double>(measured) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SegmentAndRange)->Unit(benchmark::kMillisecond);

void BM_SegmentOnly(benchmark::State& state) {
  Frame f;
  ThermalCalibration cal;
  for (auto _ : state) benchmark::DoNotOptimize(segmentFire(f.image, cal));
}
BENCHMARK(BM_SegmentOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace brigade::perception

BENCHMARK_MAIN();
