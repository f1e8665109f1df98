#include "lidar_completion/ros/segmenters.h"
#include "lidar_completion/ros/parameters.h"
#include "lidar_completion/ros/tf_lookup.h"

#include <algorithm>
#include <cmath>

namespace lidar_completion {
namespace {

lidar_completion::SegmentedObject makeObject(const sensor_msgs::PointCloud2& cloud,
                                             const PointCloud& points,
                                             const std::vector<float>& intensity,
                                             const Segment& segment,
                                             const std::string& object_class,
                                             std::int64_t track_id) {
  PointCloud inside;
  std::vector<float> inside_intensity;
  for (auto i : segment.indices) {
    inside.push_back(points[static_cast<std::size_t>(i)]);
    inside_intensity.push_back(intensity[static_cast<std::size_t>(i)]);
  }
  lidar_completion::SegmentedObject object;
  object.header = cloud.header;
  object.cloud = toMessage(inside, cloud.header, &inside_intensity);
  boxToMessage(segment.box, object.box_pose, object.box_size);
  object.object_class = object_class;
  object.track_id = track_id;
  return object;
}

}  // namespace

TrackCropSegmenter::TrackCropSegmenter(ros::NodeHandle nh, ros::NodeHandle pnh) {
  crop_.margin = readParam(pnh, "margin", 0.0);
  crop_.ground_clearance = readParam(pnh, "ground_clearance", 0.0);
  min_points_ = readParam(pnh, "min_points", 1);
  classes_ = readParam(pnh, "classes", std::vector<std::string>{});
  const int queue = readParam(pnh, "queue_size", 5);
  const int max_points = readParam(pnh, "max_points", 500000);
  if (max_points < 1)
    throw std::invalid_argument("~max_points must be >= 1");
  limits_.max_points = static_cast<std::size_t>(max_points);
  try {
    crop_.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("track crop: ~") + e.what());
  }
  if (min_points_ < 1)
    throw std::invalid_argument("~min_points must be >= 1");
  if (queue < 1 || queue > 1000)
    throw std::invalid_argument("~queue_size must be in [1, 1000]");
  publisher_ = nh.advertise<lidar_completion::SegmentedObjectArray>("objects", 5);
  cloud_sub_.subscribe(nh, "points", static_cast<std::uint32_t>(queue));
  tracks_sub_.subscribe(nh, "tracks", static_cast<std::uint32_t>(queue));
  sync_ = std::make_unique<message_filters::TimeSynchronizer<sensor_msgs::PointCloud2,
                                                             lidar_completion::TrackedObjectArray>>(
      cloud_sub_, tracks_sub_, static_cast<std::uint32_t>(queue));
  sync_->registerCallback(boost::bind(&TrackCropSegmenter::onScan, this, boost::placeholders::_1,
                                      boost::placeholders::_2));
}

void TrackCropSegmenter::onScan(const sensor_msgs::PointCloud2ConstPtr& cloud,
                                const lidar_completion::TrackedObjectArrayConstPtr& tracks) {
  try {
    if (tracks->header.frame_id != cloud->header.frame_id) {
      ROS_WARN_THROTTLE(5, "track crop: tracks in frame '%s', cloud in '%s': skipping the sweep",
                        tracks->header.frame_id.c_str(), cloud->header.frame_id.c_str());
      return;
    }
    PointCloud points;
    std::vector<float> intensity;
    const CloudConversion conversion = fromMessage(*cloud, points, &intensity, limits_);
    if (!conversion.ok()) {
      ROS_WARN_THROTTLE(5, "track crop: bad sweep (%s): %s", cloudErrorName(conversion.error),
                        conversion.reason.c_str());
      return;
    }
    std::vector<OrientedBox> boxes;
    std::vector<const lidar_completion::TrackedObject*> kept;
    for (const auto& t : tracks->objects) {
      if (!classes_.empty() &&
          std::find(classes_.begin(), classes_.end(), t.object_class) == classes_.end())
        continue;
      boxes.push_back(boxFromMessage(t.box_pose, t.box_size));
      kept.push_back(&t);
    }
    const auto segments = segmentByBoxes(points, boxes, crop_);
    auto out = boost::make_shared<lidar_completion::SegmentedObjectArray>();
    out->header = cloud->header;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      if (static_cast<int>(segments[k].indices.size()) < min_points_)
        continue;
      out->objects.push_back(makeObject(*cloud, points, intensity, segments[k],
                                        kept[k]->object_class, kept[k]->track_id));
    }
    publisher_.publish(out);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5, "track crop: %s", e.what());
  }
}

