#pragma once
/// The MMD reference bank: complete clouds of the training cars, and an exact search for the bank
/// cloud closest in CD-L2 to a completion that is fast enough to run per object online.
///
/// Exactness comes from lower bounds that prune, never from approximation (docs/LOSSES.md, MMD):
///  - completion -> bank: every bank cloud keeps its distance field d_B sampled on a grid shared
///    by the bank; d_B is 1-Lipschitz, so d(q, B) >= d_B(node) - |q - node| for any grid node,
///    and d_B^2 - |x|^2 is concave, so trilinear weights of q's cell bound d(q, B)^2 from below.
///  - bank -> completion: the completion's own distance field d_Q, per object, splatted exactly
///    near the completion on the bank grid and sampled lazily on a coarser grid where the bank's
///    points fall; d(b, Q) >= d_Q(node) - |b - node|.
/// Candidates are visited in the order of their bounds; a candidate is dropped as soon as its
/// bound, tightened point by point with exact nearest-neighbour distances, exceeds the best CD-L2
/// found so far. The result equals the brute-force minimum (tests check it).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lidar_completion/core/nearest_neighbor.h"
#include "lidar_completion/core/point_cloud.h"

namespace lidar_completion {

struct ReferenceBankConfig {
  /// Nodes of the grid on which each bank cloud's distance field is stored (4 bytes per node and
  /// bank cloud). More nodes: tighter bounds, more memory, a longer build.
  std::size_t distance_field_nodes = std::size_t{1} << 16;
  /// Cell of the grid for the completion's distance field, as a multiple of the bank grid's cell.
  /// Coarser: fewer nearest-neighbour queries per object, looser bank -> completion bounds.
  int completion_cell_factor = 3;
  /// The completion's distance field is also splatted exactly on the bank grid up to this many
  /// cells from each completion point ((2k+1)^3 nodes per point).
  int completion_splat_cells = 2;
  /// Threads that build the bank's distance fields.
  int num_threads = 1;
  /// Threads of one search (bounds and exact values of different candidates in parallel); they
  /// are started with the bank and wait between searches.
  int search_threads = 1;

  /// Throws InvalidInput naming the bad field.
  void validate() const;
};

/// How `ReferenceBank::closest` searches; all three give the same minimum.
enum class BankSearch {
  pruned,      ///< lower bounds and early exit (the default)
  early_exit,  ///< every bank cloud, each summed until it exceeds the best so far
  brute_force  ///< every bank cloud summed in full: the reference for tests and benchmarks
};

class ReferenceBank {
 public:
  /// Throws InvalidInput on an empty bank, an empty or non-finite cloud, or a names/clouds
  /// count mismatch; names default to the cloud index.
  explicit ReferenceBank(std::vector<PointCloud> clouds, std::vector<std::string> names = {},
                         const ReferenceBankConfig& config = {});
  ~ReferenceBank();
  ReferenceBank(ReferenceBank&&) noexcept;
  ReferenceBank& operator=(ReferenceBank&&) noexcept;

  /// Loads every .pcd and .ply file of a directory (sorted by name). Throws PointCloudIoError
  /// when the directory is missing or holds no cloud.
  static ReferenceBank loadDirectory(const std::string& directory,
                                     const ReferenceBankConfig& config = {});

  struct Match {
    double cd_l2;       ///< CD-L2 to the closest bank cloud
    std::size_t index;  ///< which bank cloud
  };
  /// Work done by one search, for benchmarks and tests.
  struct SearchStats {
    std::size_t exact_started = 0;    ///< candidates whose exact CD-L2 was begun
    std::size_t exact_completed = 0;  ///< ... and summed in full
    std::size_t second_bounds = 0;    ///< bank -> completion bounds computed
    std::size_t field_queries = 0;    ///< completion distance-field nodes computed
    std::size_t exact_queries = 0;    ///< exact nearest-neighbour queries
    std::size_t bank_points = 0;      ///< bank points looked at for bank -> completion bounds
    std::size_t certified = 0;        ///< ... whose nearest completion point the grid proved
    std::size_t quick_bounds = 0;     ///< within: clouds given the quick upper bound
  };
  /// The exact minimum over the bank of CD-L2(completion, bank cloud). Throws InvalidInput on an
  /// empty or non-finite completion.
  Match closest(const PointCloud& completion, BankSearch search = BankSearch::pruned,
                SearchStats* stats = nullptr) const;
  /// The quality gate's question, MMD <= threshold: whether some bank cloud is within
  /// `threshold` in CD-L2. Exact like closest (an exact value within 1e-12 relative of the
  /// threshold counts as within: summation orders differ), and cheaper: first a quick upper
  /// bound of the CD-L2 to the two clouds that look closest (the bank's distance fields at the
  /// completion's nearest nodes one way, one exact query per fine node the cloud occupies the
  /// other; one thread, ~10x cheaper than `closest`), which answers most yeses at a threshold
  /// well above the typical MMD; then the pruned search, which stops at the first cloud proven
  /// within (by an upper bound or its exact value), or once every lower bound exceeds the
  /// threshold. When the answer is yes and `match` is given, it gets that cloud and
  /// an upper bound of its CD-L2 (<= threshold), not the minimum. Throws InvalidInput on a bad
  /// completion or a negative or non-finite threshold.
  /// `quick_bound` false skips the quick upper bound (the pruned search alone: for benchmarks).
  bool within(const PointCloud& completion, double threshold, Match* match = nullptr,
              SearchStats* stats = nullptr, bool quick_bound = true) const;
  /// The same question for a completion indexed once (the node's Fidelity and Consistency share
  /// the tree): the quick bound's queries use its tree instead of building one.
  bool within(const IndexedCloud& completion, double threshold, Match* match = nullptr,
              SearchStats* stats = nullptr, bool quick_bound = true) const;

  std::size_t size() const { return clouds_.size(); }
  /// Bank cloud i: the same points as given, reordered along the bank grid (for locality).
  const PointCloud& cloud(std::size_t i) const { return clouds_[i]; }
  const std::string& name(std::size_t i) const { return names_[i]; }
  /// Bytes held by the distance fields and per-point bound data (not the clouds and trees).
  std::size_t indexBytes() const;
  /// Cell of the bank's distance-field grid (canonical-frame units).
  double gridCell() const;

 private:
  struct Index;
  /// closest (threshold = inf) or within (finite threshold: the first cloud proven within it;
  /// index = size() when there is none).
  Match search(const PointCloud& completion, BankSearch search, SearchStats* stats,
               double threshold) const;
  /// brute_force and early_exit: every cloud in turn, exact.
  Match exhaustive(const PointCloud& completion, BankSearch search, SearchStats& stats,
                   double threshold) const;
  class PrunedSearch;  ///< pruned: the lower-bound stages and the exact candidates
  /// within's first try: an upper bound <= threshold for some cloud (index = size() if none).
  Match quickUpperBound(const IndexedCloud& completion, double threshold, SearchStats* stats) const;
  std::vector<PointCloud> clouds_;
  std::vector<std::string> names_;
  std::vector<KdTree<double>> trees_;
  std::unique_ptr<Index> index_;
};

}  // namespace lidar_completion
