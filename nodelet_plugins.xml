<library path="lib/liblidar_completion_ros">
  <class name="lidar_completion/TrackCropNodelet" type="lidar_completion::TrackCropNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Crops the points inside each ground-truth track box of a sweep (PCN's KITTI protocol) and
      publishes lidar_completion/SegmentedObjectArray.</description>
  </class>
  <class name="lidar_completion/ClusterSegmenterNodelet" type="lidar_completion::ClusterSegmenterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Segments vehicles from a sweep without tracks: RANSAC ground removal, Euclidean clustering,
      oriented box fit; publishes lidar_completion/SegmentedObjectArray.</description>
  </class>
  <class name="lidar_completion/CompletionNodelet" type="lidar_completion::CompletionNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Completes segmented objects with a network trained with Landau CD and publishes completed
      clouds with Fidelity/MMD/Consistency diagnostics.</description>
  </class>
</library>
