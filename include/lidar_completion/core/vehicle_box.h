#pragma once
/// A vehicle's whole box from the part of it a LiDAR sees. The smallest rectangle around a
/// cluster (fitOrientedBox) hugs the visible points: a car seen from one side gets a box as deep
/// as its visible flank, one seen end-on a box whose length runs across the car. The completion
/// network is told where the car is by the box (centre, length axis, scale), so those boxes cost
/// it three times its CD-L1 in the simulated drive (docs/DATA.md, "What the cluster boxes cost").
/// This fit turns the rectangle to the visible edges (L-shape fitting), picks the length axis
/// with the line of sight in mind, and grows extents shorter than a car's away from the sensor,
/// into the side it cannot see.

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
  /// Throws std::invalid_argument naming the field: all finite and > 0 (the margins >= 0 and
  /// below 1 m), min_seen_length <= prior_length, min_seen_width <= prior_width.
  void validate() const;
};

/// The heading (radians, in [0, pi/2)) of the rectangle whose edges the points lie closest to
/// in the xy plane: the closeness criterion of L-shape fitting (Zhang et al., "Efficient L-Shape
/// Fitting for Vehicle Detection Using Laser Scanners", IV 2017), 1 degree steps refined to 0.1.
/// Points are subsampled to at most 2,000 (every k-th). Throws InvalidInput on an empty or
/// non-finite cloud.
double lShapeYaw(const PointCloud& points);

/// The box of a vehicle of which `points` were seen from a sensor at `sensor` (xy, same frame):
/// heading from lShapeYaw, length axis the longer visible side unless the cluster is seen
/// end-on, and a length or width shorter than min_seen_* grown to prior_*: the width away from
/// the sensor, the length away from it when the end face is seen (min_end_face_width), else
/// about the middle of what is seen; both about the middle when the sensor faces that middle.
/// Height and vertical centre as fitOrientedBox's. The heading stays ambiguous by 180 degrees.
OrientedBox fitVehicleBox(const PointCloud& points, const Eigen::Vector2d& sensor,
                          const VehicleBoxConfig& config = {});

}  // namespace lidar_completion
