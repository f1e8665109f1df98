// rostest node for the completion nodelet/node: `mode` replay (end to end on a bag), clusters
// (the same bag through the cluster segmenter, as robot.launch), bad_input or abuse (a flood of
// valid and invalid messages).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <lidar_completion/CompletedObjectArray.h>
#include <lidar_completion/CompletionDiagnostics.h>
#include <lidar_completion/SegmentedObjectArray.h>
#include <lidar_completion/TrackedObjectArray.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <random>

#include "lidar_completion/model/pipeline.h"
#include "lidar_completion/ros/cloud_conversion.h"
#include "lidar_completion/ros/completion_node.h"
#include "lidar_completion/ros/segmenters.h"

namespace lidar_completion {
namespace {

using Quality = lidar_completion::CompletionQuality;

std::string mode() {
  std::string m;
  ros::NodeHandle("~").param<std::string>("mode", m, "replay");
  return m;
}

/// Polls `done` (under `m`, every 0.1 s of wall time) until it holds or `seconds` have passed.
void waitFor(std::mutex& m, double seconds, const std::function<bool()>& done) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> l(m);
      if (done())
        return;
    }
    ros::WallDuration(0.1).sleep();
  }
}

/// The node projects onto the measured surface by default: each published completion is what a
/// CompletionPipeline with the node's default settings makes of the same input (the network is
/// deterministic at one thread, as each of the node's objects runs), and differs from the
/// network's own points. `offset`: target frame minus sensor frame (a translation here). Only
/// objects completed from their sweep alone are compared, over every sweep the test saw with its
/// input (the pipeline here has no track memory, and on a loaded machine the first output the
/// test receives may not be the node's first: a track seen before is completed with its earlier
/// sweeps, track_accumulation).
void expectTheDefaultSurfaceProjection(
    const std::string& model,
    const std::map<double, lidar_completion::SegmentedObjectArrayConstPtr>& inputs,
    const std::map<double, lidar_completion::CompletedObjectArrayConstPtr>& outputs,
    const Eigen::Vector3d& offset) {
  const CompletionNodeConfig defaults;
  ASSERT_TRUE(defaults.surface_projection.enabled());
  CompleterConfig projected_config;
  projected_config.model_path = model;
  projected_config.surface_projection = defaults.surface_projection;
  CompleterConfig raw_config = projected_config;
  raw_config.surface_projection.radius = 0;
  CompletionPipeline projected(Completer::load(projected_config), nullptr, defaults.pipeline);
  CompletionPipeline raw(Completer::load(raw_config), nullptr, defaults.pipeline);
  std::size_t compared = 0, moved = 0, points = 0;
  for (const auto& [stamp, out_ptr] : outputs) {
    if (!inputs.count(stamp))
      continue;
    const lidar_completion::SegmentedObjectArray& in = *inputs.at(stamp);
    const lidar_completion::CompletedObjectArray& out = *out_ptr;
    for (const auto& o : out.objects) {
      if (o.quality.sweeps_accumulated > 1)
        continue;
      const auto input = std::find_if(in.objects.begin(), in.objects.end(),
                                      [&](const auto& i) { return i.track_id == o.track_id; });
      ASSERT_NE(input, in.objects.end());
      PointCloud measured, published;
      ASSERT_TRUE(fromMessage(input->cloud, measured, nullptr).ok());
      ASSERT_TRUE(fromMessage(o.cloud, published, nullptr).ok());
      const OrientedBox box = boxFromMessage(input->box_pose, input->box_size);
      const ObjectResult mine = projected.process(measured, box, -1, 0.0);
      const ObjectResult network = raw.process(measured, box, -1, 0.0);
      ASSERT_EQ(mine.completed.size(), published.size());
      double worst = 0;
      for (std::size_t k = 0; k < published.size(); ++k) {
        worst = std::max(worst, (mine.completed[k] + offset - published[k]).norm());
        moved += (network.completed[k] - mine.completed[k]).norm() > 1e-3;  // metres
      }
      EXPECT_LT(worst, 1e-3) << "track " << o.track_id << ": not the default projection's output";
      points += published.size();
      ++compared;
    }
  }
  EXPECT_GT(compared, 0u);
  // Objects completed from their sweep alone are often new, sparse and far ones, with little
  // surface to project onto: 5% of their points move on this bag (session 37), more on the
  // first sweep alone. A node that does not project moves none.
  EXPECT_GT(moved * 50, points) << "the projection moved under 2% of the points by 1 mm";
  std::cout << "default surface projection: " << compared << " objects match, " << moved << " of "
            << points << " points moved by more than 1 mm from the network's" << std::endl;
}

