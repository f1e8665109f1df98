#pragma once
/// A vehicle's whole box from the part of it a LiDAR sees. The smallest rectangle around a
/// cluster (fitOrientedBox) hugs the visible points: a car seen from one side gets a box as deep
/// as its visible flank, one seen end-on a box whose length runs across the car. The completion
/// network is told where the car is by the box (centre, length axis, scale), so those boxes cost
/// it three times its CD-L1 in the simulated drive (docs/DATA.md, "What the cluster boxes cost").
/// This fit turns the rectangle to the visible edges (L-shape fitting), picks the length axis
/// with the line of sight in mind, and grows extents shorter than a car's away from the sensor,
/// into the side it cannot see.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

struct VehicleBoxConfig {
  /// Extents a vehicle is grown to when less of it is seen (m). The width is the median of the 33
  /// training meshes (1.96 m); the length is below their median (4.68 m) because the side it is
  /// grown to is a guess: on the tuning drive 4.1-4.4 m gave the best completions, 4.7 m +0.36
  /// CD-L1 (docs/DATA.md).
  double prior_length = 4.4, prior_width = 1.95;
  /// A visible length or width below these is taken for a partial view and grown to the prior
  /// (m; the shortest and narrowest training cars are 3.7 and 1.67 m).
  double min_seen_length = 3.6, min_seen_width = 1.6;
  /// A cluster whose longer side is at most this long is seen end-on (its rear or front): its
  /// length axis is the one nearer the line of sight (m).
  double max_end_view_length = 2.4;
  /// A short length is grown away from the sensor when at least this much of the width is seen
  /// (the end face); otherwise about the middle of what is seen (a stretch of flank whose ends
  /// are hidden; m).
  double min_end_face_width = 1.3;
  /// Added to a length and a width seen whole (not grown): a scan rarely hits the bumpers' and
  /// mirrors' extremes, and on the tuning drive the seen extents fell short of the cars' by a
  /// median 0.16 m and 0.09 m. Half of that is the default: the whole shortfall gave the same
  /// CD-L1 and a lower F1 (m; the length on both ends, the width on the side away from the
  /// sensor; docs/DATA.md). 0: the extents as seen.
  double seen_length_margin = 0.08, seen_width_margin = 0.045;
  /// The heading is fitted to the points in the lowest `heading_band` of the cluster's height
  /// (the body at bumper and door height, whose outline is the box's: cabins, windscreens and
  /// roofs are inset and slanted), or to every point when fewer than 10 lie there. 1: every
  /// point. In (0, 1].
  double heading_band = 0.5;
  /// The closeness criterion's d0 (m): distances to the nearer edge below it count as it. Zhang
  /// et al.'s 0.01 m suits a 2D scanner's few-centimetre noise; a far car's few returns scatter
  /// more about its outline. In (0, 1). With heading_band 0.5, chosen on the drives past the 14
  /// validation meshes: -0.84 CD-L1, headings more than 10 degrees off 10.2% -> 4.7% of the
  /// vehicles (1 and 0.01: the first fit; docs/DATA.md).
  double heading_min_distance = 0.1;
  /// With a FreeSpace (the cluster segmenter's), a length shorter than min_seen_length is grown
  /// only where the car may continue unseen: each end is probed end_probe_distance past it on
  /// the seen flank's line, and is *open* when the sensor saw past the probe (FreeSpace::seenPast
  /// by free_space_margin). Both ends open and at least min_whole_length seen: the length as seen
  /// (a car shorter than a partial view's threshold, as a Smart's 2.5 m); one end open: grown
  /// to the prior from it; neither: as without. Off: level on the validation drives by its rule
  /// (the Smart gains what other cars lose; docs/results/s35/occlusion_rule.md).
  bool occlusion_aware_length = false;
  double min_whole_length = 2.2, end_probe_distance = 0.5, free_space_margin = 0.25;
  /// Throws std::invalid_argument naming the field: all finite and > 0 (the margins >= 0 and
  /// below 1 m), min_seen_length <= prior_length, min_seen_width <= prior_width, heading_band in
  /// (0, 1], heading_min_distance in (0, 1), end_probe_distance and free_space_margin below 2 m,
  /// and with occlusion_aware_length min_whole_length <= min_seen_length.
  void validate() const;
};

