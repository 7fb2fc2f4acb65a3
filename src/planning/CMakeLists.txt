brigade_module(planning
  SOURCES src/lazy_theta_star.cpp src/global_planner.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::map)

brigade_test(planning_test SOURCES test/lazy_theta_star_test.cpp DEPS brigade::planning)
