<?xml version="1.0"?>
<package format="3">
  <name>lidar_completion</name>
  <version>0.1.0</version>
  <description>
    Online completion of partial LiDAR scans of objects (cars) on a CPU: a nearest-neighbour /
    Chamfer engine, the weighted Chamfer distance family (Landau CD first) and loss distillation
    by gradient matching, completion networks in libtorch, and a ROS 1 layer.
  </description>
  <maintainer email="lidar-completion@example.org">lidar_completion developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>tf2_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>message_filters</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <test_depend>rostest</test_depend>

  <!-- System libraries (Debian package names in scripts/debian-packages.txt). -->
  <build_depend>eigen</build_depend>
  <depend>pcl</depend>
  <depend>pcl_conversions</depend>
  <depend>yaml-cpp</depend>

  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
