brigade_module(core
  SOURCES src/angles.cpp src/clock.cpp src/error.cpp src/geodesy.cpp src/log.cpp src/params.cpp src/random.cpp src/polyline.cpp
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp fmt::fmt spdlog::spdlog)

brigade_test(core_test
  SOURCES test/angles_test.cpp test/clock_test.cpp test/geodesy_test.cpp test/params_test.cpp test/random_test.cpp
  DEPS brigade::core)
