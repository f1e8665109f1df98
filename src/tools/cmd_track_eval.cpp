// lidar_completion track-eval: what completing a track's accumulated sweeps gives over each
// sweep alone, on a simulated drive with the cars' true boxes and tracks (the track crop path),
// or with the cluster segmenter's boxes and the box tracker's ids (the cluster path).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>

#include "commands.h"
#include "json_output.h"
#include "library_options.h"
#include "lidar_completion/core/box_tracker.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/latency_summary.h"
#include "lidar_completion/model/pipeline.h"
#include "lidar_completion/sim/drive.h"
#include "lidar_completion/sim/odometry.h"
#include "lidar_completion/sim/segmenter_evaluation.h"
#include "true_cars.h"

namespace lidar_completion::tools {
namespace {

/// One tracked car in one sweep, completed both ways and scored against the true car.
struct TrackRecord {
  std::size_t frame = 0;
  std::int64_t track_id = -1;
  std::string mesh;
  double distance = 0;           ///< box centre, xy from the sensor (m)
  std::size_t track_sweeps = 0;  ///< sweeps of the track completed so far, this one included
  std::size_t points = 0, points_accumulated = 0, sweeps_accumulated = 1;
  ChamferMetrics single, accumulated;
  double ms_single = 0, ms_accumulated = 0;  ///< the pipeline's wall time per object
  /// The cluster path only (else -1 and unscored): the box tracker's id, and the sweep alone
  /// completed from the tracker's box (`single` is from the segmenter's own box).
  std::int64_t tracker_id = -1;
  ChamferMetrics tracked_box;
  bool parked = false;        ///< the accumulating pipeline's ObjectResult::track_parked
  bool box_refitted = false;  ///< ... and its ObjectResult::box_refitted
  /// The accumulating pipeline's box against the true car's (written with the centre's offsets
  /// unsigned).
  BoxError box_error;
};

std::unique_ptr<CompletionPipeline> makePipeline(const CompleterConfig& completer,
                                                 const TrackAccumulationConfig& accumulation,
                                                 const BoxRefitConfig& refit = {}) {
  PipelineConfig config;
  config.compute_mmd = false;
  config.keep_measured_points = true;  // what was completed, after the network's points
  config.track_accumulation = accumulation;
  config.parked_box_refit = refit;
  try {
    return std::make_unique<CompletionPipeline>(Completer::load(completer), nullptr, config);
  } catch (const std::invalid_argument& e) {
    throw UserError(e.what());
  }
}

std::size_t countIf(const std::vector<TrackRecord>& records, bool TrackRecord::*field) {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(),
                                                [&](const TrackRecord& r) { return r.*field; }));
}

void writeRecords(const std::string& path, const std::vector<TrackRecord>& records) {
  std::ofstream out(path);
  if (!out)
    throw UserError("cannot write " + path);
  out << "frame,track_id,mesh,distance,track_sweeps,points,points_accumulated,sweeps_accumulated,"
         "cd_l1_single,cd_l1_accumulated,f1_single,f1_accumulated,ms_single,ms_accumulated,"
         "tracker_id,cd_l1_tracked_box,f1_tracked_box,parked,box_refitted,box_along_m,"
         "box_across_m,box_yaw_deg,box_length_m,box_width_m\n";
  for (const auto& r : records) {
    out << r.frame << ',' << r.track_id << ',' << r.mesh << ',' << r.distance << ','
        << r.track_sweeps << ',' << r.points << ',' << r.points_accumulated << ','
        << r.sweeps_accumulated << ',' << r.single.cd_l1 * 1e3 << ',' << r.accumulated.cd_l1 * 1e3
        << ',' << r.single.f_score << ',' << r.accumulated.f_score << ',' << r.ms_single << ','
        << r.ms_accumulated << ',' << r.tracker_id << ',';
    if (r.tracker_id >= 0)
      out << r.tracked_box.cd_l1 * 1e3 << ',' << r.tracked_box.f_score;
    else
      out << ',';
    const BoxError& e = r.box_error;
    out << ',' << r.parked << ',' << r.box_refitted << ',' << std::fabs(e.along) << ','
        << std::fabs(e.across) << ',' << e.yaw_deg << ',' << e.length << ',' << e.width << '\n';
  }
  if (!out)
    throw UserError("could not finish writing " + path);
}

