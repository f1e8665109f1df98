#pragma once
/// Completing one object: a canonical-frame partial cloud in, the completed cloud out. Hides the
/// network (native libtorch or TorchScript) behind one interface; no torch header here.

#include <memory>
#include <optional>
#include <string>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/core/surface_projection.h"
#include "lidar_completion/model/manifest.h"

namespace lidar_completion {

struct CompleterConfig {
  std::string model_path;  ///< NAME.pt (native) or NAME.ts (TorchScript), with NAME.yaml beside it
  int num_threads = 1;     ///< threads of one inference (setComputeThreads: process-wide setting)
  /// glibc malloc tuned for small-batch inference (mmap/trim thresholds, top pad; process-wide):
  /// without it every activation tensor pays page faults (docs/BENCHMARKS.md).
  bool tune_allocator = true;
  /// The network's points near the measured surface are projected onto it after the forward
  /// pass (core/surface_projection.h; radius in the canonical frame). radius 0: the network's own
  /// points, as the trainer's validation sees them.
  SurfaceProjectionConfig surface_projection;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class Completer {
 public:
  virtual ~Completer() = default;
  /// Loads the manifest, checks the weights' checksum, loads the network once. Throws
  /// ModelError with the reason (missing or corrupt file, wrong architecture, checksum), and
  /// std::invalid_argument on a bad config.
  static std::unique_ptr<Completer> load(const CompleterConfig& config);

  /// input: the object's points in the canonical frame (>= 1 point, finite). Inputs larger than
  /// the manifest's max_input_points are subsampled uniformly for the network (fixed seed, so
  /// the same input gives the same output); the surface projection uses all of them. Returns
  /// network().outputPoints() points in the canonical frame. Thread-safe: concurrent calls run
  /// concurrently (the network is read-only in inference mode; each call uses the process-wide
  /// libtorch thread count). `box`: the proportions of the box the input was canonicalised by,
  /// for a box_input network (others ignore it); without it such a network is told the input's
  /// own extents (BoxProportions::ofCanonicalPoints), a lower bound of the car's. Throws
  /// InvalidInput on an empty or non-finite input or unusable proportions.
  PointCloud complete(const PointCloud& canonical_input,
                      const std::optional<BoxProportions>& box = std::nullopt);
  /// Several objects at once, as complete() on each: a native network completes them in one
  /// forward pass on their points packed together (no padding): ten cars in 0.84-0.98 of the
  /// time of one pass each on 2 threads, level on 1 (docs/BENCHMARKS.md, "A sweep's objects in
  /// one forward pass"; the node keeps one pass per object); a TorchScript model completes them
  /// one by one. Each completion equals complete()'s within
  /// float rounding (the products are blocked differently). `boxes`: empty, or one per input.
  /// Checks every input first and throws as complete() does for the first bad one, completing
  /// none. Thread-safe as complete().
  std::vector<PointCloud> completeBatch(
      const std::vector<PointCloud>& canonical_inputs,
      const std::vector<std::optional<BoxProportions>>& boxes = {});
  const ModelManifest& manifest() const { return manifest_; }
  const SurfaceProjectionConfig& surfaceProjection() const { return surface_projection_; }
  /// Changes the projection of later complete() calls (validated first: std::invalid_argument
  /// naming the field, and nothing changes). Not while a complete() call runs.
  void setSurfaceProjection(const SurfaceProjectionConfig& config);

 protected:
  /// The network's own output for a checked, canonical input.
  virtual PointCloud completeWithNetwork(const PointCloud& canonical_input,
                                         const BoxProportions& box) = 0;
  /// The network's own outputs for checked inputs (boxes: one per input); by default one
  /// completeWithNetwork call each.
  virtual std::vector<PointCloud> completeBatchWithNetwork(
      const std::vector<PointCloud>& canonical_inputs, const std::vector<BoxProportions>& boxes);
  ModelManifest manifest_;

 private:
  /// Checks one input (InvalidInput) and returns the proportions its network is told.
  BoxProportions checkedProportions(const PointCloud& canonical_input,
                                    const std::optional<BoxProportions>& box) const;
  PointCloud projected(PointCloud network_points, const PointCloud& canonical_input) const;
  SurfaceProjectionConfig surface_projection_;
};

/// Keeps freed tensor buffers in glibc's heap instead of returning them to the OS (mmap/munmap
/// and trimming cost page faults on every new activation): used by inference
/// (CompleterConfig::tune_allocator) and by training alike. Idempotent, process-wide.
void tuneAllocatorForTorch();

/// Sets the threads one torch call may use, process-wide: libtorch's intra-op pool and, when
/// libtorch runs on OpenBLAS (Debian's), OpenBLAS's own pool, which at::set_num_threads leaves at
/// one thread per core. Left there, its idle workers spin in sched_yield between calls and
/// concurrent callers (objects completed side by side) share the one pool: in the 10 Hz
/// replay that tripled the per-object inference time (docs/BENCHMARKS.md). threads >= 1.
/// Returns OpenBLAS's thread count after the call, or 0 when the BLAS is not OpenBLAS.
int setComputeThreads(int threads);

}  // namespace lidar_completion
