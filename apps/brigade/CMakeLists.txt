find_package(TBB REQUIRED)
add_executable(brigade main.cpp eval_command.cpp map_command.cpp sim_command.cpp bench_command.cpp plan_command.cpp bt_command.cpp register_command.cpp map_build_command.cpp mapping_evaluation.cpp team_check.cpp number_list.cpp localize_command.cpp fire_command.cpp fire_bench_command.cpp prior_map_cache.cpp trial.cpp trial_command.cpp)
target_link_libraries(brigade PRIVATE brigade::core brigade::io brigade::map brigade::comm brigade::localization brigade::planning brigade::bt brigade::tasks brigade::sim brigade::odometry brigade::robot brigade::perception brigade::station
                                      CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_options(brigade PRIVATE ${BRIGADE_WARNINGS})
target_compile_definitions(brigade PRIVATE BRIGADE_VERSION="${PROJECT_VERSION}" BRIGADE_SHARED_DATA="${BRIGADE_SHARED_DATA}"
                                          BRIGADE_CACHE_DIR="${CMAKE_BINARY_DIR}/cache")