/// What a sweep shows of the space around its clusters, for the box fit's question "could this
/// car continue past where it was seen?". Per azimuth bin about the sensor: the nearest return
/// standing 0.3-2.5 m above the ground (what would hide a car behind it) and the farthest return
/// of any kind (ground included).
class FreeSpace {
 public:
  static constexpr double kBinDeg = 0.25;
  /// `sweep` in the sensor's frame with the sensor at `sensor` (xy); `ground_plane` n.p + d = 0
  /// as (n, d), n up. Non-finite points are skipped.
  FreeSpace(const PointCloud& sweep, const Eigen::Vector4d& ground_plane,
            const Eigen::Vector2d& sensor = Eigen::Vector2d::Zero());
  /// Whether the sensor saw past `probe` (xy, metres): in its bin a return farther than it by
  /// `margin` and nothing standing nearer than that (before the probe or at it).
  bool seenPast(const Eigen::Vector2d& probe, double margin) const;

 private:
  Eigen::Vector2d sensor_;
  std::vector<float> nearest_standing_, farthest_;
  std::size_t bin(const Eigen::Vector2d& offset) const;
};

/// The heading (radians, in [0, pi/2)) of the rectangle whose edges the points lie closest to
/// in the xy plane: the closeness criterion of L-shape fitting (Zhang et al., "Efficient L-Shape
/// Fitting for Vehicle Detection Using Laser Scanners", IV 2017): 1 degree steps with the
/// criterion's d0 = `min_distance` (m; the paper's 0.01, VehicleBoxConfig's 0.1), then 0.1
/// degree steps within 2 degrees of the best with the paper's 0.01. Points are subsampled to at
/// most 2,000 (every k-th). Throws InvalidInput on an empty or non-finite cloud.
double lShapeYaw(const PointCloud& points, double min_distance);

/// The box of a vehicle of which `points` were seen from a sensor at `sensor` (xy, same frame):
/// heading from lShapeYaw on the lowest heading_band of the points (d0 heading_min_distance),
/// length axis the longer visible side unless the cluster is seen
/// end-on, and a length or width shorter than min_seen_* grown to prior_*: the width away from
/// the sensor, the length away from it when the end face is seen (min_end_face_width), else
/// about the middle of what is seen; both about the middle when the sensor faces that middle.
/// Height and vertical centre as fitOrientedBox's. The heading stays ambiguous by 180 degrees.
/// Throws InvalidInput on an empty or non-finite cloud and std::invalid_argument on a bad config.
/// `free_space`: the sweep the points came from, for occlusion_aware_length (nullptr: none).
OrientedBox fitVehicleBox(const PointCloud& points, const Eigen::Vector2d& sensor,
                          const VehicleBoxConfig& config = {},
                          const FreeSpace* free_space = nullptr);

/// When a parked track's box is refitted to what the track has seen (PipelineConfig::
/// parked_box_refit): a cluster box is fitted to one sweep's points, so a car seen end-on gets
/// the prior length however much of it earlier sweeps saw, while a parked track's memory, held
/// where it was measured in a frame fixed in the world, shows the car from every side it was
/// seen from. Measured level with the cluster path's 2,048 remembered points on the test drives,
/// so off everywhere (docs/RESULTS.md, "A parked car's memory holds the whole car").
struct BoxRefitConfig {
  bool enabled = false;
  /// The refit is used only if its heading lies within this of the given box's (modulo 180
  /// degrees: the given box's sense is kept) and its centre within max_center_shift_m (xy) of
  /// the given one's; otherwise the given box stands (a memory of a neighbour merged in, a fit
  /// whose length ran across the car).
  double max_heading_change_deg = 20;
  double max_center_shift_m = 1.5;
  /// Throws std::invalid_argument ("<key> must be ..., got <value>").
  void validate() const;
};

/// `seen` (a track's accumulated points, the sensor at the origin of their frame) refitted by
/// fitVehicleBox, turned end for end when that brings its heading nearer `given`'s, with
/// `given`'s height and vertical centre (the segmenter's grounded ones); nullopt when it
/// disagrees with `given` beyond `refit`'s bounds. Throws InvalidInput on an empty or
/// non-finite cloud and std::invalid_argument on a bad config.
std::optional<OrientedBox> refitVehicleBox(const PointCloud& seen, const OrientedBox& given,
                                           const BoxRefitConfig& refit,
                                           const VehicleBoxConfig& config = {});

}  // namespace lidar_completion
