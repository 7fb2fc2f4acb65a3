# Integration tests: the program as users run it, and the build graph against DESIGN.md.

# The dependency direction of DESIGN.md section 2, checked on the targets' real link lists.
add_test(NAME module_graph
         COMMAND ${CMAKE_COMMAND} -DGRAPH=${CMAKE_BINARY_DIR}/module_graph.cmake
                 -DRULES=${CMAKE_CURRENT_SOURCE_DIR}/module_rules.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_module_graph.cmake)
set_tests_properties(module_graph PROPERTIES LABELS integration)

# brigade_cli_test(NAME EXIT code MATCH regex [REQUIRES data-file] ARGS ...)
# Runs the program; passes when the exit code and the combined output match.
function(brigade_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT;MATCH;REQUIRES" "ARGS" ${ARGN})
  if(ARG_REQUIRES AND NOT EXISTS "${BRIGADE_SHARED_DATA}/${ARG_REQUIRES}")
    add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} -E echo "skipped: ${BRIGADE_SHARED_DATA}/${ARG_REQUIRES} is absent")
    set_tests_properties(cli_${name} PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "skipped:")
    return()
  endif()
  # The arguments travel as one string joined by '|' (a ';' list would be split by add_test).
  string(REPLACE ";" "|" args "${ARG_ARGS}")
  add_test(NAME cli_${name}
           COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:brigade>" "-DARGS=${args}" -DEXPECT_EXIT=${ARG_EXIT}
                   "-DEXPECT_MATCH=${ARG_MATCH}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS integration)
endfunction()

set(D ${BRIGADE_SHARED_DATA})
set(K ${D}/eval/kitti00)
brigade_cli_test(version EXIT 0 MATCH "brigade [0-9]+\\.[0-9]+" ARGS --version)
brigade_cli_test(help EXIT 0 MATCH "eval.*map" ARGS --help)
brigade_cli_test(no_subcommand EXIT 106 MATCH "subcommand" ARGS)
# evo's figures for KITTI 00 / ORB-SLAM2 (data README), to 1e-3 relative or better.
brigade_cli_test(eval_ape_kitti00 EXIT 0 REQUIRES eval/kitti00/KITTI_00_ORB.txt
                 MATCH "\"rmse\": 1\\.3034"
                 ARGS eval ape --ref ${K}/KITTI_00_gt.txt --est ${K}/KITTI_00_ORB.txt --format kitti --align se3 --json)
brigade_cli_test(eval_rpe_kitti00 EXIT 0 REQUIRES eval/kitti00/KITTI_00_ORB.txt
                 MATCH "\"rmse\": 0\\.22626"
                 ARGS eval rpe --ref ${K}/KITTI_00_gt.txt --est ${K}/KITTI_00_ORB.txt --format kitti --delta 10 --json)
brigade_cli_test(eval_length_mismatch EXIT 1 REQUIRES eval/kitti00/KITTI_00_ORB.txt
                 MATCH "brigade: error: .*KITTI_00_gt.txt: line 1: 12 values, a TUM line has 8"
                 ARGS eval ape --ref ${K}/KITTI_00_gt.txt --est ${K}/KITTI_00_ORB.txt --format tum)
brigade_cli_test(eval_missing_file EXIT 105 MATCH "does not exist"
                 ARGS eval ape --ref /nonexistent.txt --est /nonexistent.txt)
brigade_cli_test(map_info_arena EXIT 0 REQUIRES maps/mbzirc_challenge3.bt
                 MATCH "\"occupied_cells\": 148633"
                 ARGS map info --map ${D}/maps/mbzirc_challenge3.bt --json)
brigade_cli_test(map_info_not_a_map EXIT 1 REQUIRES eval/kitti00/KITTI_00_gt.txt
                 MATCH "KITTI_00_gt.txt: not an OctoMap binary tree"
                 ARGS map info --map ${K}/KITTI_00_gt.txt)
# The real OS-1 scan in the real indoor map (data README: about x 2.6, y 1.4, z 1.1, yaw 0.19),
# from a guess 1 m and 0.3 rad off and by a global search of the README's box (the tolerances
# are asserted in localization_test; these check the program end to end).
set(LOC_REAL --map ${D}/maps/amcl3d_indoor.bt --scan ${D}/scans/amcl3d_scan_posearray.bin --json)
brigade_cli_test(localize_real_guess EXIT 0 REQUIRES scans/amcl3d_scan_posearray.bin
                 MATCH "\"x\": 2\\.[5-6][0-9]*,\n *\"y\": 1\\.[3-4][0-9]*,\n *\"yaw\": 0\\.(1[5-9]|2[0-3])"
                 ARGS localize ${LOC_REAL} --init 3.4,0.8,1.1,0.49)
brigade_cli_test(localize_real_global EXIT 0 REQUIRES scans/amcl3d_scan_posearray.bin
                 MATCH "\"x\": 2\\.[5-6][0-9]*,\n *\"y\": 1\\.[3-4][0-9]*,\n *\"yaw\": 0\\.(1[5-9]|2[0-3])"
                 ARGS localize ${LOC_REAL} --global --box 0,0,0,3,3,3)
brigade_cli_test(localize_needs_a_start EXIT 1 REQUIRES scans/amcl3d_scan_posearray.bin
                 MATCH "brigade: error: localize: give --init x,y,z,yaw or --global"
                 ARGS localize ${LOC_REAL})
brigade_cli_test(localize_bad_init EXIT 1 REQUIRES scans/amcl3d_scan_posearray.bin
                 MATCH "brigade: error: --init: expected x,y,z,yaw"
                 ARGS localize ${LOC_REAL} --init 1,2,3)
brigade_cli_test(localize_not_a_scan EXIT 1 REQUIRES maps/amcl3d_indoor.bt
                 MATCH "brigade: error: --scan .*KITTI_00_gt.txt: expected a .pcd, .ply or PoseArray .bin scan"
                 ARGS localize --map ${D}/maps/amcl3d_indoor.bt --scan ${K}/KITTI_00_gt.txt --init 0,0,0,0)
# A short flight (the full figures: docs/localization.md): converged all along, never lost.
brigade_cli_test(bench_localization_short EXIT 0 MATCH "\"lost_count\": 0,.*\"rmse_pos_m\": 0\\.[01][0-9]*,"
                 ARGS bench localization --scenario ${CMAKE_SOURCE_DIR}/scenarios/mbzirc2020_c3/default.yaml
                      --seconds 30 --json)
brigade_cli_test(bench_localization_ugv_short EXIT 0 MATCH "\"lost_count\": 0,.*\"rmse_pos_m\": 0\\.0[0-9]*,"
                 ARGS bench localization --scenario ${CMAKE_SOURCE_DIR}/scenarios/mbzirc2020_c3/default.yaml
                      --robot siar --sensors lidar,yaw --seconds 20 --json)
brigade_cli_test(bench_localization_loam_short EXIT 0 MATCH "\"lost_count\": 0,.*\"odometry\": \"loam\""
                 ARGS bench localization --scenario ${CMAKE_SOURCE_DIR}/scenarios/mbzirc2020_c3/default.yaml
                      --odometry loam --seconds 10 --json)
brigade_cli_test(map_truth_default EXIT 0 MATCH "\"compass_offset_rad\": -0\\.03,.*\"occupied_cells\": [0-9]+"
                 ARGS map truth --scenario ${CMAKE_SOURCE_DIR}/scenarios/mbzirc2020_c3/default.yaml
                      --out ${CMAKE_CURRENT_BINARY_DIR}/map_truth_default --json)

set(S ${CMAKE_SOURCE_DIR}/scenarios/mbzirc2020_c3)
brigade_cli_test(sim_default_short EXIT 0 MATCH "\"collisions\": \\[\\]"
                 ARGS sim --scenario ${S}/default.yaml --seconds 5 --json)
# 40 s: the first UAV is up and its front camera has a facade fire in view.
brigade_cli_test(sim_sees_fires EXIT 0 MATCH "\"fires_visible\": [1-8],"
                 ARGS sim --scenario ${S}/default.yaml --seconds 40 --json)
brigade_cli_test(sim_missing_scenario EXIT 105 MATCH "does not exist" ARGS sim --scenario /nonexistent.yaml)
brigade_cli_test(sim_bad_scenario EXIT 1 MATCH "arena.yaml: line 9: key 'bounds_min': unknown key"
                 ARGS sim --scenario ${S}/arena.yaml --seconds 1)

# Planning on the real arena map and the Moving AI benchmarks.
set(ARENA_BT maps/mbzirc_challenge3.bt)
brigade_cli_test(plan_arena_plain EXIT 0 REQUIRES ${ARENA_BT} MATCH "\"found\": true"
                 ARGS plan --map ${D}/${ARENA_BT} --from -20,-10,3 --to 25,15,12 --json)
brigade_cli_test(plan_arena_ugv_2d EXIT 0 REQUIRES ${ARENA_BT} MATCH "\"found\": true"
                 ARGS plan --map ${D}/${ARENA_BT} --dim 2 --from -3,-4 --to -6,3 --inflation 0.4 --cw 0.15 --los 1.5 --json)
brigade_cli_test(plan_arena_sealed_goal EXIT 4 REQUIRES ${ARENA_BT} MATCH "lies in a free region the start .* cannot reach"
                 ARGS plan --map ${D}/${ARENA_BT} --from -20,-10,3 --to 5,5,3)
brigade_cli_test(plan_bad_point EXIT 1 MATCH "--from: 'a' is not a number"
                 ARGS plan --map ${S}/default.yaml --from 1,a --to 1,2,3)
brigade_cli_test(plan_2d_point_in_3d EXIT 1 MATCH "a 3D plan needs x,y,z"
                 ARGS plan --map ${S}/default.yaml --from 1,2 --to 1,2,3)
brigade_cli_test(bench_planner_arena_map EXIT 0 REQUIRES planning/movingai2d/arena.map.scen MATCH "\"invalid\": 0,"
                 ARGS bench planner --scen ${D}/planning/movingai2d/arena.map.scen --json)
brigade_cli_test(bench_planner_anya EXIT 0 REQUIRES planning/anyangle/AR0500SR.map.scen MATCH "\"mean_ratio_to_anya\": 1\\.00"
                 ARGS bench planner --scen ${D}/planning/anyangle/AR0500SR.map.scen --anya ${D}/planning/anyangle/anya_AR0500SR_result.csv --json)
brigade_cli_test(bench_planner3d_simple EXIT 0 REQUIRES planning/movingai3d/Simple.3dmap.3dscen MATCH "\"invalid\": 0,"
                 ARGS bench planner3d --scen ${D}/planning/movingai3d/Simple.3dmap.3dscen --limit 100 --json)
brigade_cli_test(bench_planner_bad_scen EXIT 1 MATCH "expected a file ending in '.scen'"
                 ARGS bench planner --scen ${S}/default.yaml)
add_test(NAME bench_planner_arena_table COMMAND brigade bench planner-arena --json)
set_tests_properties(bench_planner_arena_table PROPERTIES LABELS bench)

# The simulator's speed figure (issue: realtime_factor >= 10 with the full team): a benchmark, not
# a timed test, so it only prints.
add_test(NAME bench_sim_default COMMAND brigade sim --scenario ${S}/default.yaml --seconds 120 --json)
set_tests_properties(bench_sim_default PROPERTIES LABELS bench)

# brigade fire detect: the blobs of one radiometric image (FLAME 3), and its errors.
set(FLAME3_TIFF thermal/flame3/tiff/willamette_00001.tiff)
brigade_cli_test(fire_detect_flame3 EXIT 0 REQUIRES ${FLAME3_TIFF} MATCH "\"area\": 4687,"
                 ARGS fire detect --tiff ${D}/${FLAME3_TIFF} --threshold 100 --json)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/thermal_front_320.yaml "cameras:\n  - camera: front\n")
