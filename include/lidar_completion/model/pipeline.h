#pragma once
/// The per-object work of the completion node, without ROS: validate the points, canonicalise
/// them by the object's box (fitted when none is given), complete, map back to the sensor frame,
/// and measure quality (Fidelity, MMD against a bank, Consistency with the track's previous
/// completion). The ROS layer only converts messages and wires topics around this class.

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/track_accumulator.h"
#include "lidar_completion/core/vehicle_box.h"
#include "lidar_completion/model/completer.h"

namespace lidar_completion {

/// How exact MMD values (CD-L2 to the closest bank car) are computed. The gate's yes/no
/// (MMD <= max_mmd, ReferenceBank::within) is decided for every completed object either way.
enum class MmdRefresh {
  every,   ///< the exact value of every completion, in process() (~6 ms per object)
  budget,  ///< per track, in refreshMmd() within a time budget, the oldest value first
  off      ///< no exact values: the gate's yes/no only
};
const char* mmdRefreshName(MmdRefresh refresh);
/// "every" | "budget" | "off"; std::invalid_argument naming the valid values otherwise.
MmdRefresh parseMmdRefresh(const std::string& name);

/// The gate's MMD decision for one completion.
enum class MmdGate {
  not_checked,  ///< no bank or compute_mmd off
  within,       ///< some bank car is within max_mmd (exact: proven by an upper bound or value)
  exceeded      ///< every bank car is farther than max_mmd
};
const char* mmdGateName(MmdGate gate);

struct PipelineConfig {
  std::size_t min_points = 1;       ///< fewer points: rejected (status too_few_points)
  std::size_t max_points = 100000;  ///< more points: rejected (a segmentation error, not a car)
  /// Quality gate, canonical-frame units (the paper reports x1e3): objects above either bound are
  /// flagged `low_quality`.
  double max_fidelity = 0.005;
  double max_mmd = 0.01;
  bool compute_mmd = true;  ///< the MMD gate (and exact values per mmd_refresh) with a bank
  MmdRefresh mmd_refresh = MmdRefresh::every;
  /// Append the object's measured points to `completed` (after the network's points_out points)
  /// for users who grasp on what was seen; Fidelity, MMD and Consistency stay on the network's
  /// output alone.
  bool keep_measured_points = false;
  /// Per point of `completed`, its distance in metres to the nearest measured point and to the
  /// nearest measured point mirrored in the box's plane of symmetry (core/point_support.h): what
  /// a planner needs to grasp only on observed surface. 1.2 ms per object on the test views
  /// (p99 3.9 ms, docs/BENCHMARKS.md); off by default.
  bool point_support = false;
  std::size_t track_memory = 256;  ///< tracks remembered for Consistency (oldest forgotten)
  /// Complete a tracked object (track_id >= 0, box given) from its track's recent sweeps in its
  /// box frame instead of this sweep's points alone (core/track_accumulator.h); off by default.
  /// Fidelity, the surface projection, keep_measured_points and point_support then all read the
  /// accumulated points.
  TrackAccumulationConfig track_accumulation;
  /// The box fitted to an object given without one: its whole-vehicle box (core/vehicle_box.h)
  /// with the sensor at the origin of the points' frame (a LiDAR driver's frame), or with false
  /// the smallest box around the points (before session 19; on the simulated drives it made
  /// CD-L1 about twice as high, docs/DATA.md).
  bool fit_vehicle_boxes = true;
  VehicleBoxConfig vehicle_box;
  /// With track accumulation in a fixed frame: a parked track's given box is refitted to what
  /// it has seen (refitVehicleBox with vehicle_box, the sensor at the origin of the points'
  /// frame), for cluster boxes fitted to one sweep; off by default (a tracklet's box is better
  /// than any fit).
  BoxRefitConfig parked_box_refit;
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
  MmdGate mmd_gate = MmdGate::not_checked;
  /// The exact MMD of this completion (mmd_age_s 0) or, with MmdRefresh::budget, of the track's
  /// completion mmd_age_s seconds (of input stamps) earlier; -1 when there is none yet.
  double mmd = -1;
  double mmd_age_s = -1;
  double consistency = -1;  ///< CD-L1 to the previous completion of the track; -1 without one
  std::size_t points_in = 0, points_out = 0, points_measured = 0;
  /// With track_accumulation: points of the track's earlier sweeps completed with this sweep's
  /// points_in, and the sweeps they came from (this one included); else 0 and 1.
  std::size_t points_accumulated = 0, sweeps_accumulated = 1;
  /// With track_accumulation: the track's box could not be its previous car's (the identity
  /// check, TrackAccumulationConfig::max_*), so its memory was dropped before this sweep.
  bool track_restarted = false;
  /// With track_accumulation: the track's boxes jitter beyond the gate's bounds
  /// (TrackAccumulationConfig::max_box_jitter_*), so this sweep was completed alone.
  bool track_jitter_gated = false;
  /// With track_accumulation and a fixed frame: the track is parked, its memory registered in
  /// the fixed frame (TrackAccumulationConfig::max_parked_speed_mps).
  bool track_parked = false;
  /// With parked_box_refit: `box` is the given box refitted to what the parked track has seen.
  bool box_refitted = false;
  double latency_ms = 0;    ///< all of process()
  double inference_ms = 0;  ///< the network alone
  double metrics_ms = 0;    ///< Fidelity, MMD and Consistency
  /// 1 for a measured point of `completed`, 0 for a network point (the `measured` field).
  std::vector<float> measuredMask() const;
  /// With point_support: one entry per point of `completed`, metres (PointSupport); else empty.
  std::vector<float> seen_distance, mirror_distance;
  bool completedOk() const {
    return status == ObjectStatus::ok || status == ObjectStatus::low_quality;
  }
};

class CompletionPipeline {
 public:
  /// `bank` may be null (MMD not computed).
  CompletionPipeline(std::unique_ptr<Completer> completer,
                     std::shared_ptr<const ReferenceBank> bank, PipelineConfig config);