TEST(Completion, ReplayEveryObjectInGivesOneCompletionOut) {
  if (mode() != "replay")
    GTEST_SKIP();
  ros::NodeHandle nh, pnh("~");
  int frames = 20;
  pnh.param("frames", frames, frames);
  std::mutex m;
  std::map<double, lidar_completion::SegmentedObjectArrayConstPtr> inputs;
  std::map<double, lidar_completion::CompletedObjectArrayConstPtr> outputs;
  std::map<double, lidar_completion::CompletionDiagnosticsConstPtr> diags;
  bool saw_diagnostics = false;
  auto s1 = nh.subscribe<lidar_completion::SegmentedObjectArray>(
      "/kitti/objects_segmented", 100, [&](const auto& x) {
        std::lock_guard<std::mutex> l(m);
        inputs[x->header.stamp.toSec()] = x;
      });
  std::vector<double> output_wall_times;  // for the rate check (hztest measures in sim time)
  auto s2 = nh.subscribe<lidar_completion::CompletedObjectArray>(
      "/completed_objects", 100, [&](const auto& x) {
        std::lock_guard<std::mutex> l(m);
        outputs[x->header.stamp.toSec()] = x;
        output_wall_times.push_back(ros::WallTime::now().toSec());
      });
  auto s3 = nh.subscribe<lidar_completion::CompletionDiagnostics>(
      "/completion_diagnostics", 100, [&](const auto& x) {
        std::lock_guard<std::mutex> l(m);
        diags[x->header.stamp.toSec()] = x;
      });
  auto s4 = nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10, [&](const auto& x) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& s : x->status)
      saw_diagnostics = saw_diagnostics || s.name.find("completion") != std::string::npos;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  waitFor(m, 110, [&] { return static_cast<int>(outputs.size()) >= frames && saw_diagnostics; });
  ros::WallDuration(1.0).sleep();
  spinner.stop();
  std::lock_guard<std::mutex> l(m);
  ASSERT_GE(static_cast<int>(outputs.size()), frames);
  EXPECT_TRUE(saw_diagnostics) << "no completion status on /diagnostics";
  // Wall-clock rate of the outputs during the 10 Hz replay: the median gap between consecutive
  // completed_objects (robust to the start and to a queue drained after the bag ends).
  double min_rate_hz = 7.0;
  pnh.param("min_rate_hz", min_rate_hz, min_rate_hz);
  std::vector<double> gaps;
  for (std::size_t k = 1; k < output_wall_times.size(); ++k)
    gaps.push_back(output_wall_times[k] - output_wall_times[k - 1]);
  std::sort(gaps.begin(), gaps.end());
  ASSERT_FALSE(gaps.empty());
  const double rate_hz = 1.0 / std::max(1e-6, gaps[gaps.size() / 2]);
  RecordProperty("output_rate_hz", std::to_string(rate_hz));
  std::cout << "completed_objects at " << rate_hz << " Hz (wall clock, median gap)" << std::endl;
  EXPECT_GE(rate_hz, min_rate_hz) << "the completion node does not keep up with the 10 Hz replay";
  EXPECT_LE(rate_hz, 10.0 * 1.5) << "more outputs than sweeps";
  std::size_t completed = 0, with_consistency = 0, checked = 0, settled = 0, fresh = 0;
  std::map<std::int64_t, double> first_seen;  // track -> first input stamp
  for (const auto& [t, out] : outputs) {
    // This node's three subscriptions connect at slightly different times: a stamp whose input or
    // diagnostics it did not see is skipped, and most stamps must be complete.
    if (!inputs.count(t) || !diags.count(t))
      continue;
    ++checked;
    const auto& in = *inputs[t];
    const auto& d = *diags[t];
    EXPECT_EQ(out->header.stamp, in.header.stamp);
    EXPECT_EQ(out->header.frame_id, "base_link");
    ASSERT_EQ(d.objects.size(), in.objects.size()) << "one diagnostic per input object";
    EXPECT_EQ(d.dropped_inputs, 0u) << "queue_size 100: nothing may be dropped";
    std::size_t ok = 0;
    for (const auto& q : d.objects)
      ok += q.status == Quality::STATUS_OK || q.status == Quality::STATUS_LOW_QUALITY;
    EXPECT_EQ(out->objects.size(), ok);
    EXPECT_EQ(ok, in.objects.size()) << "every valid object is completed";
    std::map<std::int64_t, const lidar_completion::SegmentedObject*> by_track;
    for (const auto& o : in.objects)
      by_track[o.track_id] = &o;
    for (std::size_t i = 0; i < d.objects.size(); ++i) {
      const auto& q = d.objects[i];
      EXPECT_EQ(q.points_in, in.objects[i].cloud.width);
      EXPECT_GE(q.fidelity, 0.0);
      EXPECT_GT(q.latency_ms, 0.0);
      EXPECT_LT(q.fidelity, 1.0);
      with_consistency += q.consistency >= 0;
      // The gate is on: every completed object has its decision.
      EXPECT_TRUE(q.mmd_gate == Quality::MMD_WITHIN || q.mmd_gate == Quality::MMD_EXCEEDED)
          << "object " << i << " of sweep " << t << " has no gate decision";
      // Exact values per track: a track seen for 1.5 s should have one at most 2 s old. Under
      // load the node computes one per sweep only (the sweeps come first), and the 20-30 tracks
      // that appear at the start then wait their turn: most, not all, are checked.
      const double first = first_seen.emplace(d.track_ids[i], t).first->second;
      if (t - first >= 1.5) {
        ++settled;
        fresh += q.mmd >= 0 && q.mmd_age >= 0 && q.mmd_age <= 2.0;
        EXPECT_LE(q.mmd_age, 2.0) << "track " << d.track_ids[i];
      }
    }
    for (const auto& o : out->objects) {
      ++completed;
      EXPECT_EQ(o.cloud.width, 2048u);
      EXPECT_EQ(o.header.frame_id, "base_link");
      ASSERT_TRUE(by_track.count(o.track_id));
      // target_frame: base_link = velo_link + (0.81, -0.32, 0.80) (the bag's static TF).
      const auto& b = by_track[o.track_id]->box_pose.position;
      EXPECT_NEAR(o.box_pose.position.x, b.x + 0.81, 1e-3);
      EXPECT_NEAR(o.box_pose.position.y, b.y - 0.32, 1e-3);
      EXPECT_NEAR(o.box_pose.position.z, b.z + 0.80, 1e-3);
      // The completion sits on its object.
      PointCloud points;
      ASSERT_TRUE(fromMessage(o.cloud, points, nullptr).ok());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : points)
        mean += p;
      mean /= static_cast<double>(points.size());
      EXPECT_LT(std::hypot(mean.x() - (b.x + 0.81), mean.y() - (b.y - 0.32)),
                0.5 * by_track[o.track_id]->box_size.x + 0.5);
    }
  }
  EXPECT_GE(checked, static_cast<std::size_t>(frames) * 3 / 4) << "stamps seen on all three topics";
  std::string model;
  pnh.param<std::string>("model", model, "");
  ASSERT_FALSE(model.empty()) << "the test needs ~model, the node's model";
  expectTheDefaultSurfaceProjection(model, inputs, outputs, {0.81, -0.32, 0.80});
  EXPECT_GT(completed, static_cast<std::size_t>(frames));
  EXPECT_GT(with_consistency, completed / 2) << "Consistency is computed for tracks seen before";
  EXPECT_GT(settled, 0u) << "no track was seen for 1.5 s: the age check did not run";
  std::cout << fresh << " of " << settled << " objects of tracks seen for 1.5 s have an exact MMD "
            << "value at most 2 s old" << std::endl;
  EXPECT_GE(fresh * 2, settled) << "exact MMD values are not refreshed";
}

sensor_msgs::PointCloud2 validCloud(int n = 300) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointCloud points;
  for (int i = 0; i < n; ++i)
    points.push_back({12 + 4.4 * u(rng), 2 + 1.8 * u(rng), -1.0 + 1.4 * u(rng)});
  std_msgs::Header h;
  h.frame_id = "velo_link";
  h.stamp = ros::Time::now();
  return toMessage(points, h);
}

