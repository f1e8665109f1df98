#pragma once
/// ROS wrappers of the segmenters in core/segmentation.h. Each class is the whole node: the
/// nodelets and the *_node executables only construct it. Both publish
/// lidar_completion/SegmentedObjectArray on `objects`, with the input cloud's header.
///
/// TrackCropSegmenter: subscribes `points` (sensor_msgs/PointCloud2) and `tracks`
///   (lidar_completion/TrackedObjectArray) with equal stamps and frames; crops the points inside
///   each track's box (PCN's KITTI protocol) above ~ground_clearance. Parameters: ~margin (m, 0),
///   ~ground_clearance (m above the box's bottom face, 0; config/segmentation.yaml sets 0.05 to
///   drop the road's returns), ~min_points (1), ~classes (list of class names, empty = all),
///   ~queue_size (5).
/// ClusterSegmenter: subscribes `points`; RANSAC ground removal, Euclidean clustering (clusters
///   too large for a vehicle split again), oriented box fit; every vehicle-sized cluster is
///   published, class "Car" when its vehicle score reaches ~min_vehicle_score (0.5), else
///   "Unknown" (track_id -1; the completion node completes ~classes, default [Car]). Parameters:
///   the fields of ClusterSegmenterConfig under the same names, ~max_points (500000).
///   With ~tracking/enabled (true) the Cars go through a BoxTracker (core/box_tracker.h; its
///   fields as ~tracking/<field>): track ids across sweeps and, with ~tracking/boxes (true), the
///   tracker's smoothed box instead of the sweep's own. It tracks in ~tracking/frame (a frame
///   fixed in the world such as odom, through TF within ~tracking/tf_timeout seconds, 0.1;
///   empty, the default: the cloud's frame). A sweep whose transform is missing is published
///   untracked (ids -1, its own boxes).

#include <lidar_completion/SegmentedObjectArray.h>
#include <lidar_completion/TrackedObjectArray.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <memory>
#include <optional>

#include "lidar_completion/core/box_tracker.h"
#include "lidar_completion/core/segmentation.h"
#include "lidar_completion/ros/cloud_conversion.h"

namespace lidar_completion {

class TrackCropSegmenter {
 public:
  /// Reads and validates the parameters (throws std::invalid_argument naming a bad one), then
  /// subscribes and advertises.
  TrackCropSegmenter(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onScan(const sensor_msgs::PointCloud2ConstPtr& cloud,
              const lidar_completion::TrackedObjectArrayConstPtr& tracks);

  BoxCrop crop_;
  int min_points_ = 1;
  std::vector<std::string> classes_;
  CloudLimits limits_;
  ros::Publisher publisher_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> cloud_sub_;
  message_filters::Subscriber<lidar_completion::TrackedObjectArray> tracks_sub_;
  std::unique_ptr<message_filters::TimeSynchronizer<sensor_msgs::PointCloud2,
                                                    lidar_completion::TrackedObjectArray>>
      sync_;
};

class ClusterSegmenter {
 public:
  ClusterSegmenter(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud);
  void readTracking(const ros::NodeHandle& pnh);
  /// The cloud frame in ~tracking/frame at the cloud's stamp (identity without one); nullopt
  /// after logging when TF has none.
  std::optional<Eigen::Isometry3d> trackingTransform(const std_msgs::Header& header);
  /// The Cars' track ids and (with ~tracking/boxes) boxes from the tracker, in `out`'s order.
  void track(const std::vector<const Segment*>& segments, const std_msgs::Header& header,
             lidar_completion::SegmentedObjectArray& out);

  ClusterSegmenterConfig config_;
  std::unique_ptr<BoxTracker> tracker_;  ///< null: ~tracking/enabled false
  bool tracked_boxes_ = true;
  std::string tracking_frame_;
  double tf_timeout_ = 0.1;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  CloudLimits limits_;
  ros::Publisher publisher_;
  ros::Subscriber subscriber_;
};

}  // namespace lidar_completion
