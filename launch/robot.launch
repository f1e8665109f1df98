<!-- Example for a live robot stack: a LiDAR driver publishing sensor_msgs/PointCloud2 on `points`,
     the cluster segmenter (no tracks on a live stack) and completion into the robot's frame, in one
     nodelet manager (zero-copy between the nodelets). Replace the driver with yours. -->
<launch>
  <arg name="points" default="/velodyne_points"/>
  <arg name="target_frame" default="base_link"/>
  <!-- trained with box noise for the cluster segmenter's boxes (docs/RESULTS.md, "The cluster path") -->
  <arg name="model" default="$(find lidar_completion)/models/online_landau_clusters.pt"/>
  <arg name="bank" default=""/>
  <arg name="manager" default="perception_manager"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <env name="OMP_WAIT_POLICY" value="PASSIVE"/>
  </node>
  <!-- e.g. <include file="$(find velodyne_pointcloud)/launch/VLP16_points.launch"> with manager:=$(arg manager) -->
  <include file="$(find lidar_completion)/launch/segmentation.launch">
    <arg name="mode" value="clusters"/>
    <arg name="points" value="$(arg points)"/>
    <arg name="objects" value="/perception/objects"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>
  <include file="$(find lidar_completion)/launch/completion.launch">
    <arg name="input" value="/perception/objects"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="bank" value="$(arg bank)"/>
    <arg name="target_frame" value="$(arg target_frame)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>
</launch>
