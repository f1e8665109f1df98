// The completion nodelet: it only constructs CompletionNode (the same class as completion_node).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "lidar_completion/ros/completion_node.h"

namespace lidar_completion {

class CompletionNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<CompletionNode>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      // A bad parameter or model: refuse to start, loudly, without taking the manager down.
      NODELET_FATAL("%s: refusing to start: %s", getName().c_str(), e.what());
    }
  }
  std::unique_ptr<CompletionNode> node_;
};

}  // namespace lidar_completion

PLUGINLIB_EXPORT_CLASS(lidar_completion::CompletionNodelet, nodelet::Nodelet)