/// Two faces of a 4.4 x 1.8 x 1.4 m box 12 m ahead, as a sensor sees a car from its side and
/// front: the side at y = 1.1, the front at x = 14.2 (velo_link).
sensor_msgs::PointCloud2 sideAndFront(int n = 600) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointCloud points;
  for (int i = 0; i < n; ++i) {
    if (i % 4 == 0)
      points.push_back({14.2, 2 + 1.8 * u(rng), -1.0 + 1.4 * u(rng)});
    else
      points.push_back({12 + 4.4 * u(rng), 1.1, -1.0 + 1.4 * u(rng)});
  }
  std_msgs::Header h;
  h.frame_id = "velo_link";
  h.stamp = ros::Time::now();
  return toMessage(points, h);
}

/// Points of a published cloud (base_link: velo_link + 0.81, -0.32, 0.80) on the side face.
std::size_t pointsOnTheSide(const sensor_msgs::PointCloud2& completed) {
  PointCloud points;
  if (!fromMessage(completed, points, nullptr).ok())
    return 0;
  std::size_t on_side = 0;
  for (const auto& p : points)
    on_side += std::abs(p.y() - (1.1 - 0.32)) < 1e-4;
  return on_side;
}

/// surface_projection_radius reconfigured: 0 publishes the network's own points, none of which
/// lies exactly on the measured side; 0.05 projects those near it onto it.
template <typename Reconfigure, typename Send>
void expectProjectionReconfigured(Reconfigure& reconfigure, Send& sendAndWait, std::mutex& m,
                                  const sensor_msgs::PointCloud2& last_completed) {
  const auto onSideAt = [&](double radius) {
    reconfigure({{"surface_projection_radius", radius}}, {});
    const Quality q = sendAndWait(sideAndFront());
    EXPECT_EQ(q.status, Quality::STATUS_OK) << q.status_text;
    ros::WallDuration(0.5).sleep();
    std::lock_guard<std::mutex> l(m);
    return pointsOnTheSide(last_completed);
  };
  const std::size_t raw = onSideAt(0.0), projected = onSideAt(0.05);
  std::cout << "points on the measured side: " << raw << " (radius 0), " << projected
            << " (radius 0.05)" << std::endl;
  EXPECT_LT(raw, 20u);
  EXPECT_GT(projected, 200u);
}

// --- mode clusters (completion_clusters.test) ----------------------------------------------------

/// xy distance from `p` (velo_link) to the nearest track box centre of the sweep.
double distanceToNearestTrack(const lidar_completion::TrackedObjectArray& tracks,
                              const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : tracks.objects)
    best = std::min(best, std::hypot(t.box_pose.position.x - p.x(), t.box_pose.position.y - p.y()));
  return best;
}

