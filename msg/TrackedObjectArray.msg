# All tracked objects of one sweep, boxes in header.frame_id.
std_msgs/Header header
lidar_completion/TrackedObject[] objects