/// Means over the records whose track_sweeps lie in [low, high].
nlohmann::json ageSummary(const std::vector<TrackRecord>& records, std::size_t low,
                          std::size_t high) {
  std::vector<double> single, accumulated, f1_single, f1_accumulated, points, added, ms_single,
      ms_accumulated, tracked, f1_tracked;
  for (const auto& r : records) {
    if (r.track_sweeps < low || r.track_sweeps > high)
      continue;
    single.push_back(r.single.cd_l1 * 1e3);
    accumulated.push_back(r.accumulated.cd_l1 * 1e3);
    f1_single.push_back(r.single.f_score);
    f1_accumulated.push_back(r.accumulated.f_score);
    points.push_back(static_cast<double>(r.points));
    added.push_back(static_cast<double>(r.points_accumulated));
    ms_single.push_back(r.ms_single);
    ms_accumulated.push_back(r.ms_accumulated);
    if (r.tracker_id >= 0) {
      tracked.push_back(r.tracked_box.cd_l1 * 1e3);
      f1_tracked.push_back(r.tracked_box.f_score);
    }
  }
  if (single.empty())
    return {{"track_sweeps", {low, high}}, {"completions", 0}};
  nlohmann::json summary = {{"track_sweeps", {low, high}},
                            {"completions", single.size()},
                            {"median_points", summarize(points).p50},
                            {"median_points_accumulated", summarize(added).p50},
                            {"cd_l1_x1e3_single", summarize(single).mean},
                            {"cd_l1_x1e3_accumulated", summarize(accumulated).mean},
                            {"f1_single", summarize(f1_single).mean},
                            {"f1_accumulated", summarize(f1_accumulated).mean},
                            {"ms_p50_single", summarize(ms_single).p50},
                            {"ms_p50_accumulated", summarize(ms_accumulated).p50},
                            {"ms_p99_single", summarize(ms_single).p99},
                            {"ms_p99_accumulated", summarize(ms_accumulated).p99}};
  if (!tracked.empty()) {  // the cluster path: the sweep alone from the tracker's box
    summary["cd_l1_x1e3_tracked_box_single"] = summarize(tracked).mean;
    summary["f1_tracked_box_single"] = summarize(f1_tracked).mean;
  }
  return summary;
}

/// A tracker's jitter: each sweep's box moved along and across itself and turned, independently
/// (normal, standard deviations in metres and degrees), the pessimistic case of an unsmoothed
/// tracker; and, with flip_probability, its heading turned end for end (a tracker that loses
/// front and back: the accumulator's identity check restarts the track then).
struct BoxJitter {
  double center_m = 0, yaw_deg = 0;
  double flip_probability = 0;
  std::uint64_t seed = 1;
  void validate() const {
    if (!(std::isfinite(center_m) && center_m >= 0) || !(std::isfinite(yaw_deg) && yaw_deg >= 0))
      throw UserError("--box-jitter-center and --box-jitter-yaw must be finite and >= 0");
    if (!(flip_probability >= 0 && flip_probability <= 1))
      throw UserError("--box-flip-probability must be in [0, 1], got " +
                      std::to_string(flip_probability));
  }
};

OrientedBox jittered(const OrientedBox& box, const BoxJitter& jitter, std::mt19937_64& rng) {
  OrientedBox out = box;
  if (jitter.center_m > 0 || jitter.yaw_deg > 0) {
    std::normal_distribution<double> unit(0.0, 1.0);
    out.center =
        box.fromBox(Eigen::Vector3d(jitter.center_m * unit(rng), jitter.center_m * unit(rng), 0.0));
    out.yaw += jitter.yaw_deg * M_PI / 180.0 * unit(rng);
  }
  // A draw of its own only when asked for, so that the jitter's draws stay those without it.
  if (jitter.flip_probability > 0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(rng) < jitter.flip_probability)
    out.yaw += M_PI;
  return out;
}

