#include "lidar_completion/ros/completion_node.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <optional>
#include <set>

#include "lidar_completion/core/latency_summary.h"
#include "lidar_completion/ros/parameters.h"
#include "lidar_completion/ros/tf_lookup.h"

namespace lidar_completion {
namespace {

std::uint8_t statusCode(ObjectStatus s) {
  switch (s) {
    case ObjectStatus::ok:
      return lidar_completion::CompletionQuality::STATUS_OK;
    case ObjectStatus::low_quality:
      return lidar_completion::CompletionQuality::STATUS_LOW_QUALITY;
    case ObjectStatus::too_few_points:
      return lidar_completion::CompletionQuality::STATUS_TOO_FEW_POINTS;
    case ObjectStatus::too_many_points:
      return lidar_completion::CompletionQuality::STATUS_TOO_MANY_POINTS;
    case ObjectStatus::non_finite:
      return lidar_completion::CompletionQuality::STATUS_NON_FINITE;
    case ObjectStatus::bad_box:
      return lidar_completion::CompletionQuality::STATUS_BAD_BOX;
    case ObjectStatus::inference_error:
      return lidar_completion::CompletionQuality::STATUS_INFERENCE_ERROR;
  }
  return lidar_completion::CompletionQuality::STATUS_INFERENCE_ERROR;
}

lidar_completion::CompletionQuality failure(std::uint8_t code, const std::string& text,
                                            std::size_t points_in) {
  lidar_completion::CompletionQuality q;
  q.status = code;
  q.status_text = text;
  q.fidelity = q.mmd = q.mmd_age = q.consistency = -1;
  q.mmd_gate = lidar_completion::CompletionQuality::MMD_NOT_CHECKED;
  q.points_in = static_cast<std::uint32_t>(points_in);
  q.sweeps_accumulated = 1;
  return q;
}

std::uint8_t cloudErrorStatus(CloudError error) {
  switch (error) {
    case CloudError::too_many_points:
      return lidar_completion::CompletionQuality::STATUS_TOO_MANY_POINTS;
    case CloudError::non_finite:
      return lidar_completion::CompletionQuality::STATUS_NON_FINITE;
    case CloudError::empty:
      return lidar_completion::CompletionQuality::STATUS_TOO_FEW_POINTS;
    default:
      return lidar_completion::CompletionQuality::STATUS_BAD_CLOUD;
  }
}

std::uint8_t mmdGateCode(MmdGate gate) {
  switch (gate) {
    case MmdGate::within:
      return lidar_completion::CompletionQuality::MMD_WITHIN;
    case MmdGate::exceeded:
      return lidar_completion::CompletionQuality::MMD_EXCEEDED;
    case MmdGate::not_checked:
      break;
  }
  return lidar_completion::CompletionQuality::MMD_NOT_CHECKED;
}

lidar_completion::CompletionQuality qualityOf(const ObjectResult& r, const ros::WallTime& arrival) {
  lidar_completion::CompletionQuality q;
  q.status = statusCode(r.status);
  q.status_text = r.message;
  q.fidelity = r.fidelity;
  q.mmd = r.mmd;
  q.mmd_age = r.mmd_age_s;
  q.mmd_gate = mmdGateCode(r.mmd_gate);
  q.consistency = r.consistency;
  q.points_in = static_cast<std::uint32_t>(r.points_in);
  q.points_out = static_cast<std::uint32_t>(r.points_out);
  q.points_measured = static_cast<std::uint32_t>(r.points_measured);
  q.points_accumulated = static_cast<std::uint32_t>(r.points_accumulated);
  q.sweeps_accumulated = static_cast<std::uint32_t>(r.sweeps_accumulated);
  q.latency_ms = (ros::WallTime::now() - arrival).toSec() * 1e3;
  q.inference_ms = r.inference_ms;
  q.metrics_ms = r.metrics_ms;
  return q;
}

}  // namespace

void CompletionNodeConfig::validate() const {
  if (model_path.empty())
    throw std::invalid_argument("~model_path is required");
  // Upper bounds: a typo (4000 threads, a queue of 10^9 messages) must not take the host down.
  if (num_threads < 1 || num_threads > 64)
    throw std::invalid_argument("~num_threads must be in [1, 64], got " +
                                std::to_string(num_threads));
  if (queue_size < 1 || queue_size > 10000)
    throw std::invalid_argument("~queue_size must be in [1, 10000], got " +
                                std::to_string(queue_size));
  if (parallel_objects < 1 || parallel_objects > 64)
    throw std::invalid_argument("~parallel_objects must be in [1, 64]");
  if (!(tf_timeout >= 0) || tf_timeout > 10)
    throw std::invalid_argument("~tf_timeout must be in [0, 10] s");
  if (max_objects_per_message < 1)
    throw std::invalid_argument("~max_objects_per_message must be >= 1");
  if (!(mmd_budget_ms >= 0) || mmd_budget_ms > 1000)
    throw std::invalid_argument("~mmd_budget_ms must be in [0, 1000] ms, got " +
                                std::to_string(mmd_budget_ms));
  if (!(max_mmd_age >= 0) || max_mmd_age > 3600)
    throw std::invalid_argument("~max_mmd_age must be in [0, 3600] s, got " +
                                std::to_string(max_mmd_age));
  if (max_points_per_message < pipeline.max_points)
    throw std::invalid_argument("~max_points_per_message must be >= ~max_points (" +
                                std::to_string(pipeline.max_points) + ")");
  try {
    pipeline.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("~") + e.what());
  }
  try {
    surface_projection.validate();
  } catch (const std::invalid_argument& e) {
    // The core names its field; of those, the node sets radius and max_measured_points.
    const bool points = std::string(e.what()).find("max_measured_points") != std::string::npos;
    throw std::invalid_argument(
        std::string(points ? "~surface_projection_max_points: " : "~surface_projection_radius: ") +
        e.what());
  }
}

