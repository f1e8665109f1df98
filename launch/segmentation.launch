<!-- Segmenting objects out of LiDAR sweeps into lidar_completion/SegmentedObjectArray.
     mode:=tracks   crop the points inside ground-truth track boxes (PCN's KITTI protocol;
                    needs a TrackedObjectArray topic, e.g. a bag made by simulate-drive)
     mode:=clusters ground removal + Euclidean clustering + box fit (no tracks needed)
     Runs as a nodelet in `manager` (started here unless start_manager:=false). -->
<launch>
  <arg name="mode" default="tracks"/>
  <arg name="points" default="/kitti/velo/pointcloud"/>
  <arg name="tracks" default="/kitti/tracks"/>
  <arg name="objects" default="/kitti/objects"/>
  <arg name="manager" default="lidar_completion_manager"/>
  <arg name="start_manager" default="true"/>
  <!-- objects with fewer points are not published (tracks mode; overrides config/segmentation.yaml) -->
  <arg name="min_points" default="1"/>
  <!-- tracks mode: metres above each box's bottom face below which points (the road) are dropped;
       empty = config/segmentation.yaml's (0.05); 0 = PCN's protocol, every point in the box -->
  <arg name="ground_clearance" default=""/>
  <!-- clusters mode: a frame fixed in the world (e.g. odom) for the box tracker; empty = the cloud's -->
  <arg name="tracking_frame" default=""/>
  <!-- clusters mode: false publishes every object untracked (track_id -1), as before session 32 -->
  <arg name="tracking" default="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <!-- Spinning OpenMP threads stall 2-thread libtorch on small machines (the completion nodelet may share this manager). -->
    <env name="OMP_WAIT_POLICY" value="PASSIVE"/>
  </node>

  <node if="$(eval mode == 'tracks')" pkg="nodelet" type="nodelet" name="track_crop"
        args="load lidar_completion/TrackCropNodelet $(arg manager)" output="screen">
    <remap from="points" to="$(arg points)"/>
    <remap from="tracks" to="$(arg tracks)"/>
    <remap from="objects" to="$(arg objects)"/>
    <rosparam command="load" file="$(find lidar_completion)/config/segmentation.yaml"/>
    <param name="min_points" value="$(arg min_points)"/>
    <param if="$(eval ground_clearance != '')" name="ground_clearance" type="double" value="$(arg ground_clearance)"/>
  </node>

  <node if="$(eval mode == 'clusters')" pkg="nodelet" type="nodelet" name="cluster_segmenter"
        args="load lidar_completion/ClusterSegmenterNodelet $(arg manager)" output="screen">
    <remap from="points" to="$(arg points)"/>
    <remap from="objects" to="$(arg objects)"/>
    <rosparam command="load" file="$(find lidar_completion)/config/clusters.yaml"/>
    <param if="$(eval tracking_frame != '')" name="tracking/frame" value="$(arg tracking_frame)"/>
    <param name="tracking/enabled" type="bool" value="$(arg tracking)"/>
  </node>
</launch>
