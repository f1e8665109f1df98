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
# Objects in the input messages the node's queue dropped (counted in dropped_inputs).
uint64 dropped_objects
# Input messages roscpp's subscriber queue dropped before the node saw them (their objects are
# unknown); included in dropped_inputs. Read from roscpp once a second.
uint64 dropped_unseen
