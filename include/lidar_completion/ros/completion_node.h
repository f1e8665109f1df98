#pragma once
/// The completion node: one class for the nodelet (lidar_completion/CompletionNodelet) and the
/// `completion_node` executable. Subscribes `objects` (lidar_completion/SegmentedObjectArray) and
/// `points` (sensor_msgs/PointCloud2, one object per message); completes every object on a worker
/// thread (bounded queue, newest wins, drops counted; the objects of one message parallel_objects
/// at a time, published together in input order); publishes `completed` (PointCloud2 per
/// object), `completed_objects` (CompletedObjectArray), `completion_diagnostics`
/// (CompletionDiagnostics) and /diagnostics. Every completed object gets the MMD gate's exact
/// yes/no; with mmd_refresh budget, exact MMD values are computed per track after each message's
/// publication, within mmd_budget_ms and until the next message waits, and published with their
/// age on the track's next objects. Parameters: config/completion.yaml; the quality gate, MMD and
/// kept points also through dynamic_reconfigure (cfg/Completion.cfg), applied from the next input
/// message on.

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <lidar_completion/CompletedObjectArray.h>
#include <lidar_completion/CompletionConfig.h>
#include <lidar_completion/CompletionDiagnostics.h>
#include <lidar_completion/SegmentedObjectArray.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>

#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "lidar_completion/core/parallel.h"
#include "lidar_completion/core/surface_projection.h"
#include "lidar_completion/model/pipeline.h"
#include "lidar_completion/ros/cloud_conversion.h"
#include "lidar_completion/ros/subscriber_drops.h"

namespace lidar_completion {

struct CompletionNodeConfig {
  std::string model_path;  ///< required
  std::string bank_dir;    ///< MMD bank folder; "" = MMD not computed
  int num_threads = 2;  ///< threads for one message (libtorch: num_threads / parallel_objects each)
  int parallel_objects = 2;  ///< objects of one message completed at the same time
  int queue_size = 2;        ///< input messages waiting for the worker (newest wins)
  std::string target_frame;  ///< "" = publish in the input frame
  double tf_timeout = 0.1;   ///< seconds to wait for a transform
  /// A frame fixed in the world (odom) in which track accumulation remembers parked tracks
  /// (TrackAccumulationConfig::max_parked_speed_mps); "" = every track registered by its boxes.
  std::string track_accumulation_fixed_frame;
  bool withhold_low_quality = false;  ///< do not publish flagged objects on `completed`
  /// Per input message: objects beyond either budget are reported (too_many_points, "message
  /// limit"), not completed, so one message cannot take unbounded memory or time.
  int max_objects_per_message = 256;
  std::size_t max_points_per_message = 2'000'000;
  double mmd_budget_ms = 25;  ///< mmd_refresh budget: wall time per message for exact values
  double max_mmd_age = 2;     ///< s: older (or missing) MMD values are counted stale
  /// Object classes completed (SegmentedObject.object_class, exact names); objects of other
  /// classes are skipped and counted (CompletionDiagnostics.skipped_class). Empty = every class.
  /// The cluster segmenter names clusters below its vehicle score "Unknown".
  std::vector<std::string> classes{"Car"};
  PipelineConfig pipeline;  ///< mmd_refresh defaults to budget in the node
  /// ~surface_projection_radius: the network's points near the measured surface are projected
  /// onto it (core/surface_projection.h; 0 publishes the network's own points);
  /// ~surface_projection_mirror: the mirrored scan stands in for the unseen side;
  /// ~surface_projection_max_points: larger scans are thinned to this many for it (0: all).
  /// The defaults are the core's: on (the 10 Hz replay kept every sweep in four of five runs).
  SurfaceProjectionConfig surface_projection;
  CloudLimits cloud_limits;
  /// Reads ~parameters; throws std::invalid_argument naming the bad one.
  static CompletionNodeConfig fromParameters(const ros::NodeHandle& pnh);
  void validate() const;
};

class CompletionNode {
 public:
  /// Loads the model once. Throws std::invalid_argument (bad parameter) or ModelError (model).
  CompletionNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~CompletionNode();