/// The network's points of a result (keep_measured_points appends what was completed after them).
PointCloud networkPoints(const ObjectResult& r) {
  return PointCloud(r.completed.begin(), r.completed.begin() + r.points_out);
}

PointCloud measuredPoints(const ObjectResult& r) {
  return PointCloud(r.completed.begin() + r.points_out, r.completed.end());
}

/// For pictures: a track's clouds at one age, in its true box's canonical frame:
/// DIR/<track>_<age>_{sweep,accumulated,single,completed}.pcd and DIR/<mesh>_truth.pcd.
struct TrackDump {
  std::string dir;
  std::size_t age = 0;  ///< 0: nothing is written
  void write(const TrackRecord& record, const TrueCar& truth, const ObjectResult& single,
             const ObjectResult& accumulated) const {
    if (dir.empty() || record.track_sweeps != age)
      return;
    const std::string stem =
        dir + "/" + std::to_string(record.track_id) + "_" + std::to_string(age) + "_";
    savePointCloud(stem + "sweep.pcd", truth.frame.toCanonical(measuredPoints(single)));
    savePointCloud(stem + "accumulated.pcd", truth.frame.toCanonical(measuredPoints(accumulated)));
    savePointCloud(stem + "single.pcd", truth.frame.toCanonical(networkPoints(single)));
    savePointCloud(stem + "completed.pcd", truth.frame.toCanonical(networkPoints(accumulated)));
    savePointCloud(dir + "/" + record.mesh + "_truth.pcd", truth.canonical);
  }
};

/// The sensor (velo_link) in the drive's world frame at `frame`: the transform a robot's TF gives
/// from the sensor into odom (the drive's ego does not turn).
Eigen::Isometry3d sensorInWorld(const DriveSimulator& drive, const DriveFrame& frame) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = frame.ego_position + drive.config().velo_in_imu;
  return t;
}

/// The fields both paths' records share: the true car, the segment's points, the sweep alone
/// (`a`) and the accumulating pipeline (`b`) with their wall times, both scored against `truth`.
TrackRecord scoredRecord(std::size_t frame, const SceneObject& car, std::size_t points,
                         const ObjectResult& a, const ObjectResult& b, const TrueCar& truth) {
  TrackRecord r;
  r.frame = frame;
  r.track_id = car.track_id;
  r.mesh = car.mesh->entry.id;
  r.distance = car.box.center.head<2>().norm();
  r.points = points;
  r.points_accumulated = b.points_accumulated;
  r.sweeps_accumulated = b.sweeps_accumulated;
  r.ms_single = a.latency_ms;
  r.ms_accumulated = b.latency_ms;
  r.single = truth.score(networkPoints(a));
  r.accumulated = truth.score(networkPoints(b));
  r.parked = b.track_parked;
  r.box_refitted = b.box_refitted;
  r.box_error = boxError(b.box, car.box);
  return r;
}

/// The frame fixed in the world of the fixed-frame paths (tracking in it, parked tracks
/// remembered in it): the drive's world as a wheel odometry would estimate it (exact by default).
struct FixedFrame {
  bool accumulate = false;  ///< --fixed-frame: the accumulating pipeline is given it
  OdometryErrorConfig odometry;
};

