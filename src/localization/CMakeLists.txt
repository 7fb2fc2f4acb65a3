find_package(TBB REQUIRED)

brigade_module(localization
  SOURCES src/localizer.cpp src/scan_localization.cpp
  PUBLIC_DEPS brigade::core brigade::msgs brigade::map
  PRIVATE_DEPS TBB::tbb)

brigade_test(localization_test SOURCES test/localizer_test.cpp test/real_data_test.cpp DEPS brigade::localization)

brigade_benchmark(localization_bench SOURCES bench/localizer_bench.cpp DEPS brigade::localization)
