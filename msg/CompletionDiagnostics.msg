# Per-object quality of one input message, in input order (failed objects included).
std_msgs/Header header
int64[] track_ids
lidar_completion/CompletionQuality[] objects
# Input messages the node has dropped since it started (bounded queue, newest wins), so that a
# consumer can count losses without /diagnostics.
uint64 dropped_inputs