TEST(Completion, ClustersTheCompletedCarsSitOnTheTrackedCars) {
  if (mode() != "clusters")
    GTEST_SKIP();
  ros::NodeHandle nh, pnh("~");
  int frames = 10;
  pnh.param("frames", frames, frames);
  std::mutex m;
  std::map<double, lidar_completion::TrackedObjectArrayConstPtr> tracks;
  std::map<double, lidar_completion::CompletedObjectArrayConstPtr> outputs;
  auto s1 =
      nh.subscribe<lidar_completion::TrackedObjectArray>("/kitti/tracks", 100, [&](const auto& x) {
        std::lock_guard<std::mutex> l(m);
        tracks[x->header.stamp.toSec()] = x;
      });
  auto s2 = nh.subscribe<lidar_completion::CompletedObjectArray>(
      "/completed_objects", 100, [&](const auto& x) {
        std::lock_guard<std::mutex> l(m);
        outputs[x->header.stamp.toSec()] = x;
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  waitFor(m, 110, [&] { return static_cast<int>(outputs.size()) >= frames; });
  spinner.stop();
  std::lock_guard<std::mutex> l(m);
  // The segmenter keeps the newest sweep only, so on a loaded machine a sweep may be missed in
  // every loop of the bag (session 37: 29 of 30 with two trainings beside the tests); 9 in 10
  // still say it keeps up, and the shares below are over the sweeps that came.
  ASSERT_GE(static_cast<int>(outputs.size()) * 10, frames * 9)
      << "completions of cluster objects missing";
  // Each completed car's centroid and box centre (base_link = velo_link + (0.81, -0.32, 0.80))
  // against the tracked cars of its sweep: near cars must sit on one. On this bag (opencity's
  // four toy cars, mostly seen whole within 20 m) 0.90 of them do and 0.89 of their boxes over
  // all 30 sweeps (frames 30: since session 27 the segmenter keeps up with the bag, and the
  // first 10 sweeps alone give 0.78-0.80; before, it segmented every third sweep of the loop);
  // what the boxes change on the reviewed library's cars is measured in docs/DATA.md.
  const Eigen::Vector3d velo_in_base(0.81, -0.32, 0.80);
  std::size_t near = 0, on_a_car = 0, box_on_a_car = 0, completed = 0, with_consistency = 0,
              accumulated = 0, tracked = 0;
  for (const auto& [t, out] : outputs) {
    if (!tracks.count(t))
      continue;
    for (const auto& o : out->objects) {
      ++completed;
      // The segmenter's box tracker gives ids (not to a sweep it gets just after the looped bag's
      // clock jumped back: TF is cleared then), so a car seen again has a Consistency, and a
      // parked car (in the bag's world frame: kitti_replay.launch's fixed_frame) is completed
      // from its recent sweeps.
      tracked += o.track_id >= 0;
      with_consistency += o.quality.consistency >= 0;
      accumulated += o.quality.sweeps_accumulated > 1;
      EXPECT_EQ(o.object_class, "Car");
      EXPECT_EQ(o.cloud.width, 2048u);
      PointCloud points;
      ASSERT_TRUE(fromMessage(o.cloud, points, nullptr).ok());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : points)
        mean += p;
      mean = mean / static_cast<double>(points.size()) - velo_in_base;
      if (std::hypot(mean.x(), mean.y()) > 20)
        continue;
      ++near;
      on_a_car += distanceToNearestTrack(*tracks[t], mean) < 0.6;
      const Eigen::Vector3d box_centre =
          Eigen::Vector3d(o.box_pose.position.x, o.box_pose.position.y, o.box_pose.position.z) -
          velo_in_base;
      box_on_a_car += distanceToNearestTrack(*tracks[t], box_centre) < 0.5;
    }
  }
  ASSERT_GT(near, 20u);
  EXPECT_GT(tracked, completed * 4 / 5) << "cluster objects without track ids";
  EXPECT_GT(with_consistency, completed / 2) << "cluster tracks without Consistency";
  EXPECT_GT(accumulated, completed / 4) << "parked cars not completed from their sweeps";
  std::printf(
      "clusters: %zu of %zu completions tracked, %zu with a Consistency, %zu "
      "accumulated\n",
      tracked, completed, with_consistency, accumulated);
  const double share = static_cast<double>(on_a_car) / static_cast<double>(near);
  const double box_share = static_cast<double>(box_on_a_car) / static_cast<double>(near);
  std::printf(
      "clusters: %zu cars completed, %zu within 20 m, %.2f of them centred within 0.6 m "
      "of a tracked car, %.2f of their boxes within 0.5 m\n",
      completed, near, share, box_share);
  RecordProperty("share_on_a_car", std::to_string(share));
  RecordProperty("box_share_on_a_car", std::to_string(box_share));
  EXPECT_GE(share, 0.8) << "completions of cluster boxes off their cars";
  EXPECT_GE(box_share, 0.8) << "the cluster segmenter's boxes off their cars";
}

// Parameters of the wrong type or out of range stop the node at start with the parameter's name
// (roscpp's param() alone would fall back to the default without a word). Read through the
// node's own config reader from a scratch namespace of the real parameter server.
TEST(Completion, ParametersOfTheWrongTypeOrOutOfRangeAreRefusedByName) {
  if (mode() != "bad_input")
    GTEST_SKIP();
  struct Case {
    std::string name;
    XmlRpc::XmlRpcValue value;
  };
  const std::vector<Case> cases{
      {"num_threads", XmlRpc::XmlRpcValue("two")},
      {"num_threads", XmlRpc::XmlRpcValue(4000)},
      {"queue_size", XmlRpc::XmlRpcValue(2.5)},
      {"max_fidelity", XmlRpc::XmlRpcValue("low")},
      {"compute_mmd", XmlRpc::XmlRpcValue(1)},
      {"model_path", XmlRpc::XmlRpcValue(3)},
      {"tf_timeout", XmlRpc::XmlRpcValue(1e9)},
      {"max_objects_per_message", XmlRpc::XmlRpcValue(0)},
      {"max_points_per_message", XmlRpc::XmlRpcValue(10)},
      {"mmd_refresh", XmlRpc::XmlRpcValue("sometimes")},
      {"mmd_budget_ms", XmlRpc::XmlRpcValue(-5.0)},
      {"max_mmd_age", XmlRpc::XmlRpcValue("old")},
      {"surface_projection_radius", XmlRpc::XmlRpcValue(-0.1)},
      {"surface_projection_radius", XmlRpc::XmlRpcValue("far")},
      {"surface_projection_mirror", XmlRpc::XmlRpcValue(0.5)},
      {"surface_projection_max_points", XmlRpc::XmlRpcValue(-1)},
      {"surface_projection_max_points", XmlRpc::XmlRpcValue(3)},
      {"surface_projection_max_points", XmlRpc::XmlRpcValue("many")},
      {"fit_vehicle_boxes", XmlRpc::XmlRpcValue("yes")},
      {"track_accumulation", XmlRpc::XmlRpcValue("yes")},
      {"track_accumulation_window_s", XmlRpc::XmlRpcValue(0.0)},
      {"track_accumulation_voxel_size", XmlRpc::XmlRpcValue(-0.1)},
      {"track_accumulation_max_points", XmlRpc::XmlRpcValue(0)},
      {"track_accumulation_max_size_change", XmlRpc::XmlRpcValue(0.0)},
      {"track_accumulation_max_heading_change_deg", XmlRpc::XmlRpcValue(-1.0)},
      {"track_accumulation_max_speed_mps", XmlRpc::XmlRpcValue("fast")},
      {"track_accumulation_max_box_jitter_m", XmlRpc::XmlRpcValue(-0.1)},
      {"track_accumulation_max_box_jitter_deg", XmlRpc::XmlRpcValue("some")},
      {"track_accumulation_max_parked_speed_mps", XmlRpc::XmlRpcValue(-1.0)},
      {"track_accumulation_fixed_frame", XmlRpc::XmlRpcValue(5)},
      {"track_accumulation_parked_only", XmlRpc::XmlRpcValue("sometimes")},
      {"parked_box_refit", XmlRpc::XmlRpcValue("yes")},
      {"parked_box_refit_max_heading_change_deg", XmlRpc::XmlRpcValue(120.0)},
      {"parked_box_refit_max_center_shift_m", XmlRpc::XmlRpcValue(0.0)},
      {"classes", XmlRpc::XmlRpcValue("Car")}};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    SCOPED_TRACE(c.name + " = " + XmlRpc::XmlRpcValue(c.value).toXml());
    const std::string ns = "/lc_bad_params_" + std::to_string(k);
    ros::NodeHandle pnh(ns);
    pnh.setParam("model_path", "/some/model.pt");
    pnh.setParam(c.name, c.value);
    try {
      CompletionNodeConfig::fromParameters(pnh);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("~" + c.name), std::string::npos) << e.what();
    }
  }
}

/// The number of diagnostics received so far, under their lock.
std::size_t countReceived(std::mutex& m, const std::vector<Quality>& received) {
  std::lock_guard<std::mutex> l(m);
  return received.size();
}

/// Waits up to 20 s for at least `wanted` diagnostics; false when they did not come.
bool waitForDiagnostics(std::mutex& m, const std::vector<Quality>& received, std::size_t wanted) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20);
  while (countReceived(m, received) < wanted) {
    if (ros::WallTime::now() >= deadline)
      return false;
    ros::WallDuration(0.02).sleep();
  }
  return true;
}

/// A car-sized box at (12, 2, -1) in velo_link with validCloud's points.
lidar_completion::SegmentedObject carObject(const std_msgs::Header& header, std::int64_t track,
                                            int points = 300) {
  lidar_completion::SegmentedObject o;
  o.header = header;
  o.cloud = validCloud(points);
  o.cloud.header = header;
  o.box_pose.position.x = 12;
  o.box_pose.position.y = 2;
  o.box_pose.position.z = -1;
  o.box_pose.orientation.w = 1;
  o.box_size.x = 4.4;
  o.box_size.y = 1.8;
  o.box_size.z = 1.4;
  o.object_class = "Car";
  o.track_id = track;
  return o;
}

/// Publishes the static base_link -> velo_link transform (translation in metres).
void sendVeloTransform(tf2_ros::StaticTransformBroadcaster& static_tf, double x, double y,
                       double z) {
  geometry_msgs::TransformStamped velo;
  velo.header.stamp = ros::Time::now();
  velo.header.frame_id = "base_link";
  velo.child_frame_id = "velo_link";
  velo.transform.translation.x = x;
  velo.transform.translation.y = y;
  velo.transform.translation.z = z;
  velo.transform.rotation.w = 1.0;
  static_tf.sendTransform(velo);
}

