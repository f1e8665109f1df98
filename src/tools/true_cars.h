#pragma once
// The simulated drives' true cars, for the tools that score completions against them
// (segment-eval, track-eval).
#include <map>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/sim/scene.h"
#include "lidar_completion/sim/visible_surface.h"

namespace lidar_completion::tools {

/// The cars' complete clouds (canonical frame: every triangle or the visible surface), made
/// once per mesh rather than once per car and sweep.
class TrueClouds {
 public:
  explicit TrueClouds(CompleteSurface surface) : surface_(surface) {}
  const PointCloud& of(const LibraryMesh& mesh) {
    auto it = clouds_.find(&mesh);
    if (it == clouds_.end())
      it = clouds_.emplace(&mesh, completeCanonical(mesh, 16384, 7, surface_)).first;
    return it->second;
  }

 private:
  CompleteSurface surface_;
  std::map<const LibraryMesh*, PointCloud> clouds_;
};

/// The true car and a scorer of completions (sensor frame) against it, in its box's canonical
/// frame: CD-L1 and F1@1% as `eval` scores them.
struct TrueCar {
  CanonicalFrame frame;
  const PointCloud& canonical;  ///< the car's complete cloud
  TrueCar(const SceneObject& car, TrueClouds& clouds)
      : frame(CanonicalFrame::fromBox(car.box)), canonical(clouds.of(*car.mesh)) {}
  ChamferMetrics score(const PointCloud& completion) const {
    return chamferMetrics(frame.toCanonical(completion), canonical);
  }
};

}  // namespace lidar_completion::tools