  /// One object: its points in the sensor frame, its box when known, its track (-1 = none), the
  /// input's stamp in seconds (for the age of MMD values). Never throws on bad input: the
  /// result's status says what was wrong. Thread-safe: objects of different tracks may be
  /// processed at the same time (the completer and the bank allow concurrent calls); two calls
  /// for one track at once would race for its previous completion.
  /// `to_fixed`: the points' frame in a frame fixed in the world at this sweep (odom), for
  /// track accumulation's parked tracks (TrackAccumulationConfig::max_parked_speed_mps).
  ObjectResult process(const PointCloud& points, const std::optional<OrientedBox>& box,
                       std::int64_t track_id, double stamp_s = 0,
                       const std::optional<Eigen::Isometry3d>& to_fixed = std::nullopt);

  struct MmdRefreshReport {
    std::size_t refreshed = 0;  ///< exact values computed
    std::size_t due = 0;        ///< of which for due tracks
    std::size_t pending = 0;    ///< tracks whose latest completion still has none
    double ms = 0;              ///< wall time spent
  };
  /// MmdRefresh::budget: exact MMD values for the remembered tracks whose latest completion has
  /// none, the oldest value (or, without one, the oldest first completion) first, one at a time
  /// (each on the bank's search threads), until `budget_ms` is spent (a value started before the
  /// end is finished) or `interrupt()` says new input waits. Tracks that are due (their value, or
  /// their first completion when they have none, is `due_age_s` or more older than their latest
  /// completion, in input stamps) are refreshed whatever the budget and interrupt say, so that
  /// values keep within a bound age under sustained load. Not at the same time as process() calls
  /// for the same tracks.
  MmdRefreshReport refreshMmd(double budget_ms, const std::function<bool()>& interrupt = {},
                              double due_age_s = std::numeric_limits<double>::infinity());

