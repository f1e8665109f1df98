<!-- Example for a live robot stack: a LiDAR driver publishing sensor_msgs/PointCloud2 on `points`,
     the cluster segmenter with its box tracker (track ids and smoothed boxes for the Cars) and
     completion into the robot's frame, in one nodelet manager (zero-copy between the nodelets).
     Replace the driver with yours. -->
<launch>
  <arg name="points" default="/velodyne_points"/>
  <arg name="target_frame" default="base_link"/>
  <!-- trained with box noise for the cluster segmenter's boxes (docs/RESULTS.md, "The cluster path") -->
  <arg name="model" default="$(find lidar_completion)/models/online_landau_clusters.pt"/>
  <arg name="bank" default=""/>
  <arg name="manager" default="perception_manager"/>
  <!-- a frame fixed in the world (e.g. odom, through TF): the cluster tracker tracks in it and
       parked cars are completed from their recent sweeps remembered in it (docs/RESULTS.md, "The
       cluster path's tracker"); empty: tracking in the sensor's frame, no accumulation -->
  <arg name="fixed_frame" default=""/>
  <!-- parked cars' points remembered per track: 2,048 hold a whole car and gain -0.61 CD-L1 in
       an exact world frame, but an odom that drifts misplaces more of them: at 1% of distance and
       0.02 degrees/s they are level with 256, at 3% and 0.2 degrees/s +2.5 CD-L1 worse. 2048
       only for a frame that hardly drifts over 3 s (a localiser's map frame, LiDAR-inertial
       odometry); docs/RESULTS.md, "A parked car's memory holds the whole car" -->
  <arg name="track_accumulation_max_points" default="256"/>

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
    <arg name="tracking_frame" value="$(arg fixed_frame)"/>
  </include>
  <include file="$(find lidar_completion)/launch/completion.launch">
    <arg name="input" value="/perception/objects"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="bank" value="$(arg bank)"/>
    <arg name="target_frame" value="$(arg target_frame)"/>
    <!-- the cluster tracker's boxes change too much to carry a memory in the box frame (+0.91
         CD-L1 on the validation drives); parked cars in a fixed frame gain (docs/RESULTS.md) -->
    <arg name="track_accumulation" value="$(eval fixed_frame != '')"/>
    <arg name="track_accumulation_fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="track_accumulation_parked_only" value="true"/>
    <arg name="track_accumulation_max_points" value="$(arg track_accumulation_max_points)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>
</launch>