namespace {

/// ~track_accumulation and its ~track_accumulation_* settings, validated with the node's names.
void readTrackAccumulation(const ros::NodeHandle& pnh, TrackAccumulationConfig& a) {
  a.enabled = readParam(pnh, "track_accumulation", a.enabled);
  a.window_s = readParam(pnh, "track_accumulation_window_s", a.window_s);
  a.voxel_size = readParam(pnh, "track_accumulation_voxel_size", a.voxel_size);
  a.max_points = readCount(pnh, "track_accumulation_max_points", a.max_points, 1);
  a.max_size_change = readParam(pnh, "track_accumulation_max_size_change", a.max_size_change);
  a.max_heading_change_deg =
      readParam(pnh, "track_accumulation_max_heading_change_deg", a.max_heading_change_deg);
  a.max_speed_mps = readParam(pnh, "track_accumulation_max_speed_mps", a.max_speed_mps);
  a.max_box_jitter_m = readParam(pnh, "track_accumulation_max_box_jitter_m", a.max_box_jitter_m);
  a.max_box_jitter_deg =
      readParam(pnh, "track_accumulation_max_box_jitter_deg", a.max_box_jitter_deg);
  a.max_parked_speed_mps =
      readParam(pnh, "track_accumulation_max_parked_speed_mps", a.max_parked_speed_mps);
  a.parked_only = readParam(pnh, "track_accumulation_parked_only", a.parked_only);
  try {
    a.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("~track_accumulation_") + e.what());
  }
}

/// ~parked_box_refit and its bounds, validated with the node's names.
void readParkedBoxRefit(const ros::NodeHandle& pnh, BoxRefitConfig& refit) {
  refit.enabled = readParam(pnh, "parked_box_refit", refit.enabled);
  refit.max_heading_change_deg =
      readParam(pnh, "parked_box_refit_max_heading_change_deg", refit.max_heading_change_deg);
  refit.max_center_shift_m =
      readParam(pnh, "parked_box_refit_max_center_shift_m", refit.max_center_shift_m);
  try {
    refit.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("~parked_box_refit_") + e.what());
  }
}

}  // namespace