/// Waits up to `seconds` for a subscriber of `pub`; true when one is there.
bool waitForSubscriber(const ros::Publisher& pub, double seconds) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  return pub.getNumSubscribers() > 0;
}

/// One message of three cars and a pedestrian against max_objects_per_message 2 (the launch
/// file's) and classes [Car]: the pedestrian is skipped and counted, the first two cars are
/// completed, the third is reported as a message limit, all three in order.
void expectMessageBudgetReported(ros::NodeHandle& nh, std::mutex& m,
                                 const std::vector<Quality>& received,
                                 const std::size_t& skipped_class) {
  ros::Publisher pub = nh.advertise<lidar_completion::SegmentedObjectArray>("/objects", 10);
  ASSERT_TRUE(waitForSubscriber(pub, 10)) << "the node does not subscribe to /objects";
  lidar_completion::SegmentedObjectArray message;
  message.header.frame_id = "velo_link";
  message.header.stamp = ros::Time::now();
  for (int k = 0; k < 3; ++k) {
    lidar_completion::SegmentedObject o = carObject(message.header, 100 + k);
    message.objects.push_back(o);
    if (k == 0) {
      o.object_class = "Pedestrian";
      message.objects.push_back(o);
    }
  }
  const std::size_t before = countReceived(m, received);
  const std::size_t skipped_before = [&] {
    std::lock_guard<std::mutex> l(m);
    return skipped_class;
  }();
  pub.publish(message);
  waitForDiagnostics(m, received, before + 3);
  std::lock_guard<std::mutex> l(m);
  ASSERT_GE(received.size(), before + 3) << "one diagnostic per object of the message";
  for (std::size_t k = 0; k < 2; ++k) {
    const std::uint8_t st = received[before + k].status;
    EXPECT_TRUE(st == Quality::STATUS_OK || st == Quality::STATUS_LOW_QUALITY)
        << k << ": " << received[before + k].status_text;
  }
  EXPECT_EQ(received[before + 2].status, Quality::STATUS_TOO_MANY_POINTS);
  EXPECT_EQ(skipped_class, skipped_before + 1) << "the pedestrian, skipped and counted";
  EXPECT_NE(received[before + 2].status_text.find("message limit"), std::string::npos)
      << received[before + 2].status_text;
}

/// keep_measured_points switched on: the published cloud is the network's 2,048 points, then the
/// input's, marked 0 / 1 by a `measured` field; Fidelity stays the network's own (not ~0).
template <typename Reconfigure, typename Send>
void expectMeasuredPointsKept(Reconfigure& reconfigure, Send& sendAndWait, std::mutex& m,
                              const sensor_msgs::PointCloud2& last_completed) {
  reconfigure({}, {{"keep_measured_points", true}});
  const sensor_msgs::PointCloud2 input = validCloud();
  const Quality q = sendAndWait(input);
  ASSERT_EQ(q.status, Quality::STATUS_OK) << q.status_text;
  EXPECT_EQ(q.points_out, 2048u);
  EXPECT_EQ(q.points_measured, input.width);
  EXPECT_GT(q.fidelity, 1e-7) << "Fidelity of the network's points, not of the measured ones";
  ros::WallDuration(0.5).sleep();
  std::lock_guard<std::mutex> l(m);
  ASSERT_EQ(last_completed.width, 2048u + input.width);
  ASSERT_EQ(last_completed.fields.size(), 4u);
  EXPECT_EQ(last_completed.fields[3].name, "measured");
  float first, last;
  std::memcpy(&first, last_completed.data.data() + 12, 4);
  std::memcpy(&last, last_completed.data.data() + last_completed.data.size() - 4, 4);
  EXPECT_EQ(first, 0.0f);
  EXPECT_EQ(last, 1.0f);
  float x_last, x_input_last;  // the input's last point closes the cloud (same frame here)
  std::memcpy(&x_last, last_completed.data.data() + last_completed.data.size() - 16, 4);
  std::memcpy(&x_input_last, input.data.data() + input.data.size() - 12, 4);
  EXPECT_NEAR(x_last, x_input_last + 0.81f, 1e-4) << "velo_link -> base_link adds 0.81 m in x";
}

/// point_support switched on (with keep_measured_points): every point carries seen_distance and
/// mirror_distance after `measured`; the measured points are 0 m from the scan, the network's
/// points are not all on it, and no distance is negative or non-finite.
template <typename Reconfigure, typename Send>
void expectPointSupport(Reconfigure& reconfigure, Send& sendAndWait, std::mutex& m,
                        const sensor_msgs::PointCloud2& last_completed) {
  reconfigure({}, {{"keep_measured_points", true}, {"point_support", true}});
  const sensor_msgs::PointCloud2 input = validCloud();
  const Quality q = sendAndWait(input);
  ASSERT_EQ(q.status, Quality::STATUS_OK) << q.status_text;
  ros::WallDuration(0.5).sleep();
  std::lock_guard<std::mutex> l(m);
  ASSERT_EQ(last_completed.width, 2048u + input.width);
  ASSERT_EQ(last_completed.fields.size(), 6u);
  EXPECT_EQ(last_completed.fields[3].name, "measured");
  EXPECT_EQ(last_completed.fields[4].name, "seen_distance");
  EXPECT_EQ(last_completed.fields[5].name, "mirror_distance");
  ASSERT_EQ(last_completed.point_step, 24u);
  double network_seen = 0;
  float max_measured_seen = 0;
  for (std::uint32_t i = 0; i < last_completed.width; ++i) {
    float v[6];
    std::memcpy(v, last_completed.data.data() + i * 24, sizeof v);
    ASSERT_TRUE(std::isfinite(v[4]) && v[4] >= 0 && std::isfinite(v[5]) && v[5] >= 0) << i;
    if (v[3] == 1.0f)
      max_measured_seen = std::max(max_measured_seen, v[4]);
    else
      network_seen += v[4];
  }
  EXPECT_LT(max_measured_seen, 1e-3f) << "a measured point is on the scan";
  EXPECT_GT(network_seen / 2048, 0.01) << "the network's points are not all on the scan";
}

bool completedOk(const Quality& q) {
  return q.status == Quality::STATUS_OK || q.status == Quality::STATUS_LOW_QUALITY;
}

