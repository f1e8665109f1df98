#pragma once
/// Shape augmentation: deformed variants of a car mesh, made before ray casting so that a
/// variant's partial scans and its complete cloud describe the same surface.
///
/// The family (object frame: metres, x along the length with the front at +x, z up, origin at
/// the box centre; u = 2x / L in [-1, 1] along the length, t = (z + H/2) / H in [0, 1] up):
///   1. length warp   x' = L/2 (u + overhang (u^3 - u) + cabin_shift (1 - u^2)): the ends stay
///      put; overhang > 0 squeezes the middle and stretches bonnet and boot (the wheelbase
///      shrinks with it), cabin_shift > 0 moves the middle (cabin) forward. Monotone for the
///      validated ranges, so no surface folds over.
///   2. roof height   z' = z + roof H s(t) (1 - u^2): s is a smoothstep from the belt line
///      (t = 0.5) to the top, so wheels and sills stay, the glasshouse rises or sinks.
///   3. tumblehome    y' = y (1 - taper s(t)): the upper body narrows (taper > 0) or widens.
///   4. size          anisotropic scale to length x width x height drawn around the source's size
///      (relative change <= max_scale_change per axis) and clamped into the ranges of real cars
///      (a source already outside a range keeps its own size as the bound on that side).
/// Not in the family: ride height and wheel size (they would distort the wheels).
///
/// Splicing (off by default) makes shapes that no single source has: before the deformation, a
/// share of the variants joins the front of one training mesh to the rear of another, the other
/// fitted to the first's bounding box and both cut at one plane x = c L/2 across the length
/// (|c| <= max_splice_offset, between the axles), so that a front and a wheelbase from one car
/// meet a rear from another. The rear's height and width are then scaled so that its section at
/// the cut matches the front's (the scale fading to 1 at the rear end, ratios clamped to
/// [1/1.5, 1.5]): roof line and sides meet at the seam instead of stepping, except where the two
/// sections differ by more than the clamp.

#include <cstdint>
#include <string>
#include <vector>

#include "lidar_completion/sim/mesh_library.h"

namespace lidar_completion {

struct ShapeAugmentationConfig {
  /// Deformed variants per training mesh, besides the unmodified mesh; 0 = augmentation off.
  std::size_t variants_per_mesh = 0;
  /// Real cars' extents, metres (KITTI cars: length about 3.2-5.5 m).
  double min_length = 3.2, max_length = 5.5;
  double min_width = 1.4, max_width = 2.1;
  double min_height = 1.2, max_height = 2.1;
  double max_scale_change = 0.12;  ///< relative, per axis, in [0, 0.5]
  double max_overhang = 0.2;       ///< |overhang| bound, in [0, 0.25]
  double max_cabin_shift = 0.12;   ///< |cabin_shift| bound, in [0, 0.15]
  double max_roof_change = 0.08;   ///< |roof| bound (fraction of the height), in [0, 0.15]
  double max_taper = 0.1;          ///< |taper| bound, in [0, 0.2]
  /// Share of the variants spliced from two training meshes (file comment), in [0, 1]; 0 = off.
  double splice_probability = 0;
  /// |c| bound of the cut, as a fraction of the half length from the box centre, in [0, 0.5].
  double max_splice_offset = 0.2;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const;
};

/// One drawn member of the family (see the file comment).
struct ShapeDeformation {
  double overhang = 0, cabin_shift = 0, roof = 0, taper = 0;
  double length = 0, width = 0, height = 0;  ///< target extents, metres
};

/// Draws the deformation of `variant` for a mesh of `extent` (L, W, H); deterministic in
/// (config, extent, seed).
ShapeDeformation drawDeformation(const ShapeAugmentationConfig& config,
                                 const Eigen::Vector3d& extent, std::uint64_t seed);

/// The mesh deformed by `d`, re-centred on its bounding box, with exactly d's extents.
/// Throws InvalidInput on a mesh without triangles or with a flat extent.
TriangleMesh deformMesh(const TriangleMesh& mesh, const ShapeDeformation& d);

/// `front`'s part ahead of the plane x = cut_u L/2 (L: front's length, x from front's box
/// centre) and `rear`'s part behind it, `rear` first fitted to `front`'s bounding box (centre
/// and extents) and its section at the cut matched to `front`'s (file comment); triangles
/// across the plane are clipped at it. Throws InvalidInput on a mesh without triangles, a flat
/// mesh or |cut_u| >= 1.
TriangleMesh spliceMeshes(const TriangleMesh& front, const TriangleMesh& rear, double cut_u);

/// Variant `variant` (>= 1) of `source`: id "<id>~aNN", same class and split, deformed mesh and
/// box. `seed` is the data set's seed. With splicing on, `partners` are the meshes a spliced
/// variant may take its other half from (the training split; `source` itself is skipped);
/// the variant's `splice_partner` names the one drawn. Without splicing the variant does not
/// depend on `partners`.
LibraryMesh makeVariant(const LibraryMesh& source, const ShapeAugmentationConfig& config,
                        std::size_t variant, std::uint64_t seed,
                        const std::vector<const LibraryMesh*>& partners = {});

/// The source mesh id of a variant id ("suv_3~a07" -> "suv_3"); an original id is returned as is.
std::string sourceMeshId(const std::string& id);

}  // namespace lidar_completion
