# One completed object.
std_msgs/Header header                 # input stamp; frame = target_frame when set, else the input's
sensor_msgs/PointCloud2 cloud          # the completion (x y z FLOAT32; with keep_measured_points also `measured`, 1 on the measured points appended after the network's; with point_support also `seen_distance` and `mirror_distance`, metres to the nearest measured point and to its mirror image in the box's plane of symmetry), in header.frame_id
geometry_msgs/Pose box_pose            # the box used for canonicalisation, in header.frame_id
geometry_msgs/Vector3 box_size
string object_class
int64 track_id
lidar_completion/CompletionQuality quality