/// track_accumulation switched on: a track's second sweep is completed with its first sweep's
/// points (in the box frame), a heading flipped end for end or a stamp earlier than the track's
/// latest starts it afresh, and switched off again each sweep stands alone.
template <typename Reconfigure>
void expectTrackAccumulation(ros::NodeHandle& nh, Reconfigure& reconfigure, std::mutex& m,
                             const std::vector<Quality>& received) {
  ros::Publisher pub = nh.advertise<lidar_completion::SegmentedObjectArray>("/objects", 10);
  ASSERT_TRUE(waitForSubscriber(pub, 10)) << "the node does not subscribe to /objects";
  reconfigure({{"track_accumulation_window_s", 3.0}}, {{"track_accumulation", true}});
  const ros::Time start = ros::Time::now();
  auto sweep = [&](const sensor_msgs::PointCloud2& cloud, double seconds,
                   bool flipped = false) -> Quality {
    lidar_completion::SegmentedObjectArray message;
    message.header.frame_id = "velo_link";
    message.header.stamp = start + ros::Duration(seconds);
    lidar_completion::SegmentedObject o = carObject(message.header, 300);
    if (flipped) {  // the heading turned end for end: the identity check restarts the track
      o.box_pose.orientation.w = 0;
      o.box_pose.orientation.z = 1;
    }
    o.cloud = cloud;
    o.cloud.header = message.header;
    message.objects.push_back(o);
    const std::size_t before = countReceived(m, received);
    pub.publish(message);
    if (!waitForDiagnostics(m, received, before + 1)) {
      ADD_FAILURE() << "no diagnostic within 20 s";
      return Quality{};
    }
    std::lock_guard<std::mutex> l(m);
    return received[before];
  };
  Quality q = sweep(validCloud(300), 0.0);
  ASSERT_TRUE(completedOk(q)) << q.status_text;
  EXPECT_EQ(q.points_accumulated, 0u);
  EXPECT_EQ(q.sweeps_accumulated, 1u);
  q = sweep(sideAndFront(600), 0.1);
  ASSERT_TRUE(completedOk(q)) << q.status_text;
  EXPECT_EQ(q.points_in, 600u);
  EXPECT_GT(q.points_accumulated, 100u) << "the first sweep's points, one per 15 cm voxel";
  EXPECT_LE(q.points_accumulated, 256u) << "track_accumulation_max_points";
  EXPECT_EQ(q.sweeps_accumulated, 2u);
  q = sweep(sideAndFront(600), 0.2, true);
  ASSERT_TRUE(completedOk(q)) << q.status_text;
  EXPECT_EQ(q.points_accumulated, 0u) << "another car under the track's id";
  q = sweep(validCloud(300), -5.0);  // the clock went back: a bag replayed from its start
  EXPECT_EQ(q.points_accumulated, 0u);
  reconfigure({}, {{"track_accumulation", false}});
  q = sweep(sideAndFront(600), -4.9);
  EXPECT_EQ(q.points_accumulated, 0u);
  EXPECT_EQ(q.sweeps_accumulated, 1u);
}

