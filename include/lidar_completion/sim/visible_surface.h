#pragma once
/// The part of a mesh's surface that some sensor outside the car could see. Source meshes model
/// more than a LiDAR ever returns: seats, dashboards, engine bays, cabin floors and panels inside
/// the body (11-37% of the surface of 19 of the 33 training meshes and of two of the 9 test
/// meshes; docs/DATA.md, "The visible surface"). A complete cloud sampled from every triangle puts
/// that share of its points inside the car, where no scan can give evidence and where a grasp
/// planner has no use for them; the visible surface is the shell a scan can show.
///
/// A surface point is visible when a ray from far outside along one of `directions` viewing
/// directions (a Fibonacci sphere, object frame: z up) reaches it before any other triangle.
/// Directions more than `min_elevation_deg` below the horizon are left out. No road is modelled,
/// so the default 10 degrees graze a modelled floor pan from outside and it counts (the outer
/// shell), while a cabin behind an open bottom stays hidden; 0 would hide the floor pan too,
/// -90 would let every direction from below look into an open-bottomed body.

#include <cstddef>
#include <cstdint>
#include <string>

#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/sim/mesh.h"

namespace lidar_completion {

/// Which surface a complete cloud samples: every triangle of the mesh (the data sets' complete/
/// folders, the MMD bank) or its visible part (visible_complete/ folders).
enum class CompleteSurface { kMesh, kVisible };
/// "mesh" or "visible"; anything else throws std::invalid_argument naming `key` and the value.
CompleteSurface parseCompleteSurface(const std::string& value, const std::string& key);

struct VisibleSurfaceConfig {
  /// Viewing directions on the whole sphere before the elevation cut (400: one every ~8 degrees).
  std::size_t directions = 400;
  /// Lowest viewing elevation, degrees (negative: from below the horizon).
  double min_elevation_deg = -10.0;
  /// A ray's first hit within this of the point (metres) reaches it.
  double tolerance = 0.005;
  /// Throws std::invalid_argument naming the field: directions in [8, 100000], min_elevation_deg
  /// in [-90, 80], tolerance in (0, 0.1].
  void validate() const;
};

/// `count` points uniform by area over the visible part of `mesh` (object frame, metres),
/// reproducible for a seed: surface samples drawn in batches, the hidden ones dropped. Throws
/// InvalidInput when the mesh has no area or (almost) none of it is visible.
PointCloud sampleVisibleSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed,
                                const VisibleSurfaceConfig& config = {});

/// The share of `count` surface samples of `mesh` that no viewing direction reaches (0-1).
double hiddenSurfaceShare(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed,
                          const VisibleSurfaceConfig& config = {});

}  // namespace lidar_completion
