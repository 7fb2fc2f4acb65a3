find_package(tinyxml2 REQUIRED)
find_package(cppzmq REQUIRED)

brigade_module(bt
  SOURCES src/status.cpp src/value.cpp src/blackboard.cpp src/ports.cpp src/script.cpp src/tree_node.cpp
          src/control_nodes.cpp src/decorator_nodes.cpp src/leaf_nodes.cpp src/factory.cpp src/file_logger.cpp src/console_logger.cpp src/groot2_publisher.cpp
  PUBLIC_DEPS brigade::core Eigen3::Eigen
  PRIVATE_DEPS tinyxml2::tinyxml2 fmt::fmt cppzmq nlohmann_json::nlohmann_json Threads::Threads)

brigade_test(bt_test
  SOURCES test/smoke_test.cpp test/control_nodes_test.cpp test/decorator_nodes_test.cpp test/script_test.cpp test/xml_loader_test.cpp test/logger_test.cpp test/groot2_test.cpp test/btcpp_semantics_test.cpp
  DEPS brigade::bt cppzmq nlohmann_json::nlohmann_json)

brigade_benchmark(bt_bench SOURCES bench/bt_bench.cpp DEPS brigade::bt)
brigade_fuzzer(fuzz_bt_xml SOURCES fuzz/fuzz_bt_xml.cpp DEPS brigade::bt SECONDS 60)
brigade_fuzzer(fuzz_bt_script SOURCES fuzz/fuzz_bt_script.cpp DEPS brigade::bt SECONDS 60)