TEST(Completion, BadInputGivesAnErrorDiagnosticAndTheNodeGoesOn) {
  if (mode() != "bad_input")
    GTEST_SKIP();
  ros::NodeHandle nh;
  tf2_ros::StaticTransformBroadcaster static_tf;
  sendVeloTransform(static_tf, 0.81, -0.32, 0.80);
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/points", 10);
  std::mutex m;
  std::vector<Quality> received;
  std::size_t skipped_class = 0;
  auto sub = nh.subscribe<lidar_completion::CompletionDiagnostics>(
      "/completion_diagnostics", 100, [&](const auto& d) {
        std::lock_guard<std::mutex> l(m);
        skipped_class += d->skipped_class;
        for (const auto& q : d->objects)
          received.push_back(q);
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(waitForSubscriber(pub, 30)) << "completion_node did not subscribe";
  ros::WallDuration(0.5).sleep();

  std::vector<std::pair<std::string, sensor_msgs::PointCloud2>> bad;
  sensor_msgs::PointCloud2 c = validCloud();
  c.width = 0;
  c.data.clear();
  c.row_step = 0;
  bad.push_back({"empty", c});
  c = validCloud();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(c.data.data() + 12 * 5 + 4, &nan, 4);
  bad.push_back({"nan", c});
  c = validCloud();
  c.fields.pop_back();  // no z
  bad.push_back({"missing_field", c});
  c = validCloud();
  c.fields[0].datatype = sensor_msgs::PointField::UINT8;
  bad.push_back({"wrong_datatype", c});
  c = validCloud();
  c.data.resize(c.data.size() - 100);
  bad.push_back({"truncated", c});
  bad.push_back({"huge", validCloud(1000000)});
  c = validCloud();
  c.header.frame_id = "mars_link";
  bad.push_back({"unknown_frame", c});
  const std::map<std::string, std::uint8_t> expected{
      {"empty", Quality::STATUS_TOO_FEW_POINTS},    {"nan", Quality::STATUS_NON_FINITE},
      {"missing_field", Quality::STATUS_BAD_CLOUD}, {"wrong_datatype", Quality::STATUS_BAD_CLOUD},
      {"truncated", Quality::STATUS_BAD_CLOUD},     {"huge", Quality::STATUS_TOO_MANY_POINTS},
      {"unknown_frame", Quality::STATUS_TF_ERROR}};
  auto sendAndWait = [&](const sensor_msgs::PointCloud2& cloud) -> Quality {
    const std::size_t before = countReceived(m, received);
    pub.publish(cloud);
    if (!waitForDiagnostics(m, received, before + 1)) {
      ADD_FAILURE() << "no diagnostic within 20 s: the node is not responding";
      return Quality{};
    }
    std::lock_guard<std::mutex> l(m);
    return received[before];
  };
  Quality q = sendAndWait(validCloud());
  EXPECT_TRUE(q.status == Quality::STATUS_OK || q.status == Quality::STATUS_LOW_QUALITY)
      << q.status_text;
  for (const auto& [name, cloud] : bad) {
    SCOPED_TRACE(name);
    q = sendAndWait(cloud);
    EXPECT_EQ(q.status, expected.at(name)) << q.status_text;
    EXPECT_FALSE(q.status_text.empty());
    q = sendAndWait(validCloud());  // the next valid cloud is completed
    EXPECT_TRUE(q.status == Quality::STATUS_OK || q.status == Quality::STATUS_LOW_QUALITY)
        << q.status_text;
    EXPECT_EQ(q.points_out, 2048u);
  }

  // dynamic_reconfigure: the gate and compute_mmd follow from the next message on.
  std::size_t completed_clouds = 0;
  sensor_msgs::PointCloud2 last_completed;
  auto completed_sub =
      nh.subscribe<sensor_msgs::PointCloud2>("/completed", 100, [&](const auto& cloud) {
        std::lock_guard<std::mutex> l(m);
        ++completed_clouds;
        last_completed = *cloud;
      });
  auto reconfigure = [&](const std::map<std::string, double>& doubles,
                         const std::map<std::string, bool>& bools,
                         const std::map<std::string, std::string>& strings = {}) {
    dynamic_reconfigure::Reconfigure srv;
    for (const auto& [name, value] : strings) {
      dynamic_reconfigure::StrParameter p;
      p.name = name;
      p.value = value;
      srv.request.config.strs.push_back(p);
    }
    for (const auto& [name, value] : doubles) {
      dynamic_reconfigure::DoubleParameter p;
      p.name = name;
      p.value = value;
      srv.request.config.doubles.push_back(p);
    }
    for (const auto& [name, value] : bools) {
      dynamic_reconfigure::BoolParameter p;
      p.name = name;
      p.value = value;
      srv.request.config.bools.push_back(p);
    }
    ASSERT_TRUE(ros::service::call("/completion/set_parameters", srv))
        << "no dynamic_reconfigure service";
  };
  const ros::WallTime wait_for_completed = ros::WallTime::now() + ros::WallDuration(10);
  while (completed_sub.getNumPublishers() == 0 && ros::WallTime::now() < wait_for_completed)
    ros::WallDuration(0.05).sleep();
  reconfigure({{"max_fidelity", 1.0}, {"max_mmd", 1.0}}, {});  // the gate open: every object ok
  q = sendAndWait(validCloud());
  EXPECT_EQ(q.status, Quality::STATUS_OK) << q.status_text;
  EXPECT_EQ(q.mmd_gate, Quality::MMD_WITHIN) << "the bank is set: the gate decides by default";
  EXPECT_EQ(q.mmd, -1.0) << "mmd_refresh budget keeps exact values per track; this has none";
  EXPECT_EQ(q.mmd_age, -1.0);
  EXPECT_GT(q.inference_ms, 0.0);
  EXPECT_GT(q.metrics_ms, 0.0);
  EXPECT_LE(q.inference_ms + q.metrics_ms, q.latency_ms);
  reconfigure({}, {}, {{"mmd_refresh", "every"}});
  q = sendAndWait(validCloud());
  EXPECT_GE(q.mmd, 0.0) << "mmd_refresh every: the exact value of every completion";
  EXPECT_EQ(q.mmd_age, 0.0);
  EXPECT_EQ(q.mmd_gate, Quality::MMD_WITHIN);
  reconfigure({{"max_mmd", 1e-6}}, {});
  q = sendAndWait(validCloud());
  EXPECT_EQ(q.mmd_gate, Quality::MMD_EXCEEDED);
  EXPECT_EQ(q.status, Quality::STATUS_LOW_QUALITY) << "the gate flags, it does not drop";
  reconfigure({{"max_mmd", 1.0}}, {{"compute_mmd", false}});
  q = sendAndWait(validCloud());
  EXPECT_EQ(q.mmd, -1.0) << "compute_mmd false: no MMD";
  EXPECT_EQ(q.mmd_gate, Quality::MMD_NOT_CHECKED);
  reconfigure({{"max_fidelity", 1e-6}}, {{"withhold_low_quality", true}});
  ros::WallDuration(0.5).sleep();
  std::size_t completed_before;
  {
    std::lock_guard<std::mutex> l(m);
    completed_before = completed_clouds;
  }
  q = sendAndWait(validCloud());
  EXPECT_EQ(q.status, Quality::STATUS_LOW_QUALITY) << "max_fidelity 1e-6 flags every object";
  ros::WallDuration(1.0).sleep();
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_EQ(completed_clouds, completed_before)
        << "a withheld object was published on `completed`";
  }
  reconfigure({{"max_fidelity", 1.0}}, {{"withhold_low_quality", false}, {"compute_mmd", true}});
  q = sendAndWait(validCloud());
  EXPECT_EQ(q.status, Quality::STATUS_OK) << q.status_text;
  EXPECT_GE(q.mmd, 0.0);
  ros::WallDuration(0.5).sleep();
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_EQ(completed_clouds, completed_before + 1) << "before " << completed_before;
  }
  expectMeasuredPointsKept(reconfigure, sendAndWait, m, last_completed);
  expectPointSupport(reconfigure, sendAndWait, m, last_completed);
  reconfigure({}, {{"keep_measured_points", false}, {"point_support", false}});
  expectProjectionReconfigured(reconfigure, sendAndWait, m, last_completed);
  expectMessageBudgetReported(nh, m, received, skipped_class);
  expectTrackAccumulation(nh, reconfigure, m, received);
  spinner.stop();
}

// --- mode abuse (completion_abuse.test) ---------------------------------------------------------

/// The process id of a node, through its XML-RPC getPid (as rosnode does); -1 if unreachable.
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, reply, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, reply, payload, false))
    return -1;
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port))
    return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_reply;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_reply) || pid_reply.size() < 3)
    return -1;
  return static_cast<int>(pid_reply[2]);
}

/// VmRSS of a process in MB; -1 when the process is gone.
double rssMb(int pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0)
      return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

/// Message i of the flood: by i, many large objects (beyond the 2,000,000-point budget),
/// degenerate boxes between valid cars, malformed clouds, an unknown frame, or plain cars and a
/// pedestrian.
lidar_completion::SegmentedObjectArray abuseMessage(int i, const ros::Time& stamp) {
  lidar_completion::SegmentedObjectArray m;
  m.header.frame_id = "velo_link";
  m.header.stamp = stamp;
  const std::int64_t track = 1000 + 10 * i;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto car = [&](int k, int points = 300) { return carObject(m.header, track + k, points); };
  if (i % 50 == 0) {  // 40 x 60,000 points: the first 33 fit the message budget
    for (int k = 0; k < 40; ++k)
      m.objects.push_back(car(k, 60000));
  } else if (i % 10 == 1) {  // degenerate boxes between valid cars
    std::vector<lidar_completion::SegmentedObject> bad(4, car(1));
    bad[0].box_size.x = 0;
    bad[1].box_pose.position.y = nan;
    bad[2].box_size.z = 1e-40;
    bad[3].box_pose.orientation.w = 0;  // a zero quaternion
    for (auto& o : bad) {
      m.objects.push_back(car(0));
      m.objects.push_back(o);
    }
    m.objects.push_back(car(2));
  } else if (i % 10 == 2) {  // malformed clouds between valid cars
    auto nan_cloud = car(1), empty = car(2), mistyped = car(3), truncated = car(4);
    const float fnan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(nan_cloud.cloud.data.data() + 16, &fnan, 4);
    empty.cloud.data.clear();
    empty.cloud.width = 0;
    empty.cloud.row_step = 0;
    mistyped.cloud.fields[1].datatype = sensor_msgs::PointField::INT8;
    truncated.cloud.data.resize(truncated.cloud.data.size() / 2);
    m.objects = {car(0), nan_cloud, empty, mistyped, truncated, car(5)};
  } else if (i % 10 == 3) {  // no transform from this frame
    m.header.frame_id = "mars_link";
    m.objects = {car(0), car(1)};
  } else {
    m.objects = {car(0), car(1), car(2)};
    m.objects[1].object_class = "Pedestrian";
  }
  return m;
}