brigade_cli_test(fire_detect_size_mismatch EXIT 1 REQUIRES ${FLAME3_TIFF}
                 MATCH "image is 640 x 512 but camera 'front' is calibrated for 320 x 240"
                 ARGS fire detect --tiff ${D}/${FLAME3_TIFF} --calibration ${CMAKE_CURRENT_BINARY_DIR}/thermal_front_320.yaml)
brigade_cli_test(fire_detect_missing_calibration EXIT 1 REQUIRES ${FLAME3_TIFF} MATCH "no thermal calibration for camera 'nadir'"
                 ARGS fire detect --tiff ${D}/${FLAME3_TIFF} --calibration ${CMAKE_CURRENT_BINARY_DIR}/thermal_front_320.yaml --camera nadir)
brigade_cli_test(fire_detect_not_tiff EXIT 1 REQUIRES thermal/flame3/labels/willamette_00001.png MATCH "cannot open as TIFF"
                 ARGS fire detect --tiff ${D}/thermal/flame3/labels/willamette_00001.png)

brigade_test(local_planner_in_sim_test SOURCES local_planner_in_sim_test.cpp DEPS brigade::sim brigade::planning LABELS integration)
if(TARGET local_planner_in_sim_test)
  target_compile_definitions(local_planner_in_sim_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# brigade bt: the paper's missions validate; Nav2's trees load with their model; the docking
# example is rejected as BT.CPP 4.10 rejects it; bad trees exit 1 naming file, line and node.
set(MISSIONS ${CMAKE_SOURCE_DIR}/scenarios/mbzirc2020_c3/missions)
# 8 trees: the robot's own, common.xml's 4 and the 3 re-tasking trees of offered.xml.
foreach(robot m600 m210 siar m210_2 m600_grand)
  brigade_cli_test(bt_validate_mission_${robot} EXIT 0 MATCH "valid: 8 trees" ARGS bt validate ${MISSIONS}/${robot}.xml)
endforeach()
brigade_cli_test(bt_validate_nav2_route_graph EXIT 0 REQUIRES bt/nav2/nav2_tree_nodes.xml MATCH "valid.: true"
                 ARGS bt validate ${D}/bt/nav2/navigate_on_route_graph_w_recovery.xml --model ${D}/bt/nav2/nav2_tree_nodes.xml --json)
brigade_cli_test(bt_validate_nav2_docking EXIT 1 REQUIRES bt/nav2/docking_application_example.xml
                 MATCH "docking_application_example.xml:22: Node not recognized: inverter"
                 ARGS bt validate ${D}/bt/nav2/docking_application_example.xml --model ${D}/bt/nav2/nav2_tree_nodes.xml)
brigade_cli_test(bt_validate_missing_model EXIT 1 REQUIRES bt/nav2/follow_point.xml MATCH "follow_point.xml:[0-9]+: Node not recognized"
                 ARGS bt validate ${D}/bt/nav2/follow_point.xml)
brigade_cli_test(bt_validate_no_file EXIT 1 MATCH "nowhere.xml: cannot open the file" ARGS bt validate nowhere.xml)
brigade_cli_test(bt_nodes EXIT 0 MATCH "<Condition ID=\"WaitForStart\"/>" ARGS bt nodes)

brigade_test(odometry_in_sim_test SOURCES odometry_in_sim_test.cpp DEPS brigade::sim brigade::robot LABELS integration)
if(TARGET odometry_in_sim_test)
  target_compile_definitions(odometry_in_sim_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
brigade_test(fire_perception_in_sim_test SOURCES fire_perception_in_sim_test.cpp DEPS brigade::sim brigade::perception LABELS integration)
if(TARGET fire_perception_in_sim_test)
  target_compile_definitions(fire_perception_in_sim_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
brigade_test(odometry_kinematic_test SOURCES odometry_kinematic_test.cpp DEPS brigade::sim brigade::odometry LABELS integration)
if(TARGET odometry_kinematic_test)
  target_compile_definitions(odometry_kinematic_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
brigade_test(map_build_test SOURCES map_build_test.cpp DEPS brigade::map brigade::io nlohmann_json::nlohmann_json LABELS integration)
if(TARGET map_build_test)
  target_compile_definitions(map_build_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BRIGADE_PROGRAM="$<TARGET_FILE:brigade>")
  add_dependencies(map_build_test brigade)
endif()
brigade_test(localization_in_sim_test SOURCES localization_in_sim_test.cpp DEPS brigade::sim brigade::robot LABELS integration)
if(TARGET localization_in_sim_test)
  target_compile_definitions(localization_in_sim_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
brigade_test(missions_test SOURCES missions_test.cpp DEPS brigade::tasks LABELS integration)
if(TARGET missions_test)
  target_compile_definitions(missions_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_script.xml "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\">\n<Sequence>\n<Script code=\"x := (1 +\"/>\n</Sequence>\n</BehaviorTree>\n</root>\n")
brigade_cli_test(bt_validate_bad_script EXIT 1 MATCH "bad_script.xml:4: <Script>: Expected operand" ARGS bt validate ${CMAKE_CURRENT_BINARY_DIR}/bad_script.xml)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_xml.xml "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\">\n<Sequence>\n</BehaviorTree>\n")
brigade_cli_test(bt_validate_bad_xml EXIT 1 MATCH "bad_xml.xml:[0-9]+: Error parsing the XML" ARGS bt validate ${CMAKE_CURRENT_BINARY_DIR}/bad_xml.xml)

# brigade trial refuses bad input before any simulation, naming the file and what is wrong.
set(TD ${CMAKE_CURRENT_SOURCE_DIR}/data/trial)
brigade_cli_test(trial_missing_mission EXIT 1 MATCH "missing_mission.team.yaml: robot 'm600': mission file .*no_such_mission.xml does not exist"
                 ARGS trial --scenario ${S}/trial1.yaml --team ${TD}/missing_mission.team.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/trial_bad)
brigade_cli_test(trial_shared_landing_zone EXIT 1 MATCH "shared_landing_zone.team.yaml: robots 'm600' and 'siar' share a landing zone"
                 ARGS trial --scenario ${S}/trial1.yaml --team ${TD}/shared_landing_zone.team.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/trial_bad)
brigade_cli_test(trial_unknown_profile EXIT 1 MATCH "m700.yaml"
                 ARGS trial --scenario ${TD}/unknown_profile.yaml --team ${S}/trial1.team.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/trial_bad)
brigade_test(trial_test SOURCES trial_test.cpp DEPS nlohmann_json::nlohmann_json LABELS integration)
if(TARGET trial_test)
  target_compile_definitions(trial_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BRIGADE_PROGRAM="$<TARGET_FILE:brigade>")
  add_dependencies(trial_test brigade)
endif()
brigade_test(retask_test SOURCES retask_test.cpp DEPS nlohmann_json::nlohmann_json LABELS integration)
if(TARGET retask_test)
  target_compile_definitions(retask_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BRIGADE_PROGRAM="$<TARGET_FILE:brigade>")
  add_dependencies(retask_test brigade)
endif()
brigade_test(readiness_test SOURCES readiness_test.cpp DEPS brigade::sim brigade::robot LABELS integration)
if(TARGET readiness_test)
  target_compile_definitions(readiness_test PRIVATE BRIGADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