ClusterSegmenter::ClusterSegmenter(ros::NodeHandle nh, ros::NodeHandle pnh) {
  ClusterSegmenterConfig& c = config_;
  c.ground_search_height = readParam(pnh, "ground_search_height", c.ground_search_height);
  c.ground_distance = readParam(pnh, "ground_distance", c.ground_distance);
  c.max_ground_slope_deg = readParam(pnh, "max_ground_slope_deg", c.max_ground_slope_deg);
  c.ground_iterations = readParam(pnh, "ground_iterations", c.ground_iterations);
  c.max_range = readParam(pnh, "max_range", c.max_range);
  c.max_height = readParam(pnh, "max_height", c.max_height);
  c.cluster_tolerance = readParam(pnh, "cluster_tolerance", c.cluster_tolerance);
  c.min_cluster_points = static_cast<std::size_t>(
      readParam(pnh, "min_cluster_points", static_cast<int>(c.min_cluster_points)));
  c.max_cluster_points = static_cast<std::size_t>(
      readParam(pnh, "max_cluster_points", static_cast<int>(c.max_cluster_points)));
  c.min_length = readParam(pnh, "min_length", c.min_length);
  c.max_length = readParam(pnh, "max_length", c.max_length);
  c.min_width = readParam(pnh, "min_width", c.min_width);
  c.max_width = readParam(pnh, "max_width", c.max_width);
  c.min_height = readParam(pnh, "min_height", c.min_height);
  c.max_height_box = readParam(pnh, "max_height_box", c.max_height_box);
  c.split_levels = readParam(pnh, "split_levels", c.split_levels);
  c.min_vehicle_score = readParam(pnh, "min_vehicle_score", c.min_vehicle_score);
  c.vehicle_boxes = readParam(pnh, "vehicle_boxes", c.vehicle_boxes);
  VehicleBoxConfig& v = c.vehicle_box;
  v.prior_length = readParam(pnh, "vehicle_box/prior_length", v.prior_length);
  v.prior_width = readParam(pnh, "vehicle_box/prior_width", v.prior_width);
  v.min_seen_length = readParam(pnh, "vehicle_box/min_seen_length", v.min_seen_length);
  v.min_seen_width = readParam(pnh, "vehicle_box/min_seen_width", v.min_seen_width);
  v.max_end_view_length = readParam(pnh, "vehicle_box/max_end_view_length", v.max_end_view_length);
  v.min_end_face_width = readParam(pnh, "vehicle_box/min_end_face_width", v.min_end_face_width);
  v.seen_length_margin = readParam(pnh, "vehicle_box/seen_length_margin", v.seen_length_margin);
  v.seen_width_margin = readParam(pnh, "vehicle_box/seen_width_margin", v.seen_width_margin);
  v.heading_band = readParam(pnh, "vehicle_box/heading_band", v.heading_band);
  v.heading_min_distance =
      readParam(pnh, "vehicle_box/heading_min_distance", v.heading_min_distance);
  v.occlusion_aware_length =
      readParam(pnh, "vehicle_box/occlusion_aware_length", v.occlusion_aware_length);
  v.min_whole_length = readParam(pnh, "vehicle_box/min_whole_length", v.min_whole_length);
  v.end_probe_distance = readParam(pnh, "vehicle_box/end_probe_distance", v.end_probe_distance);
  v.free_space_margin = readParam(pnh, "vehicle_box/free_space_margin", v.free_space_margin);
  const int max_points = readParam(pnh, "max_points", 500000);
  if (max_points < 1)
    throw std::invalid_argument("~max_points must be >= 1");
  limits_.max_points = static_cast<std::size_t>(max_points);
  c.validate();
  readTracking(pnh);
  if (tracker_ && !tracking_frame_.empty()) {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  }
  publisher_ = nh.advertise<lidar_completion::SegmentedObjectArray>("objects", 5);
  subscriber_ = nh.subscribe("points", 1, &ClusterSegmenter::onCloud, this);
}

