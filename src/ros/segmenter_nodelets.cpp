// Nodelet entry points of the segmenters: they only construct the ROS classes.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "lidar_completion/ros/segmenters.h"

namespace lidar_completion {

template <typename Segmenter>
class SegmenterNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      segmenter_ = std::make_unique<Segmenter>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      // Refuse to start, loudly, without taking the manager down.
      NODELET_FATAL("%s: refusing to start: %s", getName().c_str(), e.what());
    }
  }
  std::unique_ptr<Segmenter> segmenter_;
};

class TrackCropNodelet : public SegmenterNodelet<TrackCropSegmenter> {};
class ClusterSegmenterNodelet : public SegmenterNodelet<ClusterSegmenter> {};

}  // namespace lidar_completion

PLUGINLIB_EXPORT_CLASS(lidar_completion::TrackCropNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(lidar_completion::ClusterSegmenterNodelet, nodelet::Nodelet)
