# All objects segmented from one sweep.
std_msgs/Header header
lidar_completion/SegmentedObject[] objects