CompletionNodeConfig CompletionNodeConfig::fromParameters(const ros::NodeHandle& pnh) {
  CompletionNodeConfig c;
  c.model_path = readParam<std::string>(pnh, "model_path", "");
  c.bank_dir = readParam<std::string>(pnh, "bank_dir", "");
  c.num_threads = readParam(pnh, "num_threads", c.num_threads);
  c.queue_size = readParam(pnh, "queue_size", c.queue_size);
  c.parallel_objects = readParam(pnh, "parallel_objects", c.parallel_objects);
  c.target_frame = readParam<std::string>(pnh, "target_frame", "");
  c.track_accumulation_fixed_frame =
      readParam<std::string>(pnh, "track_accumulation_fixed_frame", "");
  c.tf_timeout = readParam(pnh, "tf_timeout", c.tf_timeout);
  c.withhold_low_quality = readParam(pnh, "withhold_low_quality", c.withhold_low_quality);
  c.max_objects_per_message = readParam(pnh, "max_objects_per_message", c.max_objects_per_message);
  c.max_points_per_message = readCount(pnh, "max_points_per_message", c.max_points_per_message, 1);
  c.pipeline.min_points = readCount(pnh, "min_points", c.pipeline.min_points, 1);
  c.pipeline.max_points = readCount(pnh, "max_points", c.pipeline.max_points, 1);
  c.pipeline.max_fidelity = readParam(pnh, "max_fidelity", c.pipeline.max_fidelity);
  c.pipeline.max_mmd = readParam(pnh, "max_mmd", c.pipeline.max_mmd);
  c.pipeline.compute_mmd = readParam(pnh, "compute_mmd", c.pipeline.compute_mmd);
  try {
    c.pipeline.mmd_refresh = parseMmdRefresh(
        readParam<std::string>(pnh, "mmd_refresh", mmdRefreshName(MmdRefresh::budget)));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("~") + e.what());
  }
  c.mmd_budget_ms = readParam(pnh, "mmd_budget_ms", c.mmd_budget_ms);
  c.max_mmd_age = readParam(pnh, "max_mmd_age", c.max_mmd_age);
  c.pipeline.keep_measured_points =
      readParam(pnh, "keep_measured_points", c.pipeline.keep_measured_points);
  c.pipeline.point_support = readParam(pnh, "point_support", c.pipeline.point_support);
  readTrackAccumulation(pnh, c.pipeline.track_accumulation);
  readParkedBoxRefit(pnh, c.pipeline.parked_box_refit);
  c.classes = readParam(pnh, "classes", c.classes);
  c.pipeline.fit_vehicle_boxes = readParam(pnh, "fit_vehicle_boxes", c.pipeline.fit_vehicle_boxes);
  c.surface_projection.radius =
      readParam(pnh, "surface_projection_radius", c.surface_projection.radius);
  c.surface_projection.mirror =
      readParam(pnh, "surface_projection_mirror", c.surface_projection.mirror);
  const int projection_points =
      readParam(pnh, "surface_projection_max_points",
                static_cast<int>(c.surface_projection.max_measured_points));
  if (projection_points < 0)
    throw std::invalid_argument("~surface_projection_max_points must be >= 0 (0: all), got " +
                                std::to_string(projection_points));
  c.surface_projection.max_measured_points = static_cast<std::size_t>(projection_points);
  // Clouds far larger than an object are rejected before conversion, by the same limit.
  c.cloud_limits.max_points = c.pipeline.max_points;
  c.validate();
  return c;
}