struct Received {
  std::size_t entries = 0, skipped = 0;
  bool statuses_named = true;  ///< every failed entry has a status text
};

TEST(Completion, AbuseEveryInputIsAccountedForAndTheNodeStaysUp) {
  if (mode() != "abuse")
    GTEST_SKIP();
  ros::NodeHandle nh, pnh("~");
  const int messages = pnh.param("messages", 300);
  const double max_growth_mb = pnh.param("max_rss_growth_mb", 1500.0);
  const std::string manager = pnh.param<std::string>("manager", "/abuse_manager");
  tf2_ros::StaticTransformBroadcaster static_tf;
  sendVeloTransform(static_tf, 0, 0, 0);
  // A publisher queue as long as the flood: what roscpp's publisher drops would be lost before
  // the node (the node cannot count what never reached it).
  ros::Publisher pub = nh.advertise<lidar_completion::SegmentedObjectArray>("/objects", 100000);
  std::mutex m;
  std::map<double, Received> received;  // by stamp
  lidar_completion::CompletionDiagnostics last;
  auto sub = nh.subscribe<lidar_completion::CompletionDiagnostics>(
      "/completion_diagnostics", 100000, [&](const auto& d) {
        std::lock_guard<std::mutex> l(m);
        Received& r = received[d->header.stamp.toSec()];
        r.entries += d->objects.size();
        r.skipped += d->skipped_class;
        for (const auto& q : d->objects)
          if (q.status != Quality::STATUS_OK && q.status != Quality::STATUS_LOW_QUALITY &&
              q.status_text.empty())
            r.statuses_named = false;
        last = *d;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(waitForSubscriber(pub, 60)) << "the completion nodelet did not subscribe";
  const int pid = nodePid(manager);
  ASSERT_GT(pid, 0) << "no pid for " << manager;
  ros::WallDuration(0.5).sleep();
  auto count = [&] {
    std::lock_guard<std::mutex> l(m);
    return received.size();
  };
  auto sendOne = [&](const ros::Time& stamp) {  // one valid car, waited for
    const std::size_t before = count();
    lidar_completion::SegmentedObjectArray one;
    one.header.frame_id = "velo_link";
    one.header.stamp = stamp;
    one.objects.push_back(carObject(one.header, 1));
    pub.publish(one);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30);
    while (count() <= before && ros::WallTime::now() < deadline)
      ros::WallDuration(0.02).sleep();
    return count() > before;
  };
  const ros::Time t0 = ros::Time::now();
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(sendOne(t0 + ros::Duration(0.001 * k))) << "no answer to a valid message";
  const double rss_before = rssMb(pid);

  std::map<double, std::size_t> sent;  // stamp -> objects
  const ros::Time t1 = t0 + ros::Duration(1.0);
  for (int i = 0; i < messages; ++i) {
    const ros::Time stamp = t1 + ros::Duration(0.001 * i);
    const auto msg = abuseMessage(i, stamp);
    sent[stamp.toSec()] = msg.objects.size();
    pub.publish(msg);
  }
  // Settled: nothing new for 3 s (the node works through its queue), then past one poll of
  // roscpp's drop counts (1 s timer), then one more valid message carries the totals.
  std::size_t seen = count();
  ros::WallTime quiet_since = ros::WallTime::now();
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(150);
  while (ros::WallTime::now() - quiet_since < ros::WallDuration(3.0) &&
         ros::WallTime::now() < give_up) {
    ros::WallDuration(0.1).sleep();
    if (count() != seen) {
      seen = count();
      quiet_since = ros::WallTime::now();
    }
  }
  const double rss_after = rssMb(pid);
  ros::WallDuration(1.5).sleep();
  ASSERT_TRUE(sendOne(t1 + ros::Duration(0.001 * messages + 1.0)))
      << "the node does not answer after the flood";
  EXPECT_EQ(nodePid(manager), pid) << "the nodelet manager was restarted";

  std::lock_guard<std::mutex> l(m);
  std::size_t answered = 0, lost_objects = 0;
  for (const auto& [stamp, objects] : sent) {
    const auto it = received.find(stamp);
    if (it == received.end()) {
      lost_objects += objects;
      continue;
    }
    ++answered;
    EXPECT_EQ(it->second.entries + it->second.skipped, objects)
        << "message at " << stamp << ": one diagnostic or skip per object";
    EXPECT_TRUE(it->second.statuses_named) << "a failed object without a status text";
  }
  std::cout << "[ abuse    ] " << messages << " messages: " << answered << " answered, "
            << last.dropped_inputs << " dropped (" << last.dropped_unseen << " by roscpp), "
            << last.dropped_objects << " dropped objects of " << lost_objects << " unanswered; RSS "
            << rss_before << " -> " << rss_after << " MB" << std::endl;
  EXPECT_EQ(answered + last.dropped_inputs, static_cast<std::size_t>(messages))
      << "every input message answered or counted as dropped";
  if (last.dropped_unseen == 0)
    EXPECT_EQ(last.dropped_objects, lost_objects) << "every unanswered object counted";
  else
    EXPECT_LE(last.dropped_objects, lost_objects);
  EXPECT_GT(rss_after, 0) << "the nodelet manager is gone";
  EXPECT_LE(rss_after - rss_before, max_growth_mb) << "RSS " << rss_before << " -> " << rss_after;
  spinner.stop();
}

}  // namespace
}  // namespace lidar_completion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_completion");
  return RUN_ALL_TESTS();
}
