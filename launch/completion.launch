<!-- The completion nodelet in a nodelet manager.
     input: lidar_completion/SegmentedObjectArray topic; points: PointCloud2 topic (one object per message). -->
<launch>
  <arg name="input" default="/kitti/objects"/>
  <arg name="points" default="/completion/points_in"/>
  <arg name="model" default="$(find lidar_completion)/models/online_landau.pt"/>
  <arg name="bank" default=""/>
  <arg name="target_frame" default=""/>
  <arg name="threads" default="2"/>
  <arg name="queue_size" default="2"/>
  <arg name="parallel_objects" default="2"/>
  <!-- exact MMD values: every completion, per track within a budget per message, or off (the gate's yes/no is always on with a bank) -->
  <arg name="mmd_refresh" default="budget"/>
  <!-- 0.05: the network's points near the measured surface (and its mirror image) projected onto it (docs/RESULTS.md; ~1 ms more per object; at 10 Hz with ~18 cars a sweep on 2 cores every sweep kept in four of five replays); 0 = the network's own points -->
  <arg name="surface_projection_radius" default="0.05"/>
  <!-- scans with more points are thinned to this many for the projection (0: all) -->
  <arg name="surface_projection_max_points" default="4096"/>
  <!-- true: a tracked object is completed from its track's recent sweeps in its box frame (docs/RESULTS.md, "What a track has seen"; needs steady track boxes) -->
  <arg name="track_accumulation" default="true"/>
  <!-- earlier sweeps' points kept one per cube of this side (m), and at most this many per track -->
  <arg name="track_accumulation_voxel_size" default="0.15"/>
  <arg name="track_accumulation_max_points" default="256"/>
  <!-- a frame fixed in the world (odom, world) in which parked tracks are remembered; "": by their boxes -->
  <arg name="track_accumulation_fixed_frame" default=""/>
  <!-- true: only parked tracks are completed from their memory (boxes that change from sweep to sweep: the cluster tracker's) -->
  <arg name="track_accumulation_parked_only" default="false"/>
  <!-- true: a parked track's box is refitted to what the track has seen (boxes fitted to one sweep's cluster) -->
  <arg name="parked_box_refit" default="false"/>
  <arg name="manager" default="lidar_completion_manager"/>
  <arg name="start_manager" default="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <!-- Spinning OpenMP threads stall 2-thread inference on small machines. -->
    <env name="OMP_WAIT_POLICY" value="PASSIVE"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="completion" args="load lidar_completion/CompletionNodelet $(arg manager)" output="screen">
    <rosparam command="load" file="$(find lidar_completion)/config/completion.yaml"/>
    <param name="model_path" value="$(arg model)"/>
    <param name="bank_dir" value="$(arg bank)"/>
    <param name="target_frame" value="$(arg target_frame)"/>
    <param name="num_threads" value="$(arg threads)"/>
    <param name="queue_size" value="$(arg queue_size)"/>
    <param name="parallel_objects" value="$(arg parallel_objects)"/>
    <param name="mmd_refresh" value="$(arg mmd_refresh)"/>
    <param name="surface_projection_radius" value="$(arg surface_projection_radius)"/>
    <param name="surface_projection_max_points" value="$(arg surface_projection_max_points)"/>
    <param name="track_accumulation" type="bool" value="$(arg track_accumulation)"/>
    <param name="track_accumulation_voxel_size" type="double" value="$(arg track_accumulation_voxel_size)"/>
    <param name="track_accumulation_max_points" type="int" value="$(arg track_accumulation_max_points)"/>
    <param name="track_accumulation_fixed_frame" type="str" value="$(arg track_accumulation_fixed_frame)"/>
    <param name="track_accumulation_parked_only" type="bool" value="$(arg track_accumulation_parked_only)"/>
    <param name="parked_box_refit" type="bool" value="$(arg parked_box_refit)"/>
    <remap from="objects" to="$(arg input)"/>
    <remap from="points" to="$(arg points)"/>
  </node>
</launch>
