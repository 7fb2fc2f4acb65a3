find_package(Ceres REQUIRED)
find_package(nanoflann REQUIRED)
find_package(TBB REQUIRED)

brigade_module(odometry
  SOURCES src/params.cpp src/organized_scan.cpp src/features.cpp src/kd_tree.cpp src/feature_map.cpp
          src/pose_solver.cpp src/lidar_odometry.cpp src/registration.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::map
  PRIVATE_DEPS Ceres::ceres nanoflann::nanoflann TBB::tbb)

brigade_test(odometry_test SOURCES test/odometry_test.cpp test/registration_test.cpp DEPS brigade::odometry brigade::io)
brigade_benchmark(odometry_bench SOURCES bench/odometry_bench.cpp DEPS brigade::odometry TBB::tbb)
