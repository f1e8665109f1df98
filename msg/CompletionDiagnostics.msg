# Per-object quality of one input message, in input order (failed objects included; objects of
# classes not in ~classes are skipped, counted in skipped_class, and have no entry).
std_msgs/Header header
int64[] track_ids
lidar_completion/CompletionQuality[] objects
# Input messages the node has dropped since it started (bounded queue, newest wins), so that a
# consumer can count losses without /diagnostics.
uint64 dropped_inputs
# Objects of this message skipped because their class is not in ~classes.
uint32 skipped_class
