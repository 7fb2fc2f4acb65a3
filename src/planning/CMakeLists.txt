brigade_module(planning
  SOURCES src/lazy_theta_star.cpp src/global_planner.cpp src/local_planner.cpp src/reachability.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::map)

brigade_test(planning_test SOURCES test/lazy_theta_star_test.cpp test/local_planner_test.cpp DEPS brigade::planning)
brigade_benchmark(planning_bench SOURCES bench/planner_bench.cpp DEPS brigade::planning)
