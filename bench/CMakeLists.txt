find_package(benchmark REQUIRED)
add_executable(bench_chamfer bench_chamfer.cpp)
target_include_directories(bench_chamfer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_chamfer PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_chamfer PRIVATE lidar_completion_losses benchmark::benchmark
  ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES})
target_compile_options(bench_chamfer PRIVATE ${LC_WARNINGS})

add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE lidar_completion_sim benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_sim PRIVATE ${LC_WARNINGS})

add_executable(bench_model bench_model.cpp)
target_link_libraries(bench_model PRIVATE lidar_completion_model benchmark::benchmark)
target_compile_options(bench_model PRIVATE ${LC_WARNINGS})
target_compile_definitions(bench_model PRIVATE LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_mmd bench_mmd.cpp)
target_link_libraries(bench_mmd PRIVATE lidar_completion_sim lidar_completion_model CLI11::CLI11)
target_compile_options(bench_mmd PRIVATE ${LC_WARNINGS})

add_executable(ros_overhead_probe ros_overhead_probe.cpp)
target_link_libraries(ros_overhead_probe PRIVATE lidar_completion_ros CLI11::CLI11)
target_compile_options(ros_overhead_probe PRIVATE ${LC_WARNINGS})

add_executable(bench_train bench_train.cpp)
target_link_libraries(bench_train PRIVATE lidar_completion_train CLI11::CLI11)
target_compile_options(bench_train PRIVATE ${LC_WARNINGS})

add_executable(bench_segmentation bench_segmentation.cpp)
target_link_libraries(bench_segmentation PRIVATE lidar_completion_sim lidar_completion_pcl
  CLI11::CLI11)
target_compile_definitions(bench_segmentation PRIVATE LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_segmentation PRIVATE ${LC_WARNINGS})

# An experiment's probe, not a benchmark: the global feature fitted at test time (session 24,
# docs/RESULTS.md, "Fitting the global feature at test time").
add_executable(test_time_fit_probe test_time_fit_probe.cpp)
target_link_libraries(test_time_fit_probe PRIVATE lidar_completion_losses lidar_completion_model
  lidar_completion_sim CLI11::CLI11)
target_compile_options(test_time_fit_probe PRIVATE ${LC_WARNINGS})

add_executable(bench_bf16_products bench_bf16_products.cpp)
target_link_libraries(bench_bf16_products PRIVATE lidar_completion_model)
target_compile_options(bench_bf16_products PRIVATE ${LC_WARNINGS})