void ClusterSegmenter::readTracking(const ros::NodeHandle& pnh) {
  const bool tracking = readParam(pnh, "tracking/enabled", true);
  tracked_boxes_ = readParam(pnh, "tracking/boxes", tracked_boxes_);
  tracking_frame_ = readParam(pnh, "tracking/frame", std::string());
  tf_timeout_ = readParam(pnh, "tracking/tf_timeout", tf_timeout_);
  if (!(std::isfinite(tf_timeout_) && tf_timeout_ >= 0))
    throw std::invalid_argument("~tracking/tf_timeout must be finite and >= 0, got " +
                                std::to_string(tf_timeout_));
  BoxTrackerConfig t;
  t.max_distance = readParam(pnh, "tracking/max_distance", t.max_distance);
  t.max_coast_s = readParam(pnh, "tracking/max_coast_s", t.max_coast_s);
  t.position_gain = readParam(pnh, "tracking/position_gain", t.position_gain);
  t.velocity_gain = readParam(pnh, "tracking/velocity_gain", t.velocity_gain);
  t.heading_gain = readParam(pnh, "tracking/heading_gain", t.heading_gain);
  t.size_gain = readParam(pnh, "tracking/size_gain", t.size_gain);
  t.max_heading_residual_deg =
      readParam(pnh, "tracking/max_heading_residual_deg", t.max_heading_residual_deg);
  t.max_tracks = readCount(pnh, "tracking/max_tracks", t.max_tracks, 1);
  t.heading_misses = readCount(pnh, "tracking/heading_misses", t.heading_misses, 1);
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("~tracking/") + e.what());
  }
  if (tracking)
    tracker_ = std::make_unique<BoxTracker>(t);
}

std::optional<Eigen::Isometry3d> ClusterSegmenter::trackingTransform(
    const std_msgs::Header& header) {
  if (tracking_frame_.empty() || tracking_frame_ == header.frame_id)
    return Eigen::Isometry3d::Identity();
  std::string error;
  const auto t = lookupIsometry(*tf_buffer_, tracking_frame_, header.frame_id, header.stamp,
                                tf_timeout_, true, &error);
  if (!t)
    ROS_WARN_THROTTLE(5,
                      "cluster segmenter: no transform %s -> %s (%s): publishing the sweep "
                      "untracked",
                      header.frame_id.c_str(), tracking_frame_.c_str(), error.c_str());
  return t;
}

void ClusterSegmenter::track(const std::vector<const Segment*>& segments,
                             const std_msgs::Header& header,
                             lidar_completion::SegmentedObjectArray& out) {
  const std::optional<Eigen::Isometry3d> to_tracking = trackingTransform(header);
  if (!to_tracking)
    return;
  std::vector<std::size_t> cars;
  std::vector<OrientedBox> boxes;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    if (!segments[k]->vehicle)
      continue;
    cars.push_back(k);
    boxes.push_back(segments[k]->box.transformed(*to_tracking));
  }
  const std::vector<TrackedBox> tracked = tracker_->update(boxes, header.stamp.toSec());
  const Eigen::Isometry3d to_cloud = to_tracking->inverse();
  for (std::size_t c = 0; c < cars.size(); ++c) {
    lidar_completion::SegmentedObject& object = out.objects[cars[c]];
    object.track_id = tracked[c].track_id;
    if (tracked_boxes_ && tracked[c].track_id >= 0)
      boxToMessage(tracked[c].box.transformed(to_cloud), object.box_pose, object.box_size);
  }
}

void ClusterSegmenter::onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  try {
    PointCloud points;
    std::vector<float> intensity;
    const CloudConversion conversion = fromMessage(*cloud, points, &intensity, limits_);
    if (!conversion.ok()) {
      ROS_WARN_THROTTLE(5, "cluster segmenter: bad sweep (%s): %s",
                        cloudErrorName(conversion.error), conversion.reason.c_str());
      return;
    }
    const ClusterSegmentation result = segmentByClusters(points, config_);
    auto out = boost::make_shared<lidar_completion::SegmentedObjectArray>();
    out->header = cloud->header;
    std::vector<const Segment*> segments;
    for (const auto& s : result.segments) {
      out->objects.push_back(
          makeObject(*cloud, points, intensity, s, s.vehicle ? "Car" : "Unknown", -1));
      segments.push_back(&s);
    }
    if (tracker_)
      track(segments, cloud->header, *out);
    publisher_.publish(out);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5, "cluster segmenter: %s", e.what());
  }
}

}  // namespace lidar_completion
