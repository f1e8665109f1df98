<!-- A KITTI(-like) bag replayed through segmentation and completion, headless by default.
     bag: made by `lidar_completion simulate-drive` or `kitti2bag`.
     segmentation: tracks (crop by /kitti/tracks) or clusters (no tracks needed). -->
<launch>
  <arg name="bag"/>
  <arg name="rate" default="1.0"/>
  <arg name="segmentation" default="tracks"/>
  <!-- tracks mode: objects with fewer points are not completed (1 = all, PCN's protocol) -->
  <arg name="min_points" default="1"/>
  <!-- tracks mode: the road under each box dropped below this height (m); empty = config/segmentation.yaml's -->
  <arg name="ground_clearance" default=""/>
  <!-- the model trained with box noise for the cluster segmenter's boxes, the shipped one for tracks -->
  <arg name="model" default="$(eval find('lidar_completion') + '/models/' + ('online_landau_clusters.pt' if arg('segmentation') == 'clusters' else 'online_landau.pt'))"/>
  <arg name="bank" default=""/>
  <arg name="target_frame" default=""/>
  <arg name="record" default=""/>
  <arg name="rviz" default="false"/>
  <arg name="queue_size" default="2"/>
  <arg name="parallel_objects" default="2"/>
  <!-- exact MMD values: every completion, per track within a budget per message, or off (the gate's yes/no is always on with a bank) -->
  <arg name="mmd_refresh" default="budget"/>
  <arg name="surface_projection_radius" default="0.05"/>
  <arg name="surface_projection_max_points" default="4096"/>
  <!-- a tracked car completed from its track's recent sweeps (tracklet boxes are steady) -->
  <arg name="track_accumulation" default="true"/>
  <!-- a frame fixed in the world (the bag's `world`: simulate-drive's exact one, kitti2bag's from
       the drive's OXTS packets; as a robot's odom; "": none) in which parked
       cars are remembered where they were measured: tracks whose boxes jitter gain (-0.79 CD-L1
       at 10 cm / 2 degrees, level on exact boxes); clusters: the tracker tracks in it too and only
       parked cars are accumulated (docs/RESULTS.md, "The cluster path's tracker") -->
  <arg name="fixed_frame" default="world"/>
  <!-- clusters: false leaves the segmenter's objects untracked (track_id -1) -->
  <arg name="cluster_tracking" default="true"/>
  <arg name="track_accumulation_voxel_size" default="0.15"/>
  <!-- clusters: 2,048, so that a parked car's memory holds both its ends, in the bag's exact
       world frame (robot.launch keeps 256 for an odom that drifts; docs/RESULTS.md, "A parked
       car's memory holds the whole car") -->
  <arg name="track_accumulation_max_points" default="$(eval 2048 if arg('segmentation') == 'clusters' else 256)"/>
  <!-- true: a parked car's box refitted to what its track has seen (cluster boxes, docs/RESULTS.md) -->
  <arg name="parked_box_refit" default="false"/>
  <!-- true: everything stops when the bag ends (headless replay); rostests set false. -->
  <arg name="stop_at_end" default="true"/>
  <!-- true: the bag plays in a loop (soak tests); the clock jumps back at each restart. -->
  <arg name="loop" default="false"/>
  <!-- seconds rosbag play waits before publishing (the nodelets load meanwhile) -->
  <arg name="delay" default="2"/>
  <arg name="loop_flag" value="$(eval '--loop' if arg('loop') else '')"/>

  <param name="use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="play" args="--clock -d $(arg delay) -r $(arg rate) $(arg loop_flag) $(arg bag)"
        required="$(arg stop_at_end)"/>
  <include file="$(find lidar_completion)/launch/segmentation.launch">
    <arg name="mode" value="$(arg segmentation)"/>
    <arg name="min_points" value="$(arg min_points)"/>
    <arg name="ground_clearance" value="$(arg ground_clearance)"/>
    <arg name="objects" value="/kitti/objects_segmented"/>
    <arg name="tracking_frame" value="$(arg fixed_frame)"/>
    <arg name="tracking" value="$(arg cluster_tracking)"/>
  </include>
  <include file="$(find lidar_completion)/launch/completion.launch">
    <arg name="input" value="/kitti/objects_segmented"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="bank" value="$(arg bank)"/>
    <arg name="target_frame" value="$(arg target_frame)"/>
    <arg name="queue_size" value="$(arg queue_size)"/>
    <arg name="parallel_objects" value="$(arg parallel_objects)"/>
    <arg name="mmd_refresh" value="$(arg mmd_refresh)"/>
    <arg name="surface_projection_radius" value="$(arg surface_projection_radius)"/>
    <arg name="surface_projection_max_points" value="$(arg surface_projection_max_points)"/>
    <arg name="track_accumulation" value="$(arg track_accumulation)"/>
    <arg name="track_accumulation_voxel_size" value="$(arg track_accumulation_voxel_size)"/>
    <arg name="track_accumulation_max_points" value="$(arg track_accumulation_max_points)"/>
    <arg name="track_accumulation_fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="track_accumulation_parked_only" value="$(eval arg('segmentation') == 'clusters')"/>
    <arg name="parked_box_refit" value="$(arg parked_box_refit)"/>
    <arg name="start_manager" value="false"/>
  </include>
  <node if="$(eval record != '')" pkg="rosbag" type="record" name="record"
        args="-O $(arg record) /completed /completed_objects /completion_diagnostics /kitti/tracks /tf /tf_static"/>
  <!-- RViz is not in the package list (headless machines); install ros-rviz / rviz to use rviz:=true. -->
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find lidar_completion)/config/kitti_replay.rviz"/>
</launch>
