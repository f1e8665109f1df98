find_package(GTest REQUIRED)
set(LC_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared data folder (real scans, sensor calibration)")

function(lc_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${LC_TEST_LIBS})
  target_compile_options(${name} PRIVATE ${LC_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    LC_SHARED_DATA_DIR="${LC_SHARED_DATA_DIR}"
    LC_REAL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/real"
    LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LC_TOOL="$<TARGET_FILE:lidar_completion_cli>")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# One test program per unit (docs/CONTRIBUTING.md): test_<unit>.cpp tests src/*/<unit>.cpp.
set(LC_TEST_LIBS lidar_completion_core)
lc_add_gtest(test_nearest_neighbor test_nearest_neighbor.cpp)
lc_add_gtest(test_worker_pool test_worker_pool.cpp)
lc_add_gtest(test_sampling test_sampling.cpp)
lc_add_gtest(test_sha256 test_sha256.cpp)
lc_add_gtest(test_parse_number test_parse_number.cpp)
lc_add_gtest(test_metrics test_metrics.cpp)
lc_add_gtest(test_reference_bank test_reference_bank.cpp)
lc_add_gtest(test_surface_projection test_surface_projection.cpp)
lc_add_gtest(test_point_support test_point_support.cpp)
lc_add_gtest(test_track_accumulator test_track_accumulator.cpp)
lc_add_gtest(test_box_tracker test_box_tracker.cpp)
lc_add_gtest(test_io test_io.cpp)
target_include_directories(test_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(test_io PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})

set(LC_TEST_LIBS lidar_completion_losses yaml-cpp)
lc_add_gtest(test_losses test_losses.cpp)
lc_add_gtest(test_distillation test_distillation.cpp)
lc_add_gtest(test_repulsion test_repulsion.cpp)

set(LC_TEST_LIBS nlohmann_json::nlohmann_json lidar_completion_losses yaml-cpp)
lc_add_gtest(test_cli test_cli.cpp)
add_dependencies(test_cli lidar_completion_cli)

set(LC_TEST_LIBS lidar_completion_sim nlohmann_json::nlohmann_json)
lc_add_gtest(test_sim test_sim.cpp)
set(LC_TEST_LIBS lidar_completion_sim lidar_completion_pcl)
lc_add_gtest(test_segmentation test_segmentation.cpp)
lc_add_gtest(test_vehicle_box test_vehicle_box.cpp)

set(LC_TEST_LIBS lidar_completion_rosbag)
lc_add_gtest(test_drive_bag test_drive_bag.cpp)
lc_add_gtest(test_kitti test_kitti.cpp)
set(LC_TEST_LIBS lidar_completion_pcl lidar_completion_ros)
lc_add_gtest(test_pcl test_pcl.cpp)
set(LC_TEST_LIBS lidar_completion_ros)
lc_add_gtest(test_cloud_conversion test_cloud_conversion.cpp)

# --- rostests: real nodelets in a real manager, fed by a bag made at build time ---------------
set(LC_TEST_BAG ${CMAKE_BINARY_DIR}/test_data/drive_opencity.bag)
add_custom_command(OUTPUT ${LC_TEST_BAG}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/test_data
  COMMAND $<TARGET_FILE:lidar_completion_cli> simulate-drive --source opencity --split train --split val
          --split test --frames 30 --seed 3 --threads 2 --out ${LC_TEST_BAG} > /dev/null
  DEPENDS lidar_completion_cli ${PROJECT_SOURCE_DIR}/config/meshes.yaml
  COMMENT "Simulating the test drive bag")
# A small MMD bank (the opencity cars, 2,048 points each) for the node's MMD and reconfigure checks.
set(LC_TEST_BANK ${CMAKE_BINARY_DIR}/test_data/bank)
add_custom_command(OUTPUT ${LC_TEST_BANK}/index.json
  COMMAND $<TARGET_FILE:lidar_completion_cli> dataset --source opencity --views-per-mesh 1
          --complete-points 2048 --seed 2 --threads 2 --out ${LC_TEST_BANK} > /dev/null
  DEPENDS lidar_completion_cli ${PROJECT_SOURCE_DIR}/config/meshes.yaml
  COMMENT "Simulating the test MMD bank")
add_custom_target(lc_test_data ALL DEPENDS ${LC_TEST_BAG} ${LC_TEST_BANK}/index.json)

add_executable(test_segmenters_node test_segmenters_node.cpp)
target_link_libraries(test_segmenters_node PRIVATE lidar_completion_ros GTest::gtest)
add_dependencies(test_segmenters_node lc_test_data)
add_rostest(segmenters.test ARGS bag:=${LC_TEST_BAG} DEPENDENCIES test_segmenters_node segmenter_node
  lidar_completion_ros)
add_executable(test_completion_node test_completion_node.cpp)
target_link_libraries(test_completion_node PRIVATE lidar_completion_ros GTest::gtest)
add_dependencies(test_completion_node lc_test_data)
add_rostest(completion.test ARGS bag:=${LC_TEST_BAG} bank:=${LC_TEST_BANK}/train/complete
  DEPENDENCIES test_completion_node lidar_completion_ros)
add_rostest(completion_clusters.test ARGS bag:=${LC_TEST_BAG}
  DEPENDENCIES test_completion_node lidar_completion_ros segmenter_node)
add_rostest(completion_bad_input.test ARGS bank:=${LC_TEST_BANK}/train/complete
  DEPENDENCIES test_completion_node completion_node)
add_rostest(completion_abuse.test ARGS bank:=${LC_TEST_BANK}/train/complete
  DEPENDENCIES test_completion_node lidar_completion_ros)

find_package(roslaunch REQUIRED)
foreach(launch_file segmentation.launch completion.launch robot.launch)
  roslaunch_add_file_check(${PROJECT_SOURCE_DIR}/launch/${launch_file})
endforeach()
roslaunch_add_file_check(${PROJECT_SOURCE_DIR}/launch/kitti_replay.launch bag:=${LC_TEST_BAG})

set(LC_TEST_LIBS lidar_completion_model yaml-cpp)
lc_add_gtest(test_model test_model.cpp)
lc_add_gtest(test_pipeline test_pipeline.cpp)

set(LC_TEST_LIBS lidar_completion_train)
lc_add_gtest(test_train test_train.cpp)
lc_add_gtest(test_distributed test_distributed.cpp)
add_dependencies(test_distributed lidar_completion_cli)

# The paired statistics of the experiments (scripts/paired_stats.py, summarize_experiment.py), on
# synthetic numbers.
add_test(NAME test_paired_stats COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_paired_stats.py)
add_test(NAME test_summarize_experiment
  COMMAND ${CMAKE_COMMAND} -E env LIDAR_COMPLETION_CLI=$<TARGET_FILE:lidar_completion_cli>
          /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_summarize_experiment.py)
# The nearest-training-car oracle of docs/RESULTS.md, through the CLI's metrics on tiny clouds.
add_test(NAME test_nearest_training_car
  COMMAND ${CMAKE_COMMAND} -E env LIDAR_COMPLETION_CLI=$<TARGET_FILE:lidar_completion_cli>
          /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_nearest_training_car.py)

# What the cluster boxes cost the completion (segment-eval --model, scripts/box_cost.py).
add_test(NAME test_box_cost
  COMMAND ${CMAKE_COMMAND} -E env LIDAR_COMPLETION_CLI=$<TARGET_FILE:lidar_completion_cli>
          /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_box_cost.py)

# What a track's accumulated sweeps give (scripts/track_gain.py), on hand-made records.
add_test(NAME test_track_gain COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_track_gain.py)

# Shipping a run (scripts/ship_model) into a scratch package root: a fine-tune's lineage kept.
add_test(NAME test_ship_model COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ship_model.py)

# The evaluation sets of the shipping rules (scripts/eval_sets), on a one-view-per-mesh set.
add_test(NAME test_eval_sets
  COMMAND ${CMAKE_COMMAND} -E env LIDAR_COMPLETION_CLI=$<TARGET_FILE:lidar_completion_cli>
          /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_sets.py)

# Every C++ file follows .clang-format (scripts/check_format --fix formats them).
add_test(NAME test_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format)

# The fuzz targets' seed corpora and every input a fuzzing run crashed on (test/fuzz/), replayed
# through the same targets in the normal build; scripts/fuzz runs the targets under libFuzzer.
add_executable(fuzz_replay fuzz/fuzz_replay.cpp fuzz/fuzz_targets.cpp)
target_link_libraries(fuzz_replay PRIVATE lidar_completion_sim lidar_completion_model
  lidar_completion_ros lidar_completion_train yaml-cpp)
add_test(NAME test_fuzz_regressions COMMAND fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
