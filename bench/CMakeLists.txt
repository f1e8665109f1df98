find_package(benchmark REQUIRED)
add_executable(bench_chamfer bench_chamfer.cpp)
target_include_directories(bench_chamfer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_chamfer PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_chamfer PRIVATE lidar_completion_losses benchmark::benchmark
  ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES})
target_compile_options(bench_chamfer PRIVATE ${LC_WARNINGS})