/// Every tracked car of frames [first, first + count) with points inside its box (the track
/// crop's defaults), completed from the sweep alone and from its track's accumulated sweeps,
/// both from the same (jittered) box; scored in the true box.
std::vector<TrackRecord> completeTracks(const DriveSimulator& drive, std::size_t first,
                                        std::size_t count, CompletionPipeline& single,
                                        CompletionPipeline& accumulating, TrueClouds& clouds,
                                        const BoxCrop& crop, const BoxJitter& jitter,
                                        const TrackDump& dump, const FixedFrame& fixed) {
  std::mt19937_64 rng(jitter.seed);
  std::vector<TrackRecord> records;
  std::map<std::int64_t, std::size_t> sweeps_seen;
  DriftingOdometry odometry(fixed.odometry);
  for (std::size_t k = first; k < first + count; ++k) {
    const DriveFrame frame = drive.frame(k);
    const Eigen::Isometry3d to_odom = odometry.update(sensorInWorld(drive, frame), frame.stamp);
    const std::optional<Eigen::Isometry3d> to_fixed =
        fixed.accumulate ? std::optional<Eigen::Isometry3d>(to_odom) : std::nullopt;
    for (const SceneObject& car : frame.objects) {
      const PointCloud points = cropToBox(frame.sweep.points, car.box, crop);
      if (points.empty())
        continue;
      const OrientedBox box = jittered(car.box, jitter, rng);
      const ObjectResult a = single.process(points, box, car.track_id, frame.stamp);
      const ObjectResult b = accumulating.process(points, box, car.track_id, frame.stamp, to_fixed);
      if (!a.completedOk() || !b.completedOk())
        throw std::runtime_error("frame " + std::to_string(k) + ", track " +
                                 std::to_string(car.track_id) + ": " + a.message + " / " +
                                 b.message);
      const TrueCar truth(car, clouds);
      TrackRecord r = scoredRecord(k, car, points.size(), a, b, truth);
      r.track_sweeps = ++sweeps_seen[car.track_id];
      dump.write(r, truth, a, b);
      records.push_back(r);
    }
    std::cerr << "\rtrack-eval: sweep " << k + 1 - first << "/" << count << std::flush;
  }
  std::cerr << "\n";
  return records;
}

/// The cluster path's settings: the segmenter (config/clusters.yaml's defaults), the tracker
/// (its defaults) and how a segment is matched to its true car for scoring.
struct ClusterPath {
  /// Track in the drive's world frame (a robot's odom: the segmenter's ~tracking/frame), else
  /// in the sensor's.
  bool world_frame = false;
  ClusterSegmenterConfig segmenter;
  BoxTrackerConfig tracker;
  SegmenterEvaluationConfig matching;
};

ObjectResult processOrThrow(CompletionPipeline& pipeline, const PointCloud& points,
                            const OrientedBox& box, std::int64_t track_id, const DriveFrame& frame,
                            const std::optional<Eigen::Isometry3d>& to_fixed = std::nullopt) {
  ObjectResult r = pipeline.process(points, box, track_id, frame.stamp, to_fixed);
  if (!r.completedOk())
    throw std::runtime_error("frame " + std::to_string(frame.index) + ", tracker id " +
                             std::to_string(track_id) + ": " + r.message);
  return r;
}

/// The frame's vehicle segments (their indices) and the tracker's boxes for them, in the sensor
/// frame; tracked in the frame `to_tracking` maps the sensor's into (odom, or the identity).
std::pair<std::vector<int>, std::vector<TrackedBox>> trackVehicles(
    BoxTracker& tracker, const ClusterSegmentation& segmentation, double stamp_s,
    const Eigen::Isometry3d& to_tracking) {
  std::vector<int> vehicles;
  std::vector<OrientedBox> boxes;
  for (std::size_t s = 0; s < segmentation.segments.size(); ++s) {
    if (!segmentation.segments[s].vehicle)
      continue;
    vehicles.push_back(static_cast<int>(s));
    boxes.push_back(segmentation.segments[s].box.transformed(to_tracking));
  }
  std::vector<TrackedBox> tracked = tracker.update(boxes, stamp_s);
  const Eigen::Isometry3d to_sensor = to_tracking.inverse();
  for (auto& t : tracked)
    t.box = t.box.transformed(to_sensor);
  return {vehicles, tracked};
}

/// One car segment's record: `a` from the segmenter's box, `s` from the tracker's, `b` the
/// accumulating pipeline's, all scored against the true car.
TrackRecord clusterRecord(const DriveFrame& frame, const SceneObject& car, const TrackedBox& t,
                          std::size_t points, const ObjectResult& a, const ObjectResult& s,
                          const ObjectResult& b, TrueClouds& clouds) {
  const TrueCar truth(car, clouds);
  TrackRecord r = scoredRecord(frame.index, car, points, a, b, truth);
  r.tracker_id = t.track_id;
  r.tracked_box = truth.score(networkPoints(s));
  return r;
}

