#pragma once
/// The per-object work of the completion node, without ROS: validate the points, canonicalise
/// them by the object's box (fitted when none is given), complete, map back to the sensor frame,
/// and measure quality (Fidelity, MMD against a bank, Consistency with the track's previous
/// completion). The ROS layer only converts messages and wires topics around this class.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/model/completer.h"

namespace lidar_completion {

struct PipelineConfig {
  std::size_t min_points = 1;       ///< fewer points: rejected (status too_few_points)
  std::size_t max_points = 100000;  ///< more points: rejected (a segmentation error, not a car)
  /// Quality gate, canonical-frame units (the paper reports x1e3): objects above either bound are
  /// flagged `low_quality`.
  double max_fidelity = 0.005;
  double max_mmd = 0.01;
  bool compute_mmd = true;
  /// Append the object's measured points to `completed` (after the network's points_out points)
  /// for users who grasp on what was seen; Fidelity, MMD and Consistency stay on the network's
  /// output alone.
  bool keep_measured_points = false;
  std::size_t track_memory = 256;  ///< tracks remembered for Consistency (oldest forgotten)
  void validate() const;
};

enum class ObjectStatus {
  ok,
  low_quality,
  too_few_points,
  too_many_points,
  non_finite,
  bad_box,
  inference_error
};
const char* statusName(ObjectStatus status);

struct ObjectResult {
  ObjectStatus status = ObjectStatus::ok;
  std::string message;
  /// Sensor frame (empty unless status is ok or low_quality): the network's points_out points,
  /// then (keep_measured_points) the points_measured input points.
  PointCloud completed;
  OrientedBox box;       ///< the box used (given or fitted)
  double fidelity = -1;  ///< canonical frame; -1 when not computed
  double mmd = -1;
  double consistency = -1;  ///< CD-L1 to the previous completion of the track; -1 without one
  std::size_t points_in = 0, points_out = 0, points_measured = 0;
  double latency_ms = 0;    ///< all of process()
  double inference_ms = 0;  ///< the network alone
  double metrics_ms = 0;    ///< Fidelity, MMD and Consistency
  /// 1 for a measured point of `completed`, 0 for a network point (the `measured` field).
  std::vector<float> measuredMask() const;
  bool completedOk() const {
    return status == ObjectStatus::ok || status == ObjectStatus::low_quality;
  }
};

class CompletionPipeline {
 public:
  /// `bank` may be null (MMD not computed).
  CompletionPipeline(std::unique_ptr<Completer> completer,
                     std::shared_ptr<const ReferenceBank> bank, PipelineConfig config);

  /// One object: its points in the sensor frame, its box when known, its track (-1 = none).
  /// Never throws on bad input: the result's status says what was wrong. Thread-safe: objects of
  /// different tracks may be processed at the same time (the completer and the bank allow
  /// concurrent calls); two calls for one track at once would race for its previous completion.
  ObjectResult process(const PointCloud& points, const std::optional<OrientedBox>& box,
                       std::int64_t track_id);

  const Completer& completer() const { return *completer_; }
  const PipelineConfig& config() const { return config_; }
  /// Not while a process() call runs (the node applies it between messages).
  void setQualityGate(double max_fidelity, double max_mmd, bool compute_mmd);
  /// Not while a process() call runs (PipelineConfig::keep_measured_points).
  void setKeepMeasuredPoints(bool keep);

 private:
  std::unique_ptr<Completer> completer_;
  std::shared_ptr<const ReferenceBank> bank_;
  PipelineConfig config_;
  std::mutex previous_mutex_;  ///< guards previous_ and counter_
  /// track -> (use counter, canonical completion); shared so that a reader needs no copy.
  std::map<std::int64_t, std::pair<std::uint64_t, std::shared_ptr<const PointCloud>>> previous_;
  std::uint64_t counter_ = 0;
};

}  // namespace lidar_completion
