# The DDS transport (Cyclone DDS) is a later issue; it will be a second Transport in this module.
brigade_module(comm
  SOURCES src/in_process_network.cpp
  PUBLIC_DEPS brigade::core brigade::msgs)

brigade_test(comm_test SOURCES test/bus_test.cpp test/action_test.cpp test/compute_stage_test.cpp DEPS brigade::comm)