/// The cluster path (launch/robot.launch with the segmenter's tracker): every vehicle segment
/// of frames [first, first + count) goes through the box tracker and the accumulating pipeline
/// as the nodes would pass it; each car's segment (the first segment of a true car,
/// segmenter_evaluation.h) is also completed from its sweep alone, from the segmenter's box
/// (the path without a tracker) and from the tracker's box, and all three are scored against
/// the true car. track_id is the true car's, so that whole cars are resampled.
std::vector<TrackRecord> completeClusterTracks(const DriveSimulator& drive, std::size_t first,
                                               std::size_t count, CompletionPipeline& single,
                                               CompletionPipeline& accumulating, TrueClouds& clouds,
                                               const ClusterPath& path, const FixedFrame& fixed) {
  BoxTracker tracker(path.tracker);
  DriftingOdometry odometry(fixed.odometry);
  std::vector<TrackRecord> records;
  std::map<std::int64_t, std::size_t> sweeps_seen;  // per tracker id
  auto visit = [&](const DriveFrame& frame, const ClusterSegmentation& segmentation,
                   const std::vector<SegmentRecord>& added) {
    std::map<int, int> car_of_segment;
    for (const SegmentRecord& record : added)
      if (record.truth == "car")
        car_of_segment[record.segment] = record.car;
    const Eigen::Isometry3d to_odom = odometry.update(sensorInWorld(drive, frame), frame.stamp);
    const std::optional<Eigen::Isometry3d> to_fixed =
        fixed.accumulate ? std::optional<Eigen::Isometry3d>(to_odom) : std::nullopt;
    const auto [vehicles, tracked] =
        trackVehicles(tracker, segmentation, frame.stamp,
                      path.world_frame ? to_odom : Eigen::Isometry3d::Identity());
    for (std::size_t v = 0; v < vehicles.size(); ++v) {
      const Segment& segment = segmentation.segments[static_cast<std::size_t>(vehicles[v])];
      const PointCloud points = segmentPoints(frame.sweep.points, segment);
      const TrackedBox& t = tracked[v];
      const ObjectResult b =
          processOrThrow(accumulating, points, t.box, t.track_id, frame, to_fixed);
      const auto car_index = car_of_segment.find(vehicles[v]);
      if (car_index == car_of_segment.end())
        continue;
      const ObjectResult a = processOrThrow(single, points, segment.box, -1, frame);
      const ObjectResult s = processOrThrow(single, points, t.box, -1, frame);
      const SceneObject& car = frame.objects[static_cast<std::size_t>(car_index->second)];
      records.push_back(clusterRecord(frame, car, t, points.size(), a, s, b, clouds));
      records.back().track_sweeps = ++sweeps_seen[t.track_id];
    }
    std::cerr << "\rtrack-eval: sweep " << frame.index + 1 - first << "/" << count << std::flush;
  };
  evaluateClusterSegmenter(drive, first, count, path.segmenter, path.matching, visit);
  std::cerr << "\n";
  return records;
}