CompletionNode::CompletionNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(CompletionNodeConfig::fromParameters(pnh)) {
  // TF first: the static transforms arrive while the bank and the model load (a bag's /tf_static
  // or a static broadcaster's message is sent once; latched, but only to connected listeners).
  if (!config_.target_frame.empty() || !config_.track_accumulation_fixed_frame.empty()) {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  }
  CompleterConfig cc;
  cc.model_path = config_.model_path;
  // Objects run side by side, each inference on its share of the threads.
  cc.num_threads = std::max(1, config_.num_threads / config_.parallel_objects);
  cc.surface_projection = config_.surface_projection;
  std::shared_ptr<const ReferenceBank> bank;
  if (!config_.bank_dir.empty()) {
    ReferenceBankConfig bank_config;
    bank_config.num_threads = config_.num_threads;
    bank_config.search_threads = config_.num_threads;
    const auto t0 = ros::WallTime::now();
    bank = std::make_shared<ReferenceBank>(
        ReferenceBank::loadDirectory(config_.bank_dir, bank_config));
    ROS_INFO("completion: MMD bank of %zu clouds indexed in %.1f s (%.0f MB)", bank->size(),
             (ros::WallTime::now() - t0).toSec(), static_cast<double>(bank->indexBytes()) / 1e6);
  }
  pipeline_ = std::make_unique<CompletionPipeline>(Completer::load(cc), bank, config_.pipeline);
  object_pool_ = std::make_unique<WorkerPool>(config_.parallel_objects);
  gate_ = config_.pipeline;
  projection_ = config_.surface_projection;
  withhold_low_quality_ = config_.withhold_low_quality;
  mmd_budget_ms_ = config_.mmd_budget_ms;
  const SurfaceProjectionConfig& projection = pipeline_->completer().surfaceProjection();
  ROS_INFO(
      "completion: model %s (%s, %d points out), surface projection %s (radius %g%s, at most "
      "%zu measured points), bank %s, target frame '%s'",
      config_.model_path.c_str(), pipeline_->completer().manifest().network.architecture.c_str(),
      pipeline_->completer().manifest().network.outputPoints(), projection.enabled() ? "on" : "off",
      projection.radius, projection.mirror ? ", mirrored scan" : "", projection.max_measured_points,
      config_.bank_dir.empty() ? "none (no MMD)" : config_.bank_dir.c_str(),
      config_.target_frame.c_str());
  completed_pub_ = nh.advertise<sensor_msgs::PointCloud2>("completed", 10);
  objects_pub_ = nh.advertise<lidar_completion::CompletedObjectArray>("completed_objects", 10);
  diagnostics_pub_ =
      nh.advertise<lidar_completion::CompletionDiagnostics>("completion_diagnostics", 10);
  updater_.setHardwareID("lidar_completion");
  updater_.add("completion", this, &CompletionNode::produceDiagnostics);
  // Wall time: /diagnostics keeps reporting while a bag is paused or over (sim time stops).
  diagnostics_timer_ =
      nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
        pollSubscriberDrops();
        updater_.force_update();
      });
  // Starts from the validated parameters (the server reads the same ~names).
  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<lidar_completion::CompletionConfig>>(pnh);
  reconfigure_server_->setCallback(
      [this](lidar_completion::CompletionConfig& c, uint32_t level) { reconfigure(c, level); });
  worker_ = std::thread(&CompletionNode::workerLoop, this);
  // TCP_NODELAY: a cloud is one large write, and Nagle's algorithm would hold its last segment
  // back until the previous one is acknowledged (delayed ACKs: up to tens of ms).
  const auto no_delay = ros::TransportHints().tcpNoDelay();
  ros::NodeHandle intake(nh);
  intake.setCallbackQueue(&intake_queue_);
  objects_sub_ = intake.subscribe<lidar_completion::SegmentedObjectArray>(
      "objects", config_.queue_size,
      [this](const lidar_completion::SegmentedObjectArrayConstPtr& m) {
        enqueue({m, nullptr, ros::WallTime::now()});
      },
      ros::VoidConstPtr(), no_delay);
  points_sub_ = intake.subscribe<sensor_msgs::PointCloud2>(
      "points", config_.queue_size,
      [this](const sensor_msgs::PointCloud2ConstPtr& m) {
        enqueue({nullptr, m, ros::WallTime::now()});
      },
      ros::VoidConstPtr(), no_delay);
  subscriber_drops_ = std::make_unique<SubscriberDrops>(
      std::vector<std::string>{objects_sub_.getTopic(), points_sub_.getTopic()});
  intake_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &intake_queue_);
  intake_spinner_->start();
}

CompletionNode::~CompletionNode() {
  if (intake_spinner_)
    intake_spinner_->stop();
  objects_sub_.shutdown();
  points_sub_.shutdown();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable())
    worker_.join();
}

