brigade_module(io
  SOURCES src/files.cpp src/pointcloud_io.cpp src/octomap_io.cpp src/pose_array_scan.cpp
          src/radiometric_tiff.cpp src/trajectory.cpp src/trajectory_metrics.cpp src/movingai.cpp
          src/png_io.cpp
  PUBLIC_DEPS brigade::core brigade::msgs
  PRIVATE_DEPS octomap octomath TIFF::TIFF PNG::PNG)

brigade_test(io_test
  SOURCES test/pointcloud_io_test.cpp test/octomap_io_test.cpp test/pose_array_scan_test.cpp
          test/radiometric_tiff_test.cpp test/trajectory_test.cpp test/trajectory_metrics_test.cpp
  DEPS brigade::io)

brigade_fuzzer(fuzz_pointcloud SOURCES fuzz/fuzz_pointcloud.cpp DEPS brigade::io SECONDS 60)
brigade_fuzzer(fuzz_octomap SOURCES fuzz/fuzz_octomap.cpp DEPS brigade::io SECONDS 60)