/// The cluster path's and the fixed frame's options (`--boxes`, `--fixed-frame`, the tracker's).
void addClusterPathOptions(CLI::App* cmd, std::string& boxes, FixedFrame& fixed,
                           TrackAccumulationConfig& accumulation, BoxRefitConfig& refit,
                           ClusterPath& clusters) {
  cmd->add_option("--boxes", boxes,
                  "The cars' true boxes and tracks (true, default: the track crop path) or the "
                  "cluster segmenter's vehicle boxes with the box tracker's ids and boxes "
                  "(clusters: the cluster path; use --clutter and its model)")
      ->check(CLI::IsMember({"true", "clusters"}));
  BoxTrackerConfig& tc = clusters.tracker;
  cmd->add_flag("--fixed-frame", fixed.accumulate,
                "Accumulation: give the pipeline the drive's world frame as the fixed frame (the "
                "node's track_accumulation_fixed_frame: parked tracks remembered there)");
  cmd->add_option("--odometry-scale-error", fixed.odometry.scale_error,
                  "With --fixed-frame (or --boxes clusters --tracking-world-frame): the world "
                  "frame as a wheel odometry estimates it, each step's distance off by this "
                  "share (default 0)");
  cmd->add_option("--odometry-yaw-drift", fixed.odometry.yaw_drift_deg_s,
                  "... and its heading drifting at this rate, degrees per second (default 0)");
  cmd->add_option("--odometry-position-jitter", fixed.odometry.position_jitter_m,
                  "... and each pose off by an independent error of this standard deviation east "
                  "and north, metres: a GNSS/INS localiser's, as KITTI's OXTS (default 0)");
  cmd->add_option("--odometry-yaw-jitter", fixed.odometry.yaw_jitter_deg,
                  "... and in heading, degrees (default 0)");
  cmd->add_option("--max-parked-speed", accumulation.max_parked_speed_mps,
                  "Accumulation with --fixed-frame: a track slower than this is parked, m/s "
                  "(default 1, the node's; 0: never)");
  cmd->add_flag("--parked-only", accumulation.parked_only,
                "Accumulation: only parked tracks use their memory (needs --fixed-frame)");
  cmd->add_flag("--refit-parked-box", refit.enabled,
                "Accumulation with --fixed-frame: a parked track's box refitted to what it has "
                "seen (the node's parked_box_refit)");
  cmd->add_option("--refit-max-heading-change", refit.max_heading_change_deg,
                  "... used only within this many degrees of the given box (default 20)");
  cmd->add_option("--refit-max-center-shift", refit.max_center_shift_m,
                  "... and this many metres of its centre (default 1.5)");
  cmd->add_flag(
      "--tracking-world-frame", clusters.world_frame,
      "Clusters: track in the drive's world frame (a robot's odom) instead of the sensor's");
  cmd->add_flag("--occlusion-aware-length", clusters.segmenter.vehicle_box.occlusion_aware_length,
                "Clusters: a vehicle's short length grown only where the sweep shows it may "
                "continue unseen (the segmenter's vehicle_box/occlusion_aware_length)");
  cmd->add_option("--tracker-max-distance", tc.max_distance,
                  "Clusters: the tracker's association gate, m (default 2)");
  cmd->add_option("--tracker-position-gain", tc.position_gain,
                  "Clusters: the tracker's centre gain in (0, 1] (default 0.5; 1: no smoothing)");
  cmd->add_option("--tracker-velocity-gain", tc.velocity_gain,
                  "Clusters: the tracker's velocity gain in [0, 1] (default 0.2)");
  cmd->add_option("--tracker-heading-gain", tc.heading_gain,
                  "Clusters: the tracker's heading gain in (0, 1] (default 0.5)");
  cmd->add_option("--tracker-size-gain", tc.size_gain,
                  "Clusters: the tracker's extent gain in (0, 1] (default 0.3)");
}

}  // namespace

