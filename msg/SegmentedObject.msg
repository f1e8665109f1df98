# One object cut out of a LiDAR sweep (by ground-truth tracks or by clustering).
std_msgs/Header header
# The object's points, in header.frame_id (metres).
sensor_msgs/PointCloud2 cloud
# Centre and orientation of the object's oriented box, in header.frame_id. The box x axis is
# along the object's length.
geometry_msgs/Pose box_pose
# Box extent along its own x (length), y (width) and z (height) axes, metres.
geometry_msgs/Vector3 box_size
# Object class as the source names it ("Car", "Van", ...).
string object_class
# Track identifier, stable across frames; -1 when the source has no tracks.
int64 track_id