  const Completer& completer() const { return *completer_; }
  const PipelineConfig& config() const { return config_; }
  /// Not while a process() call runs (the node applies it between messages).
  void setQualityGate(double max_fidelity, double max_mmd, bool compute_mmd);
  /// Not while a process() call runs.
  void setMmdRefresh(MmdRefresh refresh);
  /// Not while a process() call runs (PipelineConfig::keep_measured_points).
  void setKeepMeasuredPoints(bool keep);
  /// Not while a process() call runs (PipelineConfig::point_support).
  void setPointSupport(bool on);
  /// Not while a process() call runs (PipelineConfig::track_accumulation: validated, throws
  /// std::invalid_argument). A changed config starts every track's memory afresh; the same one
  /// keeps them.
  void setTrackAccumulation(const TrackAccumulationConfig& config);
  /// Not while a process() call runs (Completer::setSurfaceProjection: validated, throws
  /// std::invalid_argument).
  void setSurfaceProjection(const SurfaceProjectionConfig& config) {
    completer_->setSurfaceProjection(config);
  }

 private:
  std::unique_ptr<Completer> completer_;
  std::shared_ptr<const ReferenceBank> bank_;
  PipelineConfig config_;
  std::unique_ptr<TrackAccumulator> accumulator_;  ///< with track_accumulation.enabled
  /// What the pipeline remembers of a track: its latest completion (for Consistency and exact
  /// MMD values) and its latest exact MMD value.
  struct Track {
    std::uint64_t last_use = 0;
    /// Canonical, with its tree for the next sweep's Consistency; shared: readers copy no points.
    std::shared_ptr<const IndexedCloud> completion;
    double stamp_s = 0;                ///< of that completion's input
    double first_stamp_s = 0;          ///< of the track's first completion
    bool measured = false;             ///< its exact MMD is computed
    double mmd = -1, mmd_stamp_s = 0;  ///< the latest exact value, and its completion's stamp
  };
  /// Consistency with the track's previous completion; remembers this one (oldest forgotten).
  /// Returns the track's latest exact MMD value and its stamp (-1 when none).
  std::pair<double, double> rememberTrack(std::int64_t track_id,
                                          std::shared_ptr<const IndexedCloud> completion,
                                          double stamp_s, double exact_mmd, double* consistency);
  /// An object between its checks and its completion.
  struct Prepared {
    ObjectResult r;
    CanonicalFrame frame;
    PointCloud canonical;
    PointCloud accumulated;  ///< with track accumulation: what the track has seen
    bool use_accumulated = false;
    /// The points completed: the object's own or, accumulated, what its track has seen.
    const PointCloud& input(const PointCloud& points) const {
      return use_accumulated ? accumulated : points;
    }
    std::chrono::steady_clock::time_point start;
    bool failed = false;
  };
  /// The points checked, the box given or fitted, the track's points accumulated (when on), the
  /// input in the box's canonical frame; or failed.
  Prepared prepare(const PointCloud& points, const std::optional<OrientedBox>& box,
                   const std::optional<Eigen::Isometry3d>& to_fixed, std::int64_t track_id,
                   double stamp_s);
  /// The completion checked, measured and mapped to the sensor frame: r's final state.
  void finish(Prepared* p, const PointCloud& points, const PointCloud& completion,
              std::int64_t track_id, double stamp_s);
  static void fail(Prepared* p, ObjectStatus status, const std::string& message);
  /// PipelineConfig::parked_box_refit: p's box refitted to its accumulated points when the fit
  /// agrees with it (else unchanged).
  void refitParkedBox(Prepared* p) const;
  /// What is wrong with an object's points before any work, if anything.
  std::optional<std::pair<ObjectStatus, std::string>> inputProblem(const PointCloud& points) const;
  /// Fidelity, the MMD gate and value, Consistency (and the track remembered) into r.
  void measureQuality(const PointCloud& canonical, const PointCloud& completion,
                      std::int64_t track_id, double stamp_s, ObjectResult* r);
  /// The gate's decision and, with MmdRefresh::every, the exact value (else -1).
  std::pair<MmdGate, double> gateMmd(const IndexedCloud& completion) const;
  /// The track refreshMmd measures next (none: nullptr) and whether it is due; under
  /// tracks_mutex_.
  const Track* nextToRefresh(double due_age_s, std::int64_t* id, bool* due) const;
  std::mutex tracks_mutex_;  ///< guards tracks_ and counter_
  std::map<std::int64_t, Track> tracks_;
  std::uint64_t counter_ = 0;
};

}  // namespace lidar_completion
