brigade_module(station
  SOURCES src/station.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::comm)

brigade_test(station_test SOURCES test/station_test.cpp DEPS brigade::station)