void CompletionNode::reconfigure(lidar_completion::CompletionConfig& update, uint32_t /*level*/) {
  if (update.compute_mmd && config_.bank_dir.empty()) {
    ROS_WARN("completion: compute_mmd needs ~bank_dir (none was given at start); MMD stays off");
    update.compute_mmd = false;
  }
  PipelineConfig next;
  SurfaceProjectionConfig next_projection;
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    next = gate_;
    next_projection = projection_;
  }
  next_projection.radius = update.surface_projection_radius;
  next_projection.mirror = update.surface_projection_mirror;
  next.max_fidelity = update.max_fidelity;
  next.max_mmd = update.max_mmd;
  next.compute_mmd = update.compute_mmd;
  next.keep_measured_points = update.keep_measured_points;
  next.point_support = update.point_support;
  next.track_accumulation.enabled = update.track_accumulation;
  next.track_accumulation.window_s = update.track_accumulation_window_s;
  try {
    next.mmd_refresh = parseMmdRefresh(update.mmd_refresh);
    next.validate();
    next_projection.validate();
  } catch (const std::invalid_argument& e) {  // the server's ranges should prevent this
    ROS_ERROR("completion: reconfigure refused: %s", e.what());
    std::lock_guard<std::mutex> lock(gate_mutex_);
    update.max_fidelity = gate_.max_fidelity;  // report what stays in force
    update.max_mmd = gate_.max_mmd;
    update.compute_mmd = gate_.compute_mmd;
    update.withhold_low_quality = withhold_low_quality_;
    update.keep_measured_points = gate_.keep_measured_points;
    update.point_support = gate_.point_support;
    update.track_accumulation = gate_.track_accumulation.enabled;
    update.track_accumulation_window_s = gate_.track_accumulation.window_s;
    update.mmd_refresh = mmdRefreshName(gate_.mmd_refresh);
    update.mmd_budget_ms = mmd_budget_ms_;
    update.surface_projection_radius = projection_.radius;
    update.surface_projection_mirror = projection_.mirror;
    return;
  }
  std::lock_guard<std::mutex> lock(gate_mutex_);
  gate_ = next;
  projection_ = next_projection;
  withhold_low_quality_ = update.withhold_low_quality;
  mmd_budget_ms_ = update.mmd_budget_ms;
  ROS_INFO(
      "completion: quality gate max_fidelity %g, max_mmd %g, compute_mmd %s, mmd_refresh %s, "
      "mmd_budget_ms %g, withhold_low_quality %s, keep_measured_points %s, point_support %s, "
      "track_accumulation %s (window %g s), surface_projection_radius %g, "
      "surface_projection_mirror %s",
      next.max_fidelity, next.max_mmd, next.compute_mmd ? "true" : "false",
      mmdRefreshName(next.mmd_refresh), update.mmd_budget_ms,
      update.withhold_low_quality ? "true" : "false", next.keep_measured_points ? "true" : "false",
      next.point_support ? "true" : "false", next.track_accumulation.enabled ? "true" : "false",
      next.track_accumulation.window_s, next_projection.radius,
      next_projection.mirror ? "true" : "false");
}

void CompletionNode::enqueue(Job job) {
  std::size_t dropped = 0, dropped_objects = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(job));
    while (static_cast<int>(queue_.size()) > config_.queue_size) {
      const Job& oldest = queue_.front();
      dropped_objects += oldest.objects ? oldest.objects->objects.size() : 1;
      queue_.pop_front();  // newest wins
      ++dropped;
    }
  }
  if (dropped) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    dropped_ += dropped;
    dropped_objects_ += dropped_objects;
    ROS_WARN_THROTTLE(5, "completion: the worker is behind, %zu input messages dropped so far",
                      dropped_);
  }
  wake_.notify_one();
}

void CompletionNode::workerLoop() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_)
        return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      processJob(job);
    } catch (const std::exception& e) {  // nothing may escape the worker
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++errors_["internal"];
      ROS_ERROR_THROTTLE(5, "completion: %s", e.what());
    }
  }
}

CompletionNode::Settings CompletionNode::applySettings() {
  std::lock_guard<std::mutex> lock(gate_mutex_);
  pipeline_->setQualityGate(gate_.max_fidelity, gate_.max_mmd, gate_.compute_mmd);
  pipeline_->setKeepMeasuredPoints(gate_.keep_measured_points);
  pipeline_->setPointSupport(gate_.point_support);
  pipeline_->setTrackAccumulation(gate_.track_accumulation);  // keeps the memories if unchanged
  pipeline_->setMmdRefresh(gate_.mmd_refresh);
  pipeline_->setSurfaceProjection(projection_);  // validated when reconfigured
  return {gate_, withhold_low_quality_, mmd_budget_ms_};
}

std::optional<Eigen::Isometry3d> CompletionNode::lookupTarget(const std_msgs::Header& header,
                                                              std::string* error) {
  if (config_.target_frame.empty() || config_.target_frame == header.frame_id)
    return std::nullopt;
  return lookupIsometry(*tf_buffer_, config_.target_frame, header.frame_id, header.stamp,
                        config_.tf_timeout, false, error);
}

