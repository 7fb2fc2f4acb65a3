brigade_module(robot
  SOURCES src/onboard_config.cpp src/odometry_node.cpp src/team_config.cpp src/localization_node.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::map brigade::comm brigade::odometry brigade::localization)
