brigade_module(perception
  SOURCES src/thermal_segmentation.cpp src/range_association.cpp src/fire_tracker.cpp src/fire_perception.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::map)

brigade_test(perception_test
  SOURCES test/thermal_segmentation_test.cpp test/range_association_test.cpp test/fire_tracker_test.cpp
          test/fire_perception_test.cpp
          test/flame3_test.cpp
  DEPS brigade::perception brigade::io)

brigade_benchmark(perception_bench SOURCES bench/perception_bench.cpp DEPS brigade::perception)