std::optional<Eigen::Isometry3d> CompletionNode::lookupFixed(const std_msgs::Header& header) {
  const std::string& fixed = config_.track_accumulation_fixed_frame;
  if (fixed.empty())
    return std::nullopt;
  if (fixed == header.frame_id)
    return Eigen::Isometry3d::Identity();
  std::string error;
  const auto t = lookupIsometry(*tf_buffer_, fixed, header.frame_id, header.stamp,
                                config_.tf_timeout, true, &error);
  if (!t)
    ROS_WARN_THROTTLE(5,
                      "track accumulation: no transform %s -> %s (%s): tracks registered by "
                      "their boxes",
                      header.frame_id.c_str(), fixed.c_str(), error.c_str());
  return t;
}

std::vector<std::size_t> CompletionNode::admit(const std::vector<Input>& inputs,
                                               const std::string& tf_error,
                                               const std_msgs::Header& header,
                                               std::vector<Slot>* slots,
                                               std::map<std::string, std::size_t>* errors) {
  std::vector<std::size_t> runnable;
  std::size_t message_points = 0;  // of the objects admitted so far
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const auto& in = inputs[k];
    Slot& slot = (*slots)[k];
    const std::size_t claimed = static_cast<std::size_t>(in.cloud->width) * in.cloud->height;
    if (k >= static_cast<std::size_t>(config_.max_objects_per_message) ||
        message_points + claimed > config_.max_points_per_message) {
      // The message's budget is spent: this object is reported, not completed (the ones before
      // it are); the budget bounds the memory and time one message can take.
      slot.failure = failure(
          lidar_completion::CompletionQuality::STATUS_TOO_MANY_POINTS,
          "message limit: object " + std::to_string(k) + " of " + std::to_string(inputs.size()) +
              " exceeds max_objects_per_message (" +
              std::to_string(config_.max_objects_per_message) + ") or max_points_per_message (" +
              std::to_string(config_.max_points_per_message) + ")",
          claimed);
      ++(*errors)["message_limit"];
      continue;
    }
    message_points += claimed;
    const CloudConversion conversion =
        fromMessage(*in.cloud, slot.points, nullptr, config_.cloud_limits);
    if (!conversion.ok()) {
      slot.failure = failure(
          cloudErrorStatus(conversion.error),
          std::string(cloudErrorName(conversion.error)) + ": " + conversion.reason, claimed);
      ++(*errors)[cloudErrorName(conversion.error)];
      continue;
    }
    if (!tf_error.empty()) {
      slot.failure = failure(
          lidar_completion::CompletionQuality::STATUS_TF_ERROR,
          "no transform " + header.frame_id + " -> " + config_.target_frame + ": " + tf_error,
          slot.points.size());
      ++(*errors)["tf"];
      continue;
    }
    runnable.push_back(k);
  }
  return runnable;
}

void CompletionNode::completeRunnable(const std::vector<Input>& inputs,
                                      const std::vector<std::size_t>& runnable, double stamp_s,
                                      const std::optional<Eigen::Isometry3d>& to_fixed,
                                      std::vector<Slot>* slots) {
  auto complete = [&](std::size_t r) {
    const std::size_t k = runnable[r];
    (*slots)[k].result = pipeline_->process((*slots)[k].points, inputs[k].box, inputs[k].track_id,
                                            stamp_s, to_fixed);
  };
  // A track seen twice in one message is done in order, so that its Consistency does not depend
  // on thread timing.
  std::set<std::int64_t> tracks;
  bool repeated_track = false;
  for (const std::size_t k : runnable) {
    if (inputs[k].track_id >= 0 && !tracks.insert(inputs[k].track_id).second)
      repeated_track = true;
  }
  if (repeated_track) {
    for (std::size_t r = 0; r < runnable.size(); ++r)
      complete(r);
  } else {
    object_pool_->run(runnable.size(), complete);
  }
}

lidar_completion::CompletedObject CompletionNode::completedObject(
    const Input& in, const ObjectResult& r, const lidar_completion::CompletionQuality& quality,
    const std_msgs::Header& header, const std::optional<Eigen::Isometry3d>& to_target) const {
  PointCloud completed = r.completed;
  OrientedBox box = r.box;
  if (to_target) {
    for (auto& p : completed)
      p = *to_target * p;
    const Eigen::Vector3d heading =
        to_target->linear() * Eigen::Vector3d(std::cos(box.yaw), std::sin(box.yaw), 0);
    box.center = *to_target * box.center;
    box.yaw = std::atan2(heading.y(), heading.x());
  }
  lidar_completion::CompletedObject object;
  object.header = header;
  std::vector<ExtraField> fields;
  if (r.points_measured > 0)
    fields.push_back({"measured", r.measuredMask()});
  if (!r.seen_distance.empty()) {
    // Distances do not depend on the frame: the support computed in the sensor frame holds.
    fields.push_back({"seen_distance", r.seen_distance});
    fields.push_back({"mirror_distance", r.mirror_distance});
  }
  object.cloud = toMessage(completed, header, fields);
  boxToMessage(box, object.box_pose, object.box_size);
  object.object_class = in.object_class;
  object.track_id = in.track_id;
  object.quality = quality;
  return object;
}

