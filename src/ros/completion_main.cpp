// completion_node: the same CompletionNode as the nodelet, in its own process.
#include "lidar_completion/ros/completion_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "completion");
  ros::NodeHandle nh, pnh("~");
  try {
    lidar_completion::CompletionNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("completion: refusing to start: %s", e.what());
    return 2;
  }
  return 0;
}
