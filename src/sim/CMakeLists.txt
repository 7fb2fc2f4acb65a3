find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)

brigade_module(sim
  SOURCES src/world.cpp src/ray_caster.cpp src/lidar.cpp src/arena.cpp src/vehicles.cpp src/sensor_models.cpp src/scenario.cpp src/simulation.cpp src/scripted_pilot.cpp src/mapping_pilot.cpp src/scoring.cpp src/fires.cpp src/thermal_camera.cpp src/water_jet.cpp src/blanket.cpp src/pan_tilt.cpp src/prior_map_export.cpp src/hot_objects.cpp src/comm_outages.cpp src/simulated_odometry.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::io brigade::map brigade::comm
  PRIVATE_DEPS embree TBB::tbb)

brigade_test(sim_test SOURCES test/arena_test.cpp test/ray_caster_test.cpp test/lidar_test.cpp test/scoring_test.cpp test/simulation_test.cpp test/thermal_test.cpp test/extinguish_test.cpp test/prior_map_export_test.cpp test/trial_features_test.cpp DEPS brigade::sim)
if(TARGET sim_test)
  target_compile_definitions(sim_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(sim_test PRIVATE TBB::tbb)
endif()

brigade_benchmark(sim_bench SOURCES bench/ray_caster_bench.cpp DEPS brigade::sim)
if(TARGET sim_bench)
  target_compile_definitions(sim_bench PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