void CompletionNode::processJob(const Job& job) {
  const Settings settings = applySettings();
  std::vector<Input> inputs;
  std_msgs::Header header;
  Tally tally;
  if (job.objects) {
    header = job.objects->header;
    for (const auto& o : job.objects->objects) {
      if (!config_.classes.empty() && std::find(config_.classes.begin(), config_.classes.end(),
                                                o.object_class) == config_.classes.end()) {
        ++tally.skipped_class;
        continue;
      }
      inputs.push_back(
          {&o.cloud, boxFromMessage(o.box_pose, o.box_size), o.object_class, o.track_id});
    }
  } else {
    header = job.cloud->header;
    inputs.push_back({job.cloud.get(), std::nullopt, "", -1});
  }
  std::string tf_error;
  const std::optional<Eigen::Isometry3d> to_target = lookupTarget(header, &tf_error);
  std::vector<Slot> slots(inputs.size());
  const std::vector<std::size_t> runnable = admit(inputs, tf_error, header, &slots, &tally.errors);
  completeRunnable(inputs, runnable, header.stamp.toSec(), lookupFixed(header), &slots);
  auto out_objects = boost::make_shared<lidar_completion::CompletedObjectArray>();
  auto diagnostics = boost::make_shared<lidar_completion::CompletionDiagnostics>();
  out_objects->header = diagnostics->header = header;
  if (!config_.target_frame.empty())
    out_objects->header.frame_id = config_.target_frame;
  fillOutputs(job, inputs, slots, settings, to_target, out_objects.get(), diagnostics.get(),
              &tally);
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    diagnostics->dropped_inputs = dropped_ + dropped_unseen_;
    diagnostics->dropped_objects = dropped_objects_;
    diagnostics->dropped_unseen = dropped_unseen_;
  }
  diagnostics->skipped_class = static_cast<std::uint32_t>(tally.skipped_class);
  objects_pub_.publish(out_objects);
  diagnostics_pub_.publish(diagnostics);
  record(tally);
  if (settings.gate.mmd_refresh == MmdRefresh::budget)
    refreshMmd(settings.mmd_budget_ms);
}

void CompletionNode::fillOutputs(const Job& job, const std::vector<Input>& inputs,
                                 const std::vector<Slot>& slots, const Settings& settings,
                                 const std::optional<Eigen::Isometry3d>& to_target,
                                 lidar_completion::CompletedObjectArray* out_objects,
                                 lidar_completion::CompletionDiagnostics* diagnostics,
                                 Tally* tally) {
  const bool track_values = settings.gate.compute_mmd &&
                            settings.gate.mmd_refresh != MmdRefresh::off &&
                            !config_.bank_dir.empty();
  for (std::size_t k = 0; k < inputs.size(); ++k) {  // in input order
    diagnostics->track_ids.push_back(inputs[k].track_id);
    if (slots[k].failure) {
      diagnostics->objects.push_back(*slots[k].failure);
      continue;
    }
    const ObjectResult& r = slots[k].result;
    const lidar_completion::CompletionQuality q = qualityOf(r, job.arrival);
    diagnostics->objects.push_back(q);
    if (r.track_restarted) {
      ++tally->track_restarts;
      ROS_INFO_THROTTLE(10,
                        "completion: track %lld restarted its accumulation: its box is not the "
                        "previous car's (size, heading or a jump; ~track_accumulation_max_*)",
                        static_cast<long long>(inputs[k].track_id));
    }
    tally->track_jitter_gated += r.track_jitter_gated;
    tally->track_parked += r.track_parked;
    tally->boxes_refitted += r.box_refitted;
    if (!r.completedOk()) {
      ++tally->errors[statusName(r.status)];
      continue;
    }
    ++tally->ok;
    tally->within += r.mmd_gate == MmdGate::within;
    tally->exceeded += r.mmd_gate == MmdGate::exceeded;
    tally->stale += track_values && (r.mmd_age_s < 0 || r.mmd_age_s > config_.max_mmd_age);
    tally->latencies.push_back(q.latency_ms);
    lidar_completion::CompletedObject object =
        completedObject(inputs[k], r, q, out_objects->header, to_target);
    if (!(settings.withhold_low_quality && r.status == ObjectStatus::low_quality))
      completed_pub_.publish(boost::make_shared<sensor_msgs::PointCloud2>(object.cloud));
    out_objects->objects.push_back(std::move(object));
  }
}

