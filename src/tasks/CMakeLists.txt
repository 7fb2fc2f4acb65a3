brigade_module(tasks
  SOURCES src/task_nodes.cpp src/motion_tasks.cpp src/mission_executor.cpp src/fire_tasks.cpp src/extinguish_behaviours.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::comm brigade::planning brigade::control brigade::bt
  PRIVATE_DEPS fmt::fmt)

brigade_test(tasks_test SOURCES test/tasks_test.cpp test/fire_tasks_test.cpp test/extinguish_test.cpp DEPS brigade::tasks brigade::map)
brigade_test(motion_tasks_test SOURCES test/motion_tasks_test.cpp DEPS brigade::tasks brigade::map)
