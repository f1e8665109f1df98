# The completions of one input message (one sweep's objects, or one cloud).
std_msgs/Header header
lidar_completion/CompletedObject[] objects