void CompletionNode::record(const Tally& tally) {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++messages_;
  objects_ok_ += tally.ok;
  skipped_class_ += tally.skipped_class;
  track_restarts_ += tally.track_restarts;
  track_jitter_gated_ += tally.track_jitter_gated;
  track_parked_ += tally.track_parked;
  boxes_refitted_ += tally.boxes_refitted;
  gate_within_ += tally.within;
  gate_exceeded_ += tally.exceeded;
  mmd_stale_ += tally.stale;
  for (const auto& [kind, n] : tally.errors)
    errors_[kind] += n;
  for (double l : tally.latencies)
    latencies_ms_.push_back(l);
  if (latencies_ms_.size() > 200)
    latencies_ms_.erase(latencies_ms_.begin(), latencies_ms_.end() - 200);
}

void CompletionNode::refreshMmd(double budget_ms) {
  // After publication, so that the message's latency does not include it. Within the budget
  // while no message waits; tracks whose value is half of max_mmd_age old are refreshed in any
  // case, so that values stay within max_mmd_age while the node keeps up with its input (under
  // overload they age, and /diagnostics counts the stale ones).
  const CompletionPipeline::MmdRefreshReport report = pipeline_->refreshMmd(
      budget_ms,
      [this] {
        std::lock_guard<std::mutex> lock(mutex_);
        return stopping_ || !queue_.empty();
      },
      config_.max_mmd_age / 2);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  mmd_refreshed_ += report.refreshed;
  mmd_pending_ = report.pending;
}

void CompletionNode::pollSubscriberDrops() {
  std::string error;
  const std::uint64_t unseen = subscriber_drops_->poll(&error);
  if (!error.empty())
    ROS_WARN_THROTTLE(60, "completion: cannot read roscpp's subscriber drops: %s", error.c_str());
  std::lock_guard<std::mutex> lock(stats_mutex_);
  if (unseen > dropped_unseen_)
    ROS_WARN(
        "completion: roscpp's subscriber queue dropped %llu input messages before the node "
        "saw them (%llu so far); raise ~queue_size or lower the input rate",
        static_cast<unsigned long long>(unseen - dropped_unseen_),
        static_cast<unsigned long long>(unseen));
  dropped_unseen_ = static_cast<std::size_t>(unseen);
}

void CompletionNode::produceDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  const LatencySummary latency = summarize(latencies_ms_);
  std::size_t error_total = 0;
  for (const auto& [k, n] : errors_)
    error_total += n;
  if (messages_ == 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "waiting for input");
  } else if (error_total > 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   std::to_string(error_total) + " objects failed (see errors)");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "completing");
  }
  status.add("messages", messages_);
  status.add("objects completed", objects_ok_);
  status.add("objects skipped (class not in ~classes)", skipped_class_);
  status.add("dropped inputs", dropped_ + dropped_unseen_);
  status.add("dropped objects (in inputs the node dropped)", dropped_objects_);
  status.add("dropped inputs unseen (roscpp's subscriber queue)", dropped_unseen_);
  status.add("track accumulation restarts (identity check)", track_restarts_);
  status.add("track accumulation held back (box jitter)", track_jitter_gated_);
  status.add("track accumulation parked (fixed frame)", track_parked_);
  status.add("parked boxes refitted (~parked_box_refit)", boxes_refitted_);
  status.add("latency p50 ms", latency.p50);
  status.add("latency p99 ms", latency.p99);
  status.add("mmd gate within", gate_within_);
  status.add("mmd gate exceeded", gate_exceeded_);
  status.add("mmd values refreshed", mmd_refreshed_);
  status.add("mmd stale objects", mmd_stale_);
  status.add("mmd tracks pending", mmd_pending_);
  for (const auto& [k, n] : errors_)
    status.add("errors: " + k, n);
}

}  // namespace lidar_completion
