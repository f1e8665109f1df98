#pragma once
/// Nearest-neighbour search between point sets: a KD-tree (nanoflann) with a brute-force path
/// for tiny reference sets, multi-threaded, float32 and float64, over ragged batches (every batch
/// element has its own point counts; nothing is padded).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

struct NearestNeighborConfig {
  /// Worker threads for tree builds and queries; 0 means one per hardware thread.
  int num_threads = 1;
  /// Reference sets with at most this many points are searched exhaustively (no tree).
  std::size_t brute_force_max_points = 32;
  /// Maximum points per KD-tree leaf (nanoflann's leaf_max_size).
  std::size_t leaf_size = 16;
  /// Queries per work item when a direction is split across threads.
  std::size_t query_chunk = 1024;

  /// Throws std::invalid_argument with the offending key when a value is out of range.
  void validate() const;
  /// num_threads with 0 resolved to the hardware thread count.
  int resolvedThreads() const;
};

/// For each of `query.size` points, the index of its nearest point in `reference` (0-based) and
/// the squared Euclidean distance to it. `index` and `squared_distance` hold query.size entries.
/// Ties are broken by the search order (any nearest point may be returned).
/// Throws InvalidInput when the reference set is empty.
template <typename Scalar>
void nearestNeighbors(CloudView<Scalar> query, CloudView<Scalar> reference, std::int64_t* index,
                      Scalar* squared_distance, const NearestNeighborConfig& config = {});

/// A ragged batch: element b holds points [offsets[b], offsets[b+1]) of the row-major xyz
/// array. offsets has batch_size + 1 entries, starts at 0 and never decreases.
template <typename Scalar>
struct RaggedBatch {
  const Scalar* xyz = nullptr;
  std::vector<std::size_t> offsets{0};

  std::size_t batchSize() const { return offsets.size() - 1; }
  std::size_t totalPoints() const { return offsets.back(); }
  std::size_t size(std::size_t b) const { return offsets[b + 1] - offsets[b]; }
  CloudView<Scalar> element(std::size_t b) const { return {xyz + 3 * offsets[b], size(b)}; }
  /// Throws InvalidInput when offsets are malformed or an element is empty.
  void validate(const char* what) const;
};

/// A batch of equal-sized elements: [batch, points, 3] stored contiguously.
template <typename Scalar>
RaggedBatch<Scalar> uniformBatch(const Scalar* xyz, std::size_t batch, std::size_t points);

/// Output buffers of a bidirectional search, indexed like the inputs' packed points.
/// Indices are local to the batch element (0 .. size(b) - 1 of the other set).
template <typename Scalar>
struct BidirectionalBuffers {
  std::int64_t* x_to_y_index;  ///< [x.totalPoints()]
  Scalar* x_to_y_squared;      ///< [x.totalPoints()]
  std::int64_t* y_to_x_index;  ///< [y.totalPoints()]
  Scalar* y_to_x_squared;      ///< [y.totalPoints()]
};

/// Nearest neighbours in both directions for every batch element: x -> y and y -> x. Tree builds
/// and queries of all elements share one pool of config.num_threads threads.
/// Throws InvalidInput when batch sizes differ or an element is empty.
template <typename Scalar>
void bidirectionalNearestNeighbors(const RaggedBatch<Scalar>& x, const RaggedBatch<Scalar>& y,
                                   const BidirectionalBuffers<Scalar>& out,
                                   const NearestNeighborConfig& config = {});

/// Owning result of a single-pair bidirectional search.
template <typename Scalar>
struct BidirectionalResult {
  std::vector<std::int64_t> x_to_y_index;
  std::vector<Scalar> x_to_y_squared;
  std::vector<std::int64_t> y_to_x_index;
  std::vector<Scalar> y_to_x_squared;
};

/// Convenience overload for one pair of clouds.
BidirectionalResult<double> bidirectionalNearestNeighbors(const PointCloud& x, const PointCloud& y,
                                                          const NearestNeighborConfig& config = {});

/// A KD-tree over one reference cloud, built once and queried many times (for example a bank
/// of reference cars). The cloud must outlive the tree.
template <typename Scalar>
class KdTree {
 public:
  KdTree(CloudView<Scalar> reference, std::size_t leaf_size = 16);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  /// Nearest reference point of `query` (3 values): its index and squared distance.
  void nearest(const Scalar* query, std::int64_t* index, Scalar* squared_distance) const;
  /// The min(k, size()) reference points nearest to `query`, nearest first: indices and squared
  /// distances (both resized). With max_squared_distance, only points at most that far (squared)
  /// are returned, and the search prunes by it from the start: a neighbourhood query (the k
  /// nearest within a radius) costs a fraction of the unbounded one.
  void nearestK(const Scalar* query, std::size_t k, std::vector<std::int64_t>& indices,
                std::vector<Scalar>& squared_distances,
                Scalar max_squared_distance = std::numeric_limits<Scalar>::infinity()) const;
  /// Indices of all reference points within `radius` of `query` (unsorted).
  void withinRadius(const Scalar* query, Scalar radius, std::vector<std::int64_t>& indices) const;
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A cloud with its KD-tree (leaf 16, as the pairwise searches build theirs), built once for
/// metrics that query the same cloud several times: the node measures each completion's
/// Fidelity, MMD gate and Consistency against one tree and keeps a track's last one for the next
/// sweep's Consistency. Neither copied nor moved (the tree points into `points`); share it by
/// pointer. Throws InvalidInput on an empty cloud.
struct IndexedCloud {
  explicit IndexedCloud(PointCloud cloud);
  IndexedCloud(const IndexedCloud&) = delete;
  IndexedCloud& operator=(const IndexedCloud&) = delete;
  const PointCloud points;
  const KdTree<double> tree;  ///< over `points`
};

/// Euclidean clustering (as PCL's EuclideanClusterExtraction): connected components of the graph
/// linking points closer than `tolerance`; clusters outside [min_size, max_size] are dropped.
/// Clusters are sorted by size, largest first (ties: by their first point); each lists point
/// indices in increasing order. Cells of side tolerance / sqrt(3) hold points that are all
/// linked, so only pairs of neighbouring cells not yet joined are searched (docs/BENCHMARKS.md,
/// "Cluster segmenter"); a tolerance too small for the cloud's extent falls back to the search
/// below. Throws InvalidInput on a tolerance <= 0 or a non-finite point.
std::vector<std::vector<std::int64_t>> euclideanClusters(
    const PointCloud& cloud, double tolerance, std::size_t min_size = 1,
    std::size_t max_size = static_cast<std::size_t>(-1));
/// The same clusters by a radius search from every point (a k-d tree breadth-first search, the
/// implementation before session 27): the reference the cell version is tested against.
std::vector<std::vector<std::int64_t>> euclideanClustersByRadiusSearch(
    const PointCloud& cloud, double tolerance, std::size_t min_size = 1,
    std::size_t max_size = static_cast<std::size_t>(-1));

}  // namespace lidar_completion
