# Per-object quality of one input message, in input order (failed objects included).
std_msgs/Header header
int64[] track_ids
lidar_completion/CompletionQuality[] objects
