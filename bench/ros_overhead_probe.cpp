// ros_overhead_probe: the ROS overhead of the completion node as a C++ client sees it (not a test;
// docs/BENCHMARKS.md). It publishes single-object clouds (a car-sized box surface 12 m ahead, wall
// clock stamps) on the node's `points` input at a fixed rate, and times each from publication to
// its `completed` cloud arriving here. ROS overhead = end to end - inference - metrics (the node
// reports both per object on completion_diagnostics): both transports, validation and conversion,
// the canonical frame and back, building and publishing the messages.
// Usage (with completion.launch running, use_sim_time false):
//   rosrun lidar_completion ros_overhead_probe [--count 200] [--points 2048] [--rate 10]
//       [--input /completion/points_in] [--out probe.json]
// Prints one JSON object; exits 1 when fewer than 95% of the clouds came back.
// The floor of any ROS node that takes a PointCloud2 in and publishes one, on this machine:
//   ros_overhead_probe --relay &     (republishes each cloud from --input on /completed)
//   ros_overhead_probe --baseline    (times the round trip through it; no diagnostics needed)
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "lidar_completion/CompletionDiagnostics.h"
#include "lidar_completion/core/latency_summary.h"
#include "lidar_completion/ros/cloud_conversion.h"

namespace lc = lidar_completion;

namespace {

using Clock = std::chrono::steady_clock;

lc::PointCloud boxSurface(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> face(0, 5);
  lc::PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const int f = face(rng);
    p[f / 2] = f % 2 ? 0.5 : -0.5;
    cloud.emplace_back(12.0 + 4.4 * p.x(), 2.0 + 1.8 * p.y(), -1.0 + 1.5 * p.z());
  }
  return cloud;
}

std::string json(const lc::LatencySummary& p) {
  std::ostringstream s;
  s << "{\"mean\": " << p.mean << ", \"p50\": " << p.p50 << ", \"p90\": " << p.p90
    << ", \"p99\": " << p.p99 << ", \"max\": " << p.max << "}";
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ROS overhead of the completion node, seen from a C++ client"};
  std::size_t count = 200, points = 2048;
  double rate = 10;
  std::string input = "/completion/points_in", out;
  app.add_option("--count", count, "clouds to send")->check(CLI::PositiveNumber);
  app.add_option("--points", points, "points per cloud")->check(CLI::PositiveNumber);
  app.add_option("--rate", rate, "clouds per second")->check(CLI::PositiveNumber);
  app.add_option("--input", input, "the node's PointCloud2 input topic");
  app.add_option("--out", out, "also write the JSON here");
  bool relay = false, baseline = false;
  app.add_flag("--relay", relay, "run as the trivial relay: --input -> /completed, until stopped");
  app.add_flag("--baseline", baseline, "time the round trip through --relay instead of the node");
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);    // __name:= and the like are roscpp's
  std::reverse(args.begin(), args.end());  // CLI11 parses a reversed vector
  args.pop_back();                         // the program name
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  ros::init(argc, argv, "ros_overhead_probe", ros::init_options::AnonymousName);
  ros::NodeHandle nh;
  if (ros::Time::isSimTime()) {
    std::cerr << "ros_overhead_probe: use_sim_time is set; the probe needs wall-clock stamps\n";
    return 2;
  }

  if (relay) {
    // Deserialises and serialises each cloud as the node does; nothing else.
    ros::Publisher out_pub = nh.advertise<sensor_msgs::PointCloud2>("/completed", 10);
    ros::Subscriber in_sub = nh.subscribe<sensor_msgs::PointCloud2>(
        input, 10, [&](const sensor_msgs::PointCloud2::ConstPtr& msg) { out_pub.publish(msg); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    ros::spin();
    return 0;
  }

  std::mutex mutex;
  std::map<std::uint64_t, Clock::time_point> sent, received;
  std::map<std::uint64_t, lc::CompletionQuality> quality;
  // TCP_NODELAY as a latency-minded client would; the node's own subscriptions set it too.
  ros::Subscriber completed_sub = nh.subscribe<sensor_msgs::PointCloud2>(
      "/completed", 100,
      [&](const sensor_msgs::PointCloud2::ConstPtr& msg) {
        const auto now = Clock::now();
        std::lock_guard<std::mutex> lock(mutex);
        received[msg->header.stamp.toNSec()] = now;
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Subscriber diagnostics_sub = nh.subscribe<lc::CompletionDiagnostics>(
      "/completion_diagnostics", 100,
      [&](const lc::CompletionDiagnostics::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& q : msg->objects)
          quality[msg->header.stamp.toNSec()] = q;
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>(input, 10);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while ((pub.getNumSubscribers() == 0 || completed_sub.getNumPublishers() == 0) &&
         Clock::now() < deadline && ros::ok())
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (pub.getNumSubscribers() == 0 || completed_sub.getNumPublishers() == 0) {
    std::cerr << "ros_overhead_probe: no completion node on " << input
              << " and /completed after 30 s: start completion.launch (or --relay) first\n";
    return 2;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));

  std::vector<sensor_msgs::PointCloud2> clouds;
  std_msgs::Header header;
  header.frame_id = "velo_link";
  for (unsigned seed = 0; seed < 8; ++seed)
    clouds.push_back(lc::toMessage(boxSurface(points, seed), header));
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = Clock::now();
  for (std::size_t k = 0; k < count && ros::ok(); ++k) {
    auto msg = boost::make_shared<sensor_msgs::PointCloud2>(clouds[k % clouds.size()]);
    msg->header.stamp = ros::Time::now();
    {
      std::lock_guard<std::mutex> lock(mutex);
      sent[msg->header.stamp.toNSec()] = Clock::now();
    }
    pub.publish(msg);
    next += std::chrono::duration_cast<Clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  spinner.stop();

  std::vector<double> end_to_end, in_node, inference, metrics, overhead, transport;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [stamp, t0] : sent) {
      const auto r = received.find(stamp);
      if (r == received.end())
        continue;
      const double total = std::chrono::duration<double, std::milli>(r->second - t0).count();
      if (baseline) {
        end_to_end.push_back(total);
        continue;
      }
      const auto q = quality.find(stamp);
      if (q == quality.end())
        continue;
      end_to_end.push_back(total);
      in_node.push_back(q->second.latency_ms);
      inference.push_back(q->second.inference_ms);
      metrics.push_back(q->second.metrics_ms);
      overhead.push_back(total - q->second.inference_ms - q->second.metrics_ms);
      transport.push_back(total - q->second.latency_ms);
    }
  }
  std::ostringstream report;
  report << "{\n  \"client\": \"C++ (roscpp, TCP_NODELAY)\", \"through\": \""
         << (baseline ? "the trivial relay" : "the completion node") << "\", \"clouds\": " << count
         << ", \"points_per_cloud\": " << points << ", \"rate_hz\": " << rate
         << ", \"completed\": " << end_to_end.size()
         << ",\n  \"end_to_end_ms\": " << json(lc::summarize(end_to_end))
         << ",\n  \"in_node_ms\": " << json(lc::summarize(in_node))
         << ",\n  \"inference_ms\": " << json(lc::summarize(inference))
         << ",\n  \"metrics_ms\": " << json(lc::summarize(metrics))
         << ",\n  \"transport_and_publication_ms\": " << json(lc::summarize(transport))
         << ",\n  \"ros_overhead_ms\": " << json(lc::summarize(overhead)) << "\n}\n";
  std::cout << report.str();
  if (!out.empty())
    std::ofstream(out) << report.str();
  return end_to_end.size() * 100 >= count * 95 ? 0 : 1;
}