 private:
  struct Job {
    lidar_completion::SegmentedObjectArrayConstPtr objects;
    sensor_msgs::PointCloud2ConstPtr cloud;
    ros::WallTime arrival;
  };
  /// One object of a message: its cloud, box, class and track.
  struct Input {
    const sensor_msgs::PointCloud2* cloud;
    std::optional<OrientedBox> box;
    std::string object_class;
    std::int64_t track_id;
  };
  /// One object's way through processJob: refused before completion (failure), or its result.
  struct Slot {
    std::optional<lidar_completion::CompletionQuality> failure;
    PointCloud points;
    ObjectResult result;
  };
  /// What the worker takes from the reconfigurable settings at the start of a message.
  struct Settings {
    PipelineConfig gate;
    bool withhold_low_quality = false;
    double mmd_budget_ms = 0;
  };
  void enqueue(Job job);
  void workerLoop();
  void processJob(const Job& job);
  Settings applySettings();
  /// The transform into target_frame for a message's header (nullopt: none needed, or error set).
  std::optional<Eigen::Isometry3d> lookupTarget(const std_msgs::Header& header, std::string* error);
  /// The input frame in track_accumulation_fixed_frame (nullopt: none set, or no transform, which
  /// is logged: the message's tracks are then registered by their boxes).
  std::optional<Eigen::Isometry3d> lookupFixed(const std_msgs::Header& header);
  /// Converts and checks each input (the message's budgets, the cloud, the transform) into slots;
  /// returns the indices of the runnable ones. `errors` counts the refusals by kind.
  std::vector<std::size_t> admit(const std::vector<Input>& inputs, const std::string& tf_error,
                                 const std_msgs::Header& header, std::vector<Slot>* slots,
                                 std::map<std::string, std::size_t>* errors);
  /// The runnable slots through the pipeline, parallel_objects at a time.
  void completeRunnable(const std::vector<Input>& inputs, const std::vector<std::size_t>& runnable,
                        double stamp_s, const std::optional<Eigen::Isometry3d>& to_fixed,
                        std::vector<Slot>* slots);
  /// One completed object's message (the cloud in the output frame with the fields `r` carries:
  /// `measured` for kept measured points, the point support; the box, the quality).
  lidar_completion::CompletedObject completedObject(
      const Input& in, const ObjectResult& r, const lidar_completion::CompletionQuality& quality,
      const std_msgs::Header& header, const std::optional<Eigen::Isometry3d>& to_target) const;
  /// What one message adds to the statistics of /diagnostics.
  struct Tally {
    std::size_t ok = 0, within = 0, exceeded = 0, stale = 0, skipped_class = 0;
    std::size_t track_restarts = 0;      ///< ObjectResult::track_restarted
    std::size_t track_jitter_gated = 0;  ///< ObjectResult::track_jitter_gated
    std::size_t track_parked = 0;        ///< ObjectResult::track_parked
    std::size_t boxes_refitted = 0;      ///< ObjectResult::box_refitted
    std::vector<double> latencies;
    std::map<std::string, std::size_t> errors;
  };
  /// The message's diagnostics (one per input, in order) and completed objects (`completed`
  /// published per object as it goes).
  void fillOutputs(const Job& job, const std::vector<Input>& inputs, const std::vector<Slot>& slots,
                   const Settings& settings, const std::optional<Eigen::Isometry3d>& to_target,
                   lidar_completion::CompletedObjectArray* out_objects,
                   lidar_completion::CompletionDiagnostics* diagnostics, Tally* tally);
  void record(const Tally& tally);
  /// Exact MMD values per track after a message (mmd_refresh budget), until the next one waits.
  void refreshMmd(double budget_ms);
  /// Reads roscpp's subscriber-queue drops on the inputs into dropped_unseen_ (diagnostics timer).
  void pollSubscriberDrops();
  void produceDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);
  void reconfigure(lidar_completion::CompletionConfig& update, uint32_t level);

  CompletionNodeConfig config_;
  std::unique_ptr<CompletionPipeline> pipeline_;
  std::unique_ptr<WorkerPool> object_pool_;  ///< parallel_objects threads, the worker's included
  ros::Publisher completed_pub_, objects_pub_, diagnostics_pub_;
  // Intake on its own queue and thread: the callbacks only enqueue, so roscpp's subscriber queue
  // (queue_size) fills only if this thread starves; what it drops then is read back from roscpp.
  ros::CallbackQueue intake_queue_;
  std::unique_ptr<ros::AsyncSpinner> intake_spinner_;
  ros::Subscriber objects_sub_, points_sub_;
  std::unique_ptr<SubscriberDrops> subscriber_drops_;  ///< polled by the diagnostics timer
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;
  std::unique_ptr<dynamic_reconfigure::Server<lidar_completion::CompletionConfig>>
      reconfigure_server_;

  // The quality gate and the surface projection as last reconfigured; the worker takes them at
  // the start of each message.
  std::mutex gate_mutex_;
  PipelineConfig gate_;
  SurfaceProjectionConfig projection_;
  bool withhold_low_quality_ = false;
  double mmd_budget_ms_ = 0;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::thread worker_;

  // Statistics for /diagnostics (under stats_mutex_).
  std::mutex stats_mutex_;
  std::size_t messages_ = 0, objects_ok_ = 0, skipped_class_ = 0, track_restarts_ = 0,
              track_jitter_gated_ = 0, track_parked_ = 0, boxes_refitted_ = 0;
  // Inputs dropped: by the node's queue (messages and their objects), and by roscpp's subscriber
  // queue before the node saw them (messages, contents unknown).
  std::size_t dropped_ = 0, dropped_objects_ = 0, dropped_unseen_ = 0;
  // The MMD gate and exact values: decisions, values refreshed, published objects whose value was
  // older than max_mmd_age or missing (stale), tracks still without a value after the last refresh.
  std::size_t gate_within_ = 0, gate_exceeded_ = 0, mmd_refreshed_ = 0, mmd_stale_ = 0,
              mmd_pending_ = 0;
  std::map<std::string, std::size_t> errors_;
  std::vector<double> latencies_ms_;  // the last 200
};

}  // namespace lidar_completion
