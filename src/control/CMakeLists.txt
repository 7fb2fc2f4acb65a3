brigade_module(control
  SOURCES src/pure_pursuit.cpp src/uav_tracker.cpp src/pi_servo.cpp src/gust_estimator.cpp
  PUBLIC_DEPS brigade::core brigade::msgs)

brigade_test(control_test SOURCES test/tracker_test.cpp test/pi_servo_test.cpp test/gust_estimator_test.cpp DEPS brigade::control)
brigade_benchmark(control_bench SOURCES bench/tracker_bench.cpp DEPS brigade::control)
