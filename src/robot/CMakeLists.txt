brigade_module(robot
  SOURCES src/onboard_config.cpp src/odometry_node.cpp src/team_config.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::comm brigade::odometry)