Command addTrackEvalCommand(CLI::App& app) {
  struct Options : LibraryOptions {
    DriveConfig drive;
    std::size_t first = 0;
    std::string model;
    std::string records;
    std::string complete_surface = "visible";
    SurfaceProjectionConfig surface_projection;
    TrackAccumulationConfig accumulation;
    BoxCrop crop{0.0, 0.05};  // config/segmentation.yaml's
    BoxJitter jitter;
    TrackDump dump;
    std::string boxes = "true";
    ClusterPath clusters;
    FixedFrame fixed;
    BoxRefitConfig refit;
    std::string calibration =
        std::string(LC_PACKAGE_DIR) + "/config/sensors/hdl64e_s2.1_calibration.json";
  };
  auto opt = std::make_shared<Options>();
  opt->splits = {"test"};
  opt->drive.frames = 50;
  opt->drive.seed = 3;
  opt->accumulation.enabled = true;
  CLI::App* cmd = app.add_subcommand(
      "track-eval",
      "Completes every tracked car of a simulated drive from its true box twice, from the sweep's "
      "points alone and from its track's accumulated sweeps (the node's track_accumulation), and "
      "scores both against the true car (CD-L1 x1e3, F1@1%); prints JSON");
  addLibraryOptions(cmd, *opt);
  cmd->add_option("--model", opt->model, "Model manifest (.yaml) or weights")->required();
  cmd->add_option("--frames", opt->drive.frames, "Sweeps (default 50: 5 s at 10 Hz)");
  cmd->add_option("--first", opt->first, "First sweep (default 0)");
  cmd->add_option("--seed", opt->drive.seed, "Drive seed (default 3)");
  cmd->add_flag("--clutter", opt->drive.clutter, "Add pedestrians, hedges, walls and buildings");
  cmd->add_option("--window", opt->accumulation.window_s,
                  "Accumulation: seconds of sweeps kept (default 3)");
  cmd->add_option("--voxel", opt->accumulation.voxel_size,
                  "Accumulation: earlier sweeps' points kept one per cube of this side, m "
                  "(default 0.15, the node's)");
  cmd->add_option("--max-accumulated", opt->accumulation.max_points,
                  "Accumulation: earlier sweeps' points kept per track at most (default 256, the "
                  "node's)");
  cmd->add_option("--ground-clearance", opt->crop.ground_clearance,
                  "Points this far above a box's bottom face or lower are dropped, m (default "
                  "0.05, the track crop's)");
  cmd->add_option("--box-jitter-center", opt->jitter.center_m,
                  "Each sweep's box given to the pipeline moved along and across by this "
                  "standard deviation, m (default 0: the true box; the crop stays the true box's)");
  cmd->add_option("--box-jitter-yaw", opt->jitter.yaw_deg,
                  "... and turned by this standard deviation, degrees (default 0)");
  cmd->add_option("--box-flip-probability", opt->jitter.flip_probability,
                  "... and its heading turned end for end with this probability per sweep "
                  "(default 0)");
  cmd->add_option("--max-heading-change", opt->accumulation.max_heading_change_deg,
                  "Accumulation's identity check: degrees a track's box may turn between sweeps "
                  "(default 45, the node's; 180 switches the heading check off)");
  cmd->add_option("--max-box-jitter", opt->accumulation.max_box_jitter_m,
                  "Accumulation's jitter gate: box centre jitter (m, per horizontal axis) above "
                  "which a track is completed from its sweep alone (default 0.07, the node's; 0: "
                  "off)");
  cmd->add_option("--max-box-jitter-deg", opt->accumulation.max_box_jitter_deg,
                  "... and heading jitter, degrees (default 1.5; 0: off)");
  cmd->add_option("--complete-surface", opt->complete_surface,
                  "Score against the true car's visible surface (visible, default) or every "
                  "triangle (mesh)")
      ->check(CLI::IsMember({"mesh", "visible"}));
  cmd->add_option("--records", opt->records, "Also write every completion's scores to this CSV");
  cmd->add_option("--dump", opt->dump.dir,
                  "With --dump-age: write each track's clouds at that age to this folder (PCD, "
                  "the true box's canonical frame: the sweep, the accumulated points, both "
                  "completions, the truth)");
  cmd->add_option("--dump-age", opt->dump.age, "Track age (sweeps) --dump writes (default 0)");
  addClusterPathOptions(cmd, opt->boxes, opt->fixed, opt->accumulation, opt->refit, opt->clusters);
  addSurfaceProjectionOptions(cmd, opt->surface_projection);
  cmd->add_option("--threads", opt->drive.lidar.num_threads, "Ray-casting threads (default 1)");
  cmd->add_option("--calibration", opt->calibration,
                  "LiDAR calibration JSON (default: HDL-64E S2.1)");
  return [opt]() {
    const bool cluster_path = opt->boxes == "clusters";
    if (cluster_path && (opt->jitter.center_m > 0 || opt->jitter.yaw_deg > 0 ||
                         opt->jitter.flip_probability > 0 || !opt->dump.dir.empty()))
      throw UserError(
          "--boxes clusters takes the segmenter's boxes: --box-jitter-*, "
          "--box-flip-probability and --dump apply to --boxes true only");
    if (!opt->fixed.odometry.exact() && !opt->fixed.accumulate &&
        !(cluster_path && opt->clusters.world_frame))
      throw UserError(
          "--odometry-* perturb the world frame: give --fixed-frame, or --boxes clusters with "
          "--tracking-world-frame");
    if (opt->refit.enabled && !opt->fixed.accumulate)
      throw UserError("--refit-parked-box refits parked tracks' boxes: give --fixed-frame");
    opt->drive.frames += opt->first;
    opt->jitter.seed = opt->drive.seed;
    opt->fixed.odometry.jitter_seed = opt->drive.seed;
    if (!opt->dump.dir.empty()) {
      if (opt->dump.age == 0)
        throw UserError("--dump needs --dump-age (the track age whose clouds are written)");
      std::error_code error;
      std::filesystem::create_directories(opt->dump.dir, error);
      if (error)
        throw UserError("cannot create --dump folder " + opt->dump.dir + ": " + error.message());
    }
    const std::vector<LaserCalibration> lasers =
        validateAndLoadLasers(opt->drive, opt->calibration);
    try {
      opt->accumulation.validate();
      opt->crop.validate();
      opt->jitter.validate();
      opt->clusters.tracker.validate();
      opt->fixed.odometry.validate();
      opt->refit.validate();
    } catch (const std::invalid_argument& e) {
      throw UserError(e.what());
    }
    const MeshLibrary library = loadLibrary(*opt);
    const std::vector<const LibraryMesh*> meshes = library.all();
    CompleterConfig cc;
    cc.model_path = opt->model;
    cc.surface_projection = opt->surface_projection;
    const auto single = makePipeline(cc, TrackAccumulationConfig{});
    const auto accumulating = makePipeline(cc, opt->accumulation, opt->refit);
    const DriveSimulator drive(meshes, lasers, opt->drive);
    TrueClouds clouds(parseCompleteSurface(opt->complete_surface, "--complete-surface"));
    const std::size_t count = opt->drive.frames - opt->first;
    const std::vector<TrackRecord> records =
        cluster_path ? completeClusterTracks(drive, opt->first, count, *single, *accumulating,
                                             clouds, opt->clusters, opt->fixed)
                     : completeTracks(drive, opt->first, count, *single, *accumulating, clouds,
                                      opt->crop, opt->jitter, opt->dump, opt->fixed);
    if (!opt->records.empty())
      writeRecords(opt->records, records);
    nlohmann::json ages = nlohmann::json::array();
    for (auto [low, high] :
         {std::pair<std::size_t, std::size_t>{1, 1}, {2, 5}, {6, 10}, {11, 20}, {21, 1000000}})
      ages.push_back(ageSummary(records, low, high));
    printJson(
        {{"frames", opt->drive.frames - opt->first},
         {"seed", opt->drive.seed},
         {"meshes", meshes.size()},
         {"complete_surface", opt->complete_surface},
         {"boxes", opt->boxes},
         {"fixed_frame", opt->fixed.accumulate},
         {"odometry_scale_error", opt->fixed.odometry.scale_error},
         {"odometry_yaw_drift_deg_s", opt->fixed.odometry.yaw_drift_deg_s},
         {"odometry_position_jitter_m", opt->fixed.odometry.position_jitter_m},
         {"odometry_yaw_jitter_deg", opt->fixed.odometry.yaw_jitter_deg},
         {"tracking_world_frame", opt->clusters.world_frame},
         {"occlusion_aware_length", opt->clusters.segmenter.vehicle_box.occlusion_aware_length},
         {"clutter", opt->drive.clutter},
         {"window_s", opt->accumulation.window_s},
         {"voxel_size", opt->accumulation.voxel_size},
         {"max_accumulated", opt->accumulation.max_points},
         {"box_jitter_center_m", opt->jitter.center_m},
         {"box_jitter_yaw_deg", opt->jitter.yaw_deg},
         {"box_flip_probability", opt->jitter.flip_probability},
         {"max_heading_change_deg", opt->accumulation.max_heading_change_deg},
         {"max_box_jitter_m", opt->accumulation.max_box_jitter_m},
         {"max_box_jitter_deg", opt->accumulation.max_box_jitter_deg},
         {"parked_box_refit", opt->refit.enabled},
         {"refit_max_heading_change_deg", opt->refit.max_heading_change_deg},
         {"refit_max_center_shift_m", opt->refit.max_center_shift_m},
         {"parked", countIf(records, &TrackRecord::parked)},
         {"boxes_refitted", countIf(records, &TrackRecord::box_refitted)},
         {"all", ageSummary(records, 1, 1000000)},
         {"by_track_sweeps", ages}});
    return kOk;
  };
}

}  // namespace lidar_completion::tools
