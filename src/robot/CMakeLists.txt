brigade_module(robot
  SOURCES src/onboard_config.cpp src/odometry_node.cpp src/team_config.cpp src/localization_node.cpp src/bus_platform.cpp src/bus_extinguisher.cpp src/separation_guard.cpp src/onboard_stack.cpp src/map_pose_history.cpp
    src/jet_model.cpp src/fire_perception_node.cpp src/fire_offer_responder.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::map brigade::comm brigade::control brigade::odometry brigade::localization brigade::tasks brigade::perception)

brigade_test(robot_fire_test SOURCES test/jet_model_test.cpp test/fire_perception_node_test.cpp DEPS brigade::robot)
target_compile_definitions(robot_fire_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

brigade_test(robot_retask_test SOURCES test/fire_offer_responder_test.cpp test/guard_test.cpp DEPS brigade::robot)
target_compile_definitions(robot_retask_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
