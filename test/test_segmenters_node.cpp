// rostest node: checks the track-crop nodelet and the cluster segmenter node on a replayed drive.
#include <gtest/gtest.h>
#include <lidar_completion/SegmentedObjectArray.h>
#include <lidar_completion/TrackedObjectArray.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <map>
#include <mutex>
#include <set>

#include "lidar_completion/ros/cloud_conversion.h"
#include "lidar_completion/ros/segmenters.h"

namespace lidar_completion {
namespace {

struct Recorder {
  std::mutex mutex;
  std::map<double, lidar_completion::TrackedObjectArrayConstPtr> tracks;
  std::map<double, lidar_completion::SegmentedObjectArrayConstPtr> cropped, clusters;
  std::map<double, std::string> cloud_frames;
  /// The cluster nodes' outputs in arrival order (the bag loops: stamps go back at each pass).
  std::map<std::string, std::vector<lidar_completion::SegmentedObjectArrayConstPtr>> arrivals;
};

/// Of the near Cars (< 20 m) of each cluster output, the share whose track id was also in the
/// node's previous output (consecutive arrivals moving forward in time by at most 0.5 s).
double keptIdShare(const std::vector<lidar_completion::SegmentedObjectArrayConstPtr>& outputs,
                   std::size_t* counted) {
  std::size_t kept = 0;
  *counted = 0;
  for (std::size_t k = 1; k < outputs.size(); ++k) {
    const double dt = (outputs[k]->header.stamp - outputs[k - 1]->header.stamp).toSec();
    if (dt <= 0 || dt > 0.5)
      continue;
    std::set<std::int64_t> before;
    for (const auto& o : outputs[k - 1]->objects)
      before.insert(o.track_id);
    for (const auto& o : outputs[k]->objects) {
      if (o.object_class != "Car" || std::hypot(o.box_pose.position.x, o.box_pose.position.y) > 20)
        continue;
      ++*counted;
      kept += before.count(o.track_id);
    }
  }
  return *counted ? static_cast<double>(kept) / static_cast<double>(*counted) : 0.0;
}

TEST(Segmenters, TrackCropAndClustersOnAReplayedDrive) {
  ros::NodeHandle nh, pnh("~");
  int frames = 20;
  pnh.param("frames", frames, frames);
  Recorder r;
  auto stamp = [](const std_msgs::Header& h) { return h.stamp.toSec(); };
  ros::Subscriber s1 =
      nh.subscribe<lidar_completion::TrackedObjectArray>("/kitti/tracks", 50, [&](const auto& m) {
        std::lock_guard<std::mutex> l(r.mutex);
        r.tracks[stamp(m->header)] = m;
      });
  ros::Subscriber s2 = nh.subscribe<lidar_completion::SegmentedObjectArray>(
      "/kitti/objects", 50, [&](const auto& m) {
        std::lock_guard<std::mutex> l(r.mutex);
        r.cropped[stamp(m->header)] = m;
      });
  ros::Subscriber s3 = nh.subscribe<lidar_completion::SegmentedObjectArray>(
      "/clusters/objects", 50, [&](const auto& m) {
        std::lock_guard<std::mutex> l(r.mutex);
        r.clusters[stamp(m->header)] = m;
        r.arrivals["clusters"].push_back(m);
      });
  std::vector<ros::Subscriber> tracked_subs;
  for (const std::string node : {"clusters_world", "clusters_no_tf"}) {
    tracked_subs.push_back(nh.subscribe<lidar_completion::SegmentedObjectArray>(
        "/" + node + "/objects", 50, [&r, node](const auto& m) {
          std::lock_guard<std::mutex> l(r.mutex);
          r.arrivals[node].push_back(m);
        }));
  }
  ros::Subscriber s4 =
      nh.subscribe<sensor_msgs::PointCloud2>("/kitti/velo/pointcloud", 50, [&](const auto& m) {
        std::lock_guard<std::mutex> l(r.mutex);
        r.cloud_frames[stamp(m->header)] = m->header.frame_id;
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> l(r.mutex);
      if (static_cast<int>(r.cropped.size()) >= frames)
        break;
    }
    ros::WallDuration(0.1).sleep();
  }
  ros::WallDuration(2.0).sleep();  // the cluster node keeps only the newest sweep: let it finish
  spinner.stop();
  std::lock_guard<std::mutex> l(r.mutex);
  ASSERT_GE(static_cast<int>(r.cropped.size()), frames) << "track-crop output missing";
  // The cluster node subscribes with queue 1 (newest wins) and drops sweeps while busy.
  ASSERT_GE(static_cast<int>(r.clusters.size()), 5) << "cluster output missing";

  // The shipped config/segmentation.yaml drops the road under each box.
  double clearance = 0;
  ASSERT_TRUE(ros::param::get("/track_crop/ground_clearance", clearance));
  ASSERT_GT(clearance, 0.0);
  std::size_t near_tracks = 0, near_found = 0, cropped_objects = 0, matched = 0;
  for (const auto& [t, cropped] : r.cropped) {
    // Under load this node may connect after the first sweeps were played: skip the stamps whose
    // tracks it did not receive, and require the rest to match.
    if (!r.tracks.count(t))
      continue;
    ++matched;
    EXPECT_EQ(cropped->header.frame_id, "velo_link");
    std::map<std::int64_t, const lidar_completion::TrackedObject*> by_id;
    for (const auto& track : r.tracks[t]->objects)
      by_id[track.track_id] = &track;
    for (const auto& object : cropped->objects) {
      ++cropped_objects;
      ASSERT_TRUE(by_id.count(object.track_id)) << "object of unknown track " << object.track_id;
      const OrientedBox box =
          boxFromMessage(by_id[object.track_id]->box_pose, by_id[object.track_id]->box_size);
      PointCloud points;
      ASSERT_TRUE(fromMessage(object.cloud, points, nullptr).ok());
      for (const auto& p : points) {
        ASSERT_TRUE(box.contains(p, 1e-3));
        ASSERT_GE(p.z(), box.center.z() - box.height / 2 + clearance - 1e-3);
      }
      EXPECT_EQ(object.object_class, by_id[object.track_id]->object_class);
      // Near, well-seen cars must be found by the clusters too, as cars, their whole-vehicle box
      // centred within 0.5 m (1 m before session 19's vehicle boxes; docs/DATA.md).
      if (std::hypot(box.center.x(), box.center.y()) < 20 && points.size() > 200 &&
          r.clusters.count(t)) {
        ++near_tracks;
        for (const auto& c : r.clusters[t]->objects) {
          const OrientedBox cb = boxFromMessage(c.box_pose, c.box_size);
          if (c.object_class == "Car" &&
              std::hypot(cb.center.x() - box.center.x(), cb.center.y() - box.center.y()) < 0.5) {
            ++near_found;
            break;
          }
        }
      }
    }
  }
  EXPECT_GE(matched, static_cast<std::size_t>(frames) * 3 / 4)
      << "cropped arrays whose tracks were received";
  EXPECT_GT(cropped_objects, static_cast<std::size_t>(frames));
  ASSERT_GT(near_tracks, 10u);
  const double recall = static_cast<double>(near_found) / static_cast<double>(near_tracks);
  std::printf("cluster segmenter: %zu of %zu near cars found (recall %.2f)\n", near_found,
              near_tracks, recall);
  EXPECT_GT(recall, 0.7);
  for (const auto& [t, clusters] : r.clusters) {
    for (const auto& c : clusters->objects) {
      // The box tracker (config/clusters.yaml: tracking/enabled) gives the Cars ids.
      EXPECT_EQ(c.track_id >= 0, c.object_class == "Car") << c.object_class << " " << c.track_id;
      EXPECT_TRUE(c.object_class == "Car" || c.object_class == "Unknown") << c.object_class;
      EXPECT_GT(c.cloud.width, 0u);
    }
  }
  // A near car keeps its id from sweep to sweep, tracked in the sensor frame or in the world's.
  for (const std::string node : {"clusters", "clusters_world"}) {
    std::size_t counted = 0;
    const double share = keptIdShare(r.arrivals[node], &counted);
    std::printf("%s: %.2f of %zu near cars kept their id\n", node.c_str(), share, counted);
    EXPECT_GT(counted, 10u) << node;
    EXPECT_GT(share, 0.6) << node;
  }
  // Without the transform every sweep is still published, untracked.
  ASSERT_GE(r.arrivals["clusters_no_tf"].size(), 3u) << "the node without TF published nothing";
  std::size_t untracked = 0;
  for (const auto& m : r.arrivals["clusters_no_tf"]) {
    for (const auto& c : m->objects) {
      EXPECT_EQ(c.track_id, -1);
      ++untracked;
    }
  }
  EXPECT_GT(untracked, 0u);
}

TEST(Segmenters, BadVehicleBoxParametersAreRefusedByName) {
  ros::NodeHandle nh;
  auto refusal = [&](const std::string& key, const auto& value) {
    const std::string ns = "/bad_clusters_" + std::to_string(std::rand());
    ros::param::set(ns + "/" + key, value);
    try {
      ClusterSegmenter segmenter(nh, ros::NodeHandle(ns));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("vehicle_box/prior_length", -1.0).find("prior_length"), std::string::npos);
  EXPECT_NE(refusal("vehicle_box/min_seen_width", 3.0).find("min_seen_width"), std::string::npos);
  EXPECT_NE(refusal("vehicle_box/max_end_view_length", 0.0).find("max_end_view_length"),
            std::string::npos);
  EXPECT_NE(refusal("vehicle_boxes", std::string("yes")).find("~vehicle_boxes"), std::string::npos);
  EXPECT_EQ(refusal("vehicle_boxes", false), "accepted");
  EXPECT_NE(refusal("tracking/max_distance", -1.0).find("~tracking/max_distance"),
            std::string::npos);
  EXPECT_NE(refusal("tracking/position_gain", 0.0).find("~tracking/position_gain"),
            std::string::npos);
  EXPECT_NE(refusal("tracking/enabled", std::string("yes")).find("~tracking/enabled"),
            std::string::npos);
  EXPECT_NE(refusal("tracking/tf_timeout", -1.0).find("~tracking/tf_timeout"), std::string::npos);
  EXPECT_NE(refusal("tracking/max_tracks", 0).find("~tracking/max_tracks"), std::string::npos);
  EXPECT_EQ(refusal("tracking/enabled", false), "accepted");
}

}  // namespace
}  // namespace lidar_completion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_segmenters");
  return RUN_ALL_TESTS();
}
