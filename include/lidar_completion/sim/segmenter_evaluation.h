#pragma once
/// Car precision and recall of the cluster segmenter (core/segmentation.h) on simulated drives,
/// per distance band: the measurement behind its vehicle score (docs/DATA.md).

#include <functional>
#include <string>
#include <vector>

#include "lidar_completion/core/segmentation.h"
#include "lidar_completion/sim/drive.h"

namespace lidar_completion {

struct SegmenterEvaluationConfig {
  /// Band edges in metres (xy from the sensor); a car or segment beyond the last is not counted.
  std::vector<double> band_edges{0, 10, 20, 30};
  /// A car counts (for recall) when at least this many sweep points lie inside its box: fewer
  /// cannot form a cluster (the segmenter's default min_cluster_points).
  std::size_t min_visible_points = 20;
  /// A segment belongs to the car whose box, grown by this (m), holds most of its points, when
  /// that is at least half of them.
  double match_margin = 0.3;
  void validate() const;
};

/// One distance band's counts.
struct SegmenterBand {
  double min_distance = 0, max_distance = 0;
  std::size_t cars_visible = 0;      ///< cars with enough points (recall's denominator)
  std::size_t cars_found = 0;        ///< of which some vehicle segment belongs to them
  std::size_t vehicle_segments = 0;  ///< segments called vehicles (precision's denominator)
  std::size_t true_vehicles = 0;   ///< of which the first segment of a car (a second one is false)
  std::size_t other_segments = 0;  ///< segments not called vehicles
  double precision() const;        ///< 1 when no segment was called a vehicle
  double recall() const;           ///< 1 when no car was visible
  void add(const SegmenterBand& other);
};

/// What one segment was, for analysing the score.
struct SegmentRecord {
  std::size_t frame = 0;
  /// car (the first segment of a car), car_part (a further one), pedestrian | hedge |
  /// garden_wall | building | other, or missed_car: a visible car no
  /// vehicle segment belongs to (its evidence from the points inside its box)
  std::string truth;
  ClusterEvidence evidence;
  double vehicle_score = 0;
  bool vehicle = false;
  /// The segment's index in its frame's segmentation, -1 for a missed car.
  int segment = -1;
  /// car and car_part: the index of the car in its frame's objects, else -1.
  int car = -1;
};

/// How far a segment's fitted box is from its car's true box (sensor frame).
struct BoxError {
  double along = 0;    ///< centre offset along the true box's length (m)
  double across = 0;   ///< centre offset across it, positive away from the sensor (m)
  double yaw_deg = 0;  ///< heading error folded to [0, 90]: the fit's heading is ambiguous by 180
  bool reversed = false;  ///< the fitted box's +x points to the car's rear (heading error > 90)
  double length = 0, width = 0;  ///< fitted minus true extents (m)
};
BoxError boxError(const OrientedBox& fitted, const OrientedBox& truth);

struct SegmenterEvaluation {
  std::vector<SegmenterBand> bands;
  SegmenterBand total;  ///< all bands
  std::vector<SegmentRecord> segments;
  std::size_t frames = 0;
};

/// Called with each scored frame, its segmentation and the records scoring added for it.
using SegmentedFrameVisitor = std::function<void(const DriveFrame&, const ClusterSegmentation&,
                                                 const std::vector<SegmentRecord>& added)>;

/// Runs segmentByClusters on frames [first, first + count) of the drive and scores it.
SegmenterEvaluation evaluateClusterSegmenter(const DriveSimulator& drive, std::size_t first,
                                             std::size_t count,
                                             const ClusterSegmenterConfig& segmenter,
                                             const SegmenterEvaluationConfig& config = {},
                                             const SegmentedFrameVisitor& visit = {});

/// Scores one frame's segmentation (boxes in the frame's sensor frame) into `out`.
void scoreSegmentation(const DriveSimulator& drive, const DriveFrame& frame,
                       const ClusterSegmentation& segmentation,
                       const SegmenterEvaluationConfig& config, SegmenterEvaluation& out);

}  // namespace lidar_completion
