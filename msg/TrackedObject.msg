# One tracked object in one sweep (ground truth from a simulation or KITTI tracklets).
# Box centre and orientation in the header frame of the array; the box x axis is the heading.
geometry_msgs/Pose box_pose
# Length (box x), width (box y), height (box z), metres.
geometry_msgs/Vector3 box_size
# "Car", "Van", "Pickup", "SUV", ... (KITTI objectType names where they exist).
string object_class
# Stable across frames for the same object.
int64 track_id
