brigade_module(msgs PUBLIC_DEPS brigade::core)

brigade_test(msgs_test SOURCES test/msgs_test.cpp DEPS brigade::msgs)
