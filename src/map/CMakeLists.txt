brigade_module(map
  SOURCES src/voxel_grid.cpp src/distance_field.cpp src/nav_grid.cpp src/prior_map_calibration.cpp src/map_builder.cpp src/likelihood_grid.cpp
  PUBLIC_DEPS brigade::core brigade::io)

brigade_test(map_test SOURCES test/voxel_grid_test.cpp test/distance_field_test.cpp test/likelihood_grid_test.cpp DEPS brigade::map)

brigade_benchmark(map_bench SOURCES bench/distance_field_bench.cpp bench/likelihood_grid_bench.cpp DEPS brigade::map)
