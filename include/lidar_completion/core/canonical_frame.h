#pragma once
/// Oriented object boxes and PCN's canonical car frame (as PoinTr's KITTI_metric.py computes it):
/// the network sees every car centred on its box, length along +x, up along +y, length = 1.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

/// The 8 corners of a box as KITTI / PCN write them (rows of bboxes/*.txt): corners 0-3 are the
/// bottom face, 4-7 the top face above them; corner 3 - corner 0 runs along the length and
/// corner 1 - corner 0 across the width (from +w/2 to -w/2).
using BoxCorners = std::array<Eigen::Vector3d, 8>;

/// A box upright in its frame (z up), rotated by `yaw` about z. Metres in sensor frames.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< centre of the box volume
  double length = 1, width = 1, height = 1;          ///< extents along box x, y, z
  double yaw = 0;                                    ///< rotation about z, radians

  BoxCorners corners() const;
  /// Positive length, width and height, a finite centre and yaw: a box CompletionPipeline can
  /// canonicalise (it reports any other as bad_box).
  bool usable() const;
  /// Whether p lies inside the box grown by `margin` on every side.
  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const;
  /// p in the box's own axes (origin at the centre).
  Eigen::Vector3d toBox(const Eigen::Vector3d& p) const;
  /// The inverse of toBox: q given in the box's own axes, in the frame the box is given in.
  Eigen::Vector3d fromBox(const Eigen::Vector3d& q) const;
  /// The box in another z-up frame, `transform` mapping this frame into it: the box stays
  /// upright and its heading turns by the transform's yaw (a tilt of the transform is ignored).
  OrientedBox transformed(const Eigen::Isometry3d& transform) const;
  /// Recovers an upright box from its corners (throws InvalidInput on a degenerate box).
  static OrientedBox fromCorners(const BoxCorners& corners);
};

/// A box's width and height divided by its length: the extents of the box in the canonical
/// frame (across, z, and up, y; the length is 1). A box-input network (NetworkConfig::box_input)
/// is told them, since a sparse scan shows neither the far side nor the roof. Tight boxes give
/// the car's own proportions (the meshes: width 0.30-0.48, height 0.23-0.48).
struct BoxProportions {
  double width = 0, height = 0;
  /// Both finite and > 0.
  bool usable() const;
  static BoxProportions of(const OrientedBox& box);
  /// Throws InvalidInput on degenerate or non-finite corners (OrientedBox::fromCorners).
  static BoxProportions ofCorners(const BoxCorners& corners);
  /// Without a box: the canonical points' own extents (height their y range, width twice their
  /// largest |z|, as the car is symmetric about z = 0), each at least 1e-3. Throws InvalidInput
  /// on an empty cloud.
  static BoxProportions ofCanonicalPoints(const PointCloud& canonical);
};

/// An upright box around a cluster: the yaw of the smallest-area rectangle enclosing the points
/// in the xy plane (searched over [0, 90) degrees in 1 degree steps, then refined to 0.05
/// degrees), z from the lowest to the highest point. The box's x axis is its longer side; the
/// heading is ambiguous by 180 degrees. Throws InvalidInput on an empty or non-finite cloud.
OrientedBox fitOrientedBox(const PointCloud& cloud);

/// Which points a track box gives its object. The defaults are PCN's KITTI protocol (every point
/// inside the box). Track boxes stand on the road, so their bottom face is where the road's
/// returns are: in the simulated KITTI drive, 6.2% of the cropped points lie within 5 cm of it,
/// nearly all of them road (docs/RESULTS.md). `ground_clearance` drops them, and the lowest few
/// centimetres of the tyres with them.
struct BoxCrop {
  double margin = 0.0;            ///< metres added on every side of the box
  double ground_clearance = 0.0;  ///< metres above the box's bottom face; lower points are dropped
  /// Throws std::invalid_argument ("<key> must be finite and >= 0, got <value>") unless both are.
  void validate() const;
  /// Whether `box` gives p to its object.
  bool keeps(const OrientedBox& box, const Eigen::Vector3d& p) const;
};

/// The points `box` keeps under `crop`, in input order.
PointCloud cropToBox(const PointCloud& cloud, const OrientedBox& box, const BoxCrop& crop = {});

/// The canonical frame of one box: P' = swap_yz(R(-yaw) (P - c) / s), with c the corners' centre,
/// yaw from corner 0 to corner 3, s the box length.
class CanonicalFrame {
 public:
  /// Throws InvalidInput when the box has zero length or non-finite corners.
  static CanonicalFrame fromCorners(const BoxCorners& corners);
  static CanonicalFrame fromBox(const OrientedBox& box) { return fromCorners(box.corners()); }

  Eigen::Vector3d toCanonical(const Eigen::Vector3d& p) const;
  Eigen::Vector3d fromCanonical(const Eigen::Vector3d& q) const;
  PointCloud toCanonical(const PointCloud& cloud) const;
  PointCloud fromCanonical(const PointCloud& cloud) const;

  const Eigen::Vector3d& center() const { return center_; }
  double yaw() const { return yaw_; }
  double scale() const { return scale_; }

 private:
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double yaw_ = 0, scale_ = 1, cos_ = 1, sin_ = 0;
};

}  // namespace lidar_completion
