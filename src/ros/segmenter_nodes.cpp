// Node entry points of the segmenters (the same classes as the nodelets):
// `segmenter_node track_crop` or `segmenter_node clusters`.
#include <string>

#include "lidar_completion/ros/segmenters.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "segmenter");
  const std::string mode = argc > 1 ? argv[1] : "";
  ros::NodeHandle nh, pnh("~");
  try {
    if (mode == "track_crop") {
      lidar_completion::TrackCropSegmenter segmenter(nh, pnh);
      ros::spin();
    } else if (mode == "clusters") {
      lidar_completion::ClusterSegmenter segmenter(nh, pnh);
      ros::spin();
    } else {
      ROS_FATAL("usage: segmenter_node track_crop|clusters [ROS remappings]");
      return 2;
    }
  } catch (const std::exception& e) {
    ROS_FATAL("segmenter: refusing to start: %s", e.what());
    return 2;
  }
  return 0;
}
