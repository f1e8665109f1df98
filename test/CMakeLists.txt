find_package(GTest REQUIRED)
set(LC_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared data folder (real scans, sensor calibration)")

function(lc_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${LC_TEST_LIBS})
  target_compile_options(${name} PRIVATE ${LC_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    LC_SHARED_DATA_DIR="${LC_SHARED_DATA_DIR}"
    LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LC_TOOL="$<TARGET_FILE:lidar_completion_cli>")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

set(LC_TEST_LIBS lidar_completion_core)
lc_add_gtest(test_nearest_neighbor test_nearest_neighbor.cpp)
lc_add_gtest(test_metrics_io test_metrics_io.cpp)
target_include_directories(test_metrics_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(test_metrics_io PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})

set(LC_TEST_LIBS lidar_completion_losses yaml-cpp)
lc_add_gtest(test_losses test_losses.cpp)
lc_add_gtest(test_distillation test_distillation.cpp)

set(LC_TEST_LIBS nlohmann_json::nlohmann_json lidar_completion_losses yaml-cpp)
lc_add_gtest(test_cli test_cli.cpp)
add_dependencies(test_cli lidar_completion_cli)

set(LC_TEST_LIBS lidar_completion_sim nlohmann_json::nlohmann_json)
lc_add_gtest(test_sim test_sim.cpp)

set(LC_TEST_LIBS lidar_completion_rosbag)
lc_add_gtest(test_drive_bag test_drive_bag.cpp)
lc_add_gtest(test_kitti test_kitti.cpp)
