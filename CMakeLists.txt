cmake_minimum_required(VERSION 3.16)
project(lidar_completion VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(LC_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

option(LC_BUILD_TESTS "Build the gtest suites" ON)
option(LC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer for every target of this package (SANITIZE=1
# scripts/test builds with it in build-sanitize/). Debian's libraries (libtorch, roscpp) stay
# uninstrumented; UBSan findings stop the program.
option(LC_SANITIZE "Build with ASan and UBSan" OFF)
if(LC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies ---------------------------------------------------------------------------
# Debian's catkin runs its generators with python3 and needs catkin_pkg: a python3 found first on
# PATH (pyenv, venv) usually lacks it, so default to the system interpreter.
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python used by catkin")
endif()
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs sensor_msgs geometry_msgs
  roscpp rosbag tf2_msgs nodelet pluginlib message_filters rostest tf2_ros tf2_eigen
  diagnostic_updater diagnostic_msgs dynamic_reconfigure)
find_package(Eigen3 REQUIRED)
# PCL: the interop library lidar_completion_pcl (our clouds <-> pcl::PointCloud, PointCloud2
# through pcl_conversions), tests (our PCD reader on PCL-written files; SACSegmentation and
# EuclideanClusterExtraction as the segmenter's reference) and benchmarks (KdTreeFLANN, PCL's
# segmentation). Debian's VTK, pulled in by PCL io, exports a target that links MPI::MPI_C:
# define it first.
find_package(MPI QUIET COMPONENTS C)
find_package(PCL REQUIRED COMPONENTS common io kdtree search sample_consensus segmentation)
find_package(Torch REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

add_message_files(FILES SegmentedObject.msg SegmentedObjectArray.msg TrackedObject.msg
  TrackedObjectArray.msg CompletionQuality.msg CompletedObject.msg CompletedObjectArray.msg CompletionDiagnostics.msg)
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs)
# The quality gate at run time: lidar_completion/CompletionConfig.h
generate_dynamic_reconfigure_options(cfg/Completion.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES lidar_completion_core lidar_completion_tensor lidar_completion_losses lidar_completion_model lidar_completion_train
    lidar_completion_sim lidar_completion_rosbag
    lidar_completion_ros lidar_completion_pcl
  CATKIN_DEPENDS message_runtime std_msgs sensor_msgs geometry_msgs roscpp rosbag tf2_msgs nodelet
    pluginlib message_filters tf2_ros diagnostic_updater diagnostic_msgs dynamic_reconfigure)

# --- core: geometry, nearest neighbours, metrics, I/O (no ROS, no torch) --------------------
add_library(lidar_completion_core
  src/core/box_tracker.cpp
  src/core/canonical_frame.cpp
  src/core/folder_lock.cpp
  src/core/gnuplot.cpp
  src/core/io.cpp
  src/core/metrics.cpp
  src/core/nearest_neighbor.cpp
  src/core/parallel.cpp
  src/core/parse_number.cpp
  src/core/point_cloud.cpp
  src/core/point_support.cpp
  src/core/reference_bank.cpp
  src/core/sampling.cpp
  src/core/segmentation.cpp
  src/core/sha256.cpp
  src/core/surface_projection.cpp
  src/core/track_accumulator.cpp
  src/core/vehicle_box.cpp)
target_include_directories(lidar_completion_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(lidar_completion_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR})
target_link_libraries(lidar_completion_core PUBLIC Threads::Threads)
target_compile_options(lidar_completion_core PRIVATE ${LC_WARNINGS})

# --- tensor: PointCloud <-> tensor conversion, shared by every libtorch layer -----------------
add_library(lidar_completion_tensor src/tensor/cloud_tensor.cpp)
target_include_directories(lidar_completion_tensor SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(lidar_completion_tensor PUBLIC lidar_completion_core ${TORCH_LIBRARIES})
target_compile_options(lidar_completion_tensor PRIVATE ${LC_WARNINGS})

# --- losses: differentiable Chamfer family, registry, distillation (libtorch) ---------------
add_library(lidar_completion_losses
  src/losses/chamfer_torch.cpp
  src/losses/densities.cpp
  src/losses/losses.cpp
  src/losses/registry.cpp
  src/losses/repulsion.cpp
  src/losses/low_band.cpp
  src/losses/distillation.cpp)
target_include_directories(lidar_completion_losses SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(lidar_completion_losses PUBLIC lidar_completion_tensor ${TORCH_LIBRARIES}
  PRIVATE yaml-cpp)
target_compile_options(lidar_completion_losses PRIVATE ${LC_WARNINGS})

# --- model: networks, manifests, the Completer (native and TorchScript) ---------------------
add_library(lidar_completion_model
  src/model/completer.cpp
  src/model/manifest.cpp
  src/model/networks.cpp
  src/model/pipeline.cpp
  src/model/segment_max.cpp)
target_include_directories(lidar_completion_model SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(lidar_completion_model PUBLIC lidar_completion_tensor ${TORCH_LIBRARIES}
  PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
target_compile_options(lidar_completion_model PRIVATE ${LC_WARNINGS})

# --- sim: car meshes, LiDAR simulator, scenes, data sets (Embree, assimp) -----------------
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
add_library(lidar_completion_sim
  src/sim/augmentation.cpp
  src/sim/dataset.cpp
  src/sim/drive.cpp
  src/sim/kitti.cpp
  src/sim/lidar.cpp
  src/sim/mesh.cpp
  src/sim/mesh_library.cpp
  src/sim/odometry.cpp
  src/sim/scene.cpp
  src/sim/segmenter_evaluation.cpp
  src/sim/visible_surface.cpp)
target_link_libraries(lidar_completion_sim PUBLIC lidar_completion_core
  PRIVATE embree assimp yaml-cpp nlohmann_json::nlohmann_json tinyxml2)
target_compile_options(lidar_completion_sim PRIVATE ${LC_WARNINGS})

# --- train: trainer (and, later, the evaluator) ----------------------------------------------
add_library(lidar_completion_train src/train/batching.cpp src/train/checkpoint.cpp
  src/train/data_parallel.cpp src/train/evaluator.cpp
  src/train/train_config.cpp
  src/train/trainer.cpp src/train/weight_average.cpp)
target_link_libraries(lidar_completion_train PUBLIC lidar_completion_losses lidar_completion_model lidar_completion_sim
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(lidar_completion_train PRIVATE ${LC_WARNINGS})
# libtorch's c10d with Gloo (libgloo-dev headers; the symbols are in libtorch_cpu): data-parallel
# training across processes and machines.
target_compile_definitions(lidar_completion_train PRIVATE USE_C10D_GLOO)

# --- rosbag writing for the data tools (the only ROS code the CLI links) ----------------------
add_library(lidar_completion_rosbag src/ros/drive_bag.cpp)
target_include_directories(lidar_completion_rosbag SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_include_directories(lidar_completion_rosbag PUBLIC ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(lidar_completion_rosbag PUBLIC lidar_completion_sim lidar_completion_ros ${catkin_LIBRARIES})
add_dependencies(lidar_completion_rosbag ${PROJECT_NAME}_generate_messages_cpp)
target_compile_options(lidar_completion_rosbag PRIVATE ${LC_WARNINGS})

# --- ROS layer: conversion, segmenter nodelets and nodes ------------------------------------
add_library(lidar_completion_ros
  src/ros/cloud_conversion.cpp
  src/ros/completion_node.cpp
  src/ros/completion_nodelet.cpp
  src/ros/segmenters.cpp
  src/ros/segmenter_nodelets.cpp
  src/ros/subscriber_drops.cpp)
target_include_directories(lidar_completion_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_include_directories(lidar_completion_ros PUBLIC ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(lidar_completion_ros PUBLIC lidar_completion_model ${catkin_LIBRARIES})
add_dependencies(lidar_completion_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
target_compile_options(lidar_completion_ros PRIVATE ${LC_WARNINGS})

# Our clouds and PointCloud2 <-> PCL clouds, for stacks that hold pcl::PointCloud; PCL's ground
# plane and clusters as the cluster segmenter's reference.
add_library(lidar_completion_pcl src/pcl/pcl_bridge.cpp src/ros/pcl_messages.cpp)
target_include_directories(lidar_completion_pcl SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(lidar_completion_pcl PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(lidar_completion_pcl PUBLIC lidar_completion_core ${PCL_COMMON_LIBRARIES}
  ${PCL_SEARCH_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES}
  ${catkin_LIBRARIES})
target_compile_options(lidar_completion_pcl PRIVATE ${LC_WARNINGS})

add_executable(completion_node src/ros/completion_main.cpp)
target_link_libraries(completion_node PRIVATE lidar_completion_ros)
target_compile_options(completion_node PRIVATE ${LC_WARNINGS})

add_executable(segmenter_node src/ros/segmenter_nodes.cpp)
target_link_libraries(segmenter_node PRIVATE lidar_completion_ros)
target_compile_options(segmenter_node PRIVATE ${LC_WARNINGS})

# --- the lidar_completion command-line tool --------------------------------------------------
add_executable(lidar_completion_cli
  src/tools/main.cpp
  src/tools/json_output.cpp
  src/tools/cmd_loss.cpp
  src/tools/cmd_metrics.cpp
  src/tools/cmd_distill.cpp
  src/tools/cmd_dataset.cpp
  src/tools/cmd_drive.cpp
  src/tools/cmd_kitti.cpp
  src/tools/cmd_train.cpp
  src/tools/cmd_eval.cpp
  src/tools/cmd_complete.cpp
  src/tools/cmd_segment_eval.cpp
  src/tools/cmd_track_eval.cpp)
target_compile_definitions(lidar_completion_cli PRIVATE LC_PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(lidar_completion_cli PROPERTIES OUTPUT_NAME lidar_completion
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
target_link_libraries(lidar_completion_cli PRIVATE lidar_completion_train lidar_completion_rosbag CLI11::CLI11
  nlohmann_json::nlohmann_json yaml-cpp)
target_compile_options(lidar_completion_cli PRIVATE ${LC_WARNINGS})

# --- tests -----------------------------------------------------------------------------------
if(LC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(LC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# --- install ---------------------------------------------------------------------------------
install(TARGETS lidar_completion_core lidar_completion_tensor lidar_completion_losses lidar_completion_model lidar_completion_train
  lidar_completion_sim lidar_completion_rosbag
  lidar_completion_ros lidar_completion_pcl
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS lidar_completion_cli segmenter_node completion_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/lidar_completion/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(EXISTS ${PROJECT_SOURCE_DIR}/launch)
  install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
endif()
