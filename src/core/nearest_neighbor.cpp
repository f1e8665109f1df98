#include "lidar_completion/core/nearest_neighbor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nanoflann.hpp>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "lidar_completion/core/parallel.h"

namespace lidar_completion {
namespace {

template <typename Scalar>
struct CloudAdaptor {
  CloudView<Scalar> cloud;
  std::size_t kdtree_get_point_count() const { return cloud.size; }
  Scalar kdtree_get_pt(std::size_t i, std::size_t dim) const { return cloud.xyz[3 * i + dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

template <typename Scalar>
using Tree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<Scalar, CloudAdaptor<Scalar>, Scalar, std::uint32_t>,
    CloudAdaptor<Scalar>, 3, std::uint32_t>;

template <typename Scalar>
inline Scalar squaredDistance(const Scalar* a, const Scalar* b) {
  const Scalar dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

template <typename Scalar>
void bruteForce(CloudView<Scalar> query, std::size_t begin, std::size_t end,
                CloudView<Scalar> reference, std::int64_t* index, Scalar* squared) {
  for (std::size_t i = begin; i < end; ++i) {
    const Scalar* q = query.point(i);
    Scalar best = std::numeric_limits<Scalar>::max();
    std::int64_t best_index = 0;
    for (std::size_t k = 0; k < reference.size; ++k) {
      const Scalar d = squaredDistance(q, reference.point(k));
      if (d < best) {
        best = d;
        best_index = static_cast<std::int64_t>(k);
      }
    }
    index[i] = best_index;
    squared[i] = best;
  }
}

/// nanoflann's result-set interface for the k nearest points at most `bound` away (squared),
/// nearest first. Unlike nanoflann's KNNResultSet it prunes by the bound before k points are
/// found; among equal distances the point found first stays first, as there.
template <typename Scalar>
class BoundedNearestK {
 public:
  BoundedNearestK(std::size_t k, Scalar bound, std::uint32_t* indices, Scalar* squared)
      : k_(k), indices_(indices), squared_(squared) {
    // nanoflann keeps a point when its distance is below worstDist(): the next value up keeps
    // the points exactly at the bound.
    bound_ = std::nextafter(bound, std::numeric_limits<Scalar>::infinity());
  }
  std::size_t size() const { return count_; }
  bool full() const { return count_ == k_; }
  Scalar worstDist() const { return full() ? squared_[k_ - 1] : bound_; }
  bool addPoint(Scalar squared, std::uint32_t index) {
    // nanoflann reads worstDist() once per leaf, so a point may arrive that is no longer closer.
    if (full() && !(squared < squared_[k_ - 1]))
      return true;
    std::size_t i = full() ? k_ - 1 : count_++;  // full: the farthest kept point drops out
    for (; i > 0 && squared_[i - 1] > squared; --i) {
      squared_[i] = squared_[i - 1];
      indices_[i] = indices_[i - 1];
    }
    squared_[i] = squared;
    indices_[i] = index;
    return true;  // the search goes on
  }

 private:
  std::size_t k_, count_ = 0;
  Scalar bound_;
  std::uint32_t* indices_;
  Scalar* squared_;
};

/// A reference set prepared for searching: a tree, or nothing when brute force is cheaper.
template <typename Scalar>
struct SearchTarget {
  CloudAdaptor<Scalar> adaptor;
  std::unique_ptr<Tree<Scalar>> tree;

  void build(CloudView<Scalar> reference, const NearestNeighborConfig& config) {
    adaptor.cloud = reference;
    if (reference.size > config.brute_force_max_points) {
      tree = std::make_unique<Tree<Scalar>>(
          3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(config.leaf_size));
    }
  }

  void query(CloudView<Scalar> queries, std::size_t begin, std::size_t end, std::int64_t* index,
             Scalar* squared) const {
    if (!tree) {
      bruteForce(queries, begin, end, adaptor.cloud, index, squared);
      return;
    }
    const nanoflann::SearchParams params;
    for (std::size_t i = begin; i < end; ++i) {
      std::uint32_t found = 0;
      Scalar distance = 0;
      nanoflann::KNNResultSet<Scalar, std::uint32_t> result(1);
      result.init(&found, &distance);
      tree->findNeighbors(result, queries.point(i), params);
      index[i] = found;
      squared[i] = distance;
    }
  }
};

}  // namespace

void NearestNeighborConfig::validate() const {
  if (num_threads < 0) {
    throw std::invalid_argument("nearest_neighbor.num_threads must be >= 0 (0 = all cores), got " +
                                std::to_string(num_threads));
  }
  if (leaf_size < 1)
    throw std::invalid_argument("nearest_neighbor.leaf_size must be >= 1");
  if (query_chunk < 1)
    throw std::invalid_argument("nearest_neighbor.query_chunk must be >= 1");
}

int NearestNeighborConfig::resolvedThreads() const {
  if (num_threads > 0)
    return num_threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

template <typename Scalar>
void RaggedBatch<Scalar>::validate(const char* what) const {
  if (offsets.empty() || offsets.front() != 0) {
    throw InvalidInput(std::string(what) + ": batch offsets must start at 0");
  }
  for (std::size_t b = 0; b + 1 < offsets.size(); ++b) {
    if (offsets[b + 1] < offsets[b]) {
      throw InvalidInput(std::string(what) + ": batch offsets decrease at element " +
                         std::to_string(b));
    }
    if (offsets[b + 1] == offsets[b]) {
      throw InvalidInput(std::string(what) + ": batch element " + std::to_string(b) +
                         " has no points");
    }
  }
  if (totalPoints() > 0 && xyz == nullptr) {
    throw InvalidInput(std::string(what) + ": null point data");
  }
}

template <typename Scalar>
RaggedBatch<Scalar> uniformBatch(const Scalar* xyz, std::size_t batch, std::size_t points) {
  RaggedBatch<Scalar> result;
  result.xyz = xyz;
  result.offsets.resize(batch + 1);
  for (std::size_t b = 0; b <= batch; ++b)
    result.offsets[b] = b * points;
  return result;
}

template <typename Scalar>
void nearestNeighbors(CloudView<Scalar> query, CloudView<Scalar> reference, std::int64_t* index,
                      Scalar* squared_distance, const NearestNeighborConfig& config) {
  config.validate();
  if (reference.size == 0)
    throw InvalidInput("nearest neighbour search: reference set is empty");
  if (query.size == 0)
    return;
  SearchTarget<Scalar> target;
  target.build(reference, config);
  const std::size_t chunks = (query.size + config.query_chunk - 1) / config.query_chunk;
  parallelFor(chunks, config.resolvedThreads(), [&](std::size_t c) {
    const std::size_t begin = c * config.query_chunk;
    const std::size_t end = std::min(query.size, begin + config.query_chunk);
    target.query(query, begin, end, index, squared_distance);
  });
}

template <typename Scalar>
void bidirectionalNearestNeighbors(const RaggedBatch<Scalar>& x, const RaggedBatch<Scalar>& y,
                                   const BidirectionalBuffers<Scalar>& out,
                                   const NearestNeighborConfig& config) {
  config.validate();
  x.validate("x");
  y.validate("y");
  if (x.batchSize() != y.batchSize()) {
    throw InvalidInput("batch sizes differ: x has " + std::to_string(x.batchSize()) +
                       " elements, y has " + std::to_string(y.batchSize()));
  }
  const std::size_t batch = x.batchSize();
  const int threads = config.resolvedThreads();
  // targets[2b] searches y_b (for x -> y), targets[2b + 1] searches x_b (for y -> x).
  std::vector<SearchTarget<Scalar>> targets(2 * batch);
  parallelFor(2 * batch, threads, [&](std::size_t t) {
    const std::size_t b = t / 2;
    targets[t].build(t % 2 == 0 ? y.element(b) : x.element(b), config);
  });

  struct QueryItem {
    std::size_t target, begin, end;
  };
  std::vector<QueryItem> items;
  for (std::size_t t = 0; t < 2 * batch; ++t) {
    const std::size_t n = (t % 2 == 0 ? x : y).size(t / 2);
    for (std::size_t begin = 0; begin < n; begin += config.query_chunk) {
      items.push_back({t, begin, std::min(n, begin + config.query_chunk)});
    }
  }
  parallelFor(items.size(), threads, [&](std::size_t i) {
    const QueryItem& item = items[i];
    const std::size_t b = item.target / 2;
    if (item.target % 2 == 0) {
      const std::size_t offset = x.offsets[b];
      targets[item.target].query(x.element(b), item.begin, item.end, out.x_to_y_index + offset,
                                 out.x_to_y_squared + offset);
    } else {
      const std::size_t offset = y.offsets[b];
      targets[item.target].query(y.element(b), item.begin, item.end, out.y_to_x_index + offset,
                                 out.y_to_x_squared + offset);
    }
  });
}

BidirectionalResult<double> bidirectionalNearestNeighbors(const PointCloud& x, const PointCloud& y,
                                                          const NearestNeighborConfig& config) {
  if (x.empty())
    throw InvalidInput("nearest neighbour search: first cloud is empty");
  if (y.empty())
    throw InvalidInput("nearest neighbour search: second cloud is empty");
  BidirectionalResult<double> result;
  result.x_to_y_index.resize(x.size());
  result.x_to_y_squared.resize(x.size());
  result.y_to_x_index.resize(y.size());
  result.y_to_x_squared.resize(y.size());
  bidirectionalNearestNeighbors<double>(uniformBatch(x.front().data(), 1, x.size()),
                                        uniformBatch(y.front().data(), 1, y.size()),
                                        {result.x_to_y_index.data(), result.x_to_y_squared.data(),
                                         result.y_to_x_index.data(), result.y_to_x_squared.data()},
                                        config);
  return result;
}

template <typename Scalar>
struct KdTree<Scalar>::Impl {
  CloudAdaptor<Scalar> adaptor;
  Tree<Scalar> tree;
  Impl(CloudView<Scalar> reference, std::size_t leaf)
      : adaptor{reference}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf)) {}
};

template <typename Scalar>
KdTree<Scalar>::KdTree(CloudView<Scalar> reference, std::size_t leaf_size) {
  if (reference.size == 0)
    throw InvalidInput("KD-tree: reference set is empty");
  impl_ = std::make_unique<Impl>(reference, std::max<std::size_t>(1, leaf_size));
}
// Defined here, where Impl is complete.
template <typename Scalar>
KdTree<Scalar>::~KdTree() = default;
template <typename Scalar>
KdTree<Scalar>::KdTree(KdTree&&) noexcept = default;
template <typename Scalar>
KdTree<Scalar>& KdTree<Scalar>::operator=(KdTree&&) noexcept = default;
template <typename Scalar>
void KdTree<Scalar>::nearest(const Scalar* query, std::int64_t* index,
                             Scalar* squared_distance) const {
  std::uint32_t found = 0;
  nanoflann::KNNResultSet<Scalar, std::uint32_t> result(1);
  result.init(&found, squared_distance);
  impl_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  *index = found;
}
template <typename Scalar>
void KdTree<Scalar>::nearestK(const Scalar* query, std::size_t k,
                              std::vector<std::int64_t>& indices,
                              std::vector<Scalar>& squared_distances,
                              Scalar max_squared_distance) const {
  k = std::min(k, size());
  std::vector<std::uint32_t> found(k);
  squared_distances.resize(k);
  BoundedNearestK<Scalar> result(k, max_squared_distance, found.data(), squared_distances.data());
  if (k > 0)
    impl_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  k = result.size();
  indices.assign(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(k));
  squared_distances.resize(k);
}

template <typename Scalar>
void KdTree<Scalar>::withinRadius(const Scalar* query, Scalar radius,
                                  std::vector<std::int64_t>& indices) const {
  std::vector<std::pair<std::uint32_t, Scalar>> matches;
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->tree.radiusSearch(query, radius * radius, matches, params);  // L2_Simple: squared radius
  indices.clear();
  for (const auto& m : matches)
    indices.push_back(m.first);
}

template <typename Scalar>
std::size_t KdTree<Scalar>::size() const {
  return impl_->adaptor.cloud.size;
}

std::vector<std::vector<std::int64_t>> euclideanClustersByRadiusSearch(const PointCloud& cloud,
                                                                       double tolerance,
                                                                       std::size_t min_size,
                                                                       std::size_t max_size) {
  if (!(tolerance > 0))
    throw InvalidInput("euclidean clustering: tolerance must be > 0");
  std::vector<std::vector<std::int64_t>> clusters;
  if (cloud.empty())
    return clusters;
  requireFiniteNonEmpty(view(cloud), "clustering input");
  const KdTree<double> tree(view(cloud));
  std::vector<char> visited(cloud.size(), 0);
  std::vector<std::int64_t> neighbours;
  for (std::size_t seed = 0; seed < cloud.size(); ++seed) {
    if (visited[seed])
      continue;
    std::vector<std::int64_t> cluster{static_cast<std::int64_t>(seed)};
    visited[seed] = 1;
    for (std::size_t head = 0; head < cluster.size(); ++head) {
      tree.withinRadius(cloud[static_cast<std::size_t>(cluster[head])].data(), tolerance,
                        neighbours);
      for (auto n : neighbours) {
        if (!visited[static_cast<std::size_t>(n)]) {
          visited[static_cast<std::size_t>(n)] = 1;
          cluster.push_back(n);
        }
      }
    }
    if (cluster.size() >= min_size && cluster.size() <= max_size) {
      std::sort(cluster.begin(), cluster.end());
      clusters.push_back(std::move(cluster));
    }
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

namespace {

/// Union-find over cells, with path halving.
struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

/// The points of a cloud sorted into cubic cells of side tolerance / sqrt(3) (shrunk by 1e-6,
/// so that two points of one cell are closer than the tolerance whatever the rounding): keys
/// pack three biased 21-bit cell coordinates, so a neighbour's key is the key plus a constant.
struct CellGrid {
  static constexpr std::int64_t kBias = std::int64_t{1} << 20;
  std::vector<std::int64_t> keys;    ///< one per non-empty cell, increasing
  std::vector<std::uint32_t> first;  ///< cell c's points are order[first[c] .. first[c + 1])
  std::vector<std::uint32_t> order;  ///< point indices, cell by cell
  static std::int64_t offset(int dx, int dy, int dz) {
    return (static_cast<std::int64_t>(dx) << 42) + (static_cast<std::int64_t>(dy) << 21) + dz;
  }
  /// False when a cell coordinate does not fit 21 bits (a tiny tolerance on a large cloud).
  bool build(const PointCloud& cloud, double side) {
    std::vector<std::pair<std::int64_t, std::uint32_t>> keyed(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      std::int64_t key = 0;
      for (int axis = 0; axis < 3; ++axis) {
        const double cell = std::floor(cloud[i][axis] / side);
        if (!(std::abs(cell) < static_cast<double>(kBias - 3)))
          return false;
        key = (key << 21) + static_cast<std::int64_t>(cell) + kBias;
      }
      keyed[i] = {key, static_cast<std::uint32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      if (i == 0 || keyed[i].first != keyed[i - 1].first) {
        keys.push_back(keyed[i].first);
        first.push_back(static_cast<std::uint32_t>(i));
      }
      order.push_back(keyed[i].second);
    }
    first.push_back(static_cast<std::uint32_t>(keyed.size()));
    return true;
  }
  /// The cell holding `key`, or -1.
  std::int64_t find(std::int64_t key) const {
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    return it != keys.end() && *it == key ? it - keys.begin() : -1;
  }
};

/// Whether some point of cell a and some point of cell b are closer than the tolerance.
bool cellsTouch(const PointCloud& cloud, const CellGrid& grid, std::size_t a, std::size_t b,
                double squared_tolerance) {
  for (std::uint32_t i = grid.first[a]; i < grid.first[a + 1]; ++i) {
    const Eigen::Vector3d& p = cloud[grid.order[i]];
    for (std::uint32_t j = grid.first[b]; j < grid.first[b + 1]; ++j) {
      const Eigen::Vector3d& q = cloud[grid.order[j]];
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      if (dx * dx + dy * dy + dz * dz < squared_tolerance)
        return true;
    }
  }
  return false;
}

/// The clusters of the components, as euclideanClustersByRadiusSearch orders them: indices
/// increasing within a cluster, clusters by size (largest first), ties by their first index.
std::vector<std::vector<std::int64_t>> clustersOf(const CellGrid& grid, DisjointSets& sets,
                                                  std::size_t points, std::size_t min_size,
                                                  std::size_t max_size) {
  std::vector<std::int64_t> component_of_point(points);
  for (std::size_t c = 0; c + 1 < grid.first.size(); ++c) {
    const std::uint32_t root = sets.find(static_cast<std::uint32_t>(c));
    for (std::uint32_t i = grid.first[c]; i < grid.first[c + 1]; ++i)
      component_of_point[grid.order[i]] = root;
  }
  std::vector<std::int64_t> cluster_of_root(grid.keys.size(), -1);
  std::vector<std::vector<std::int64_t>> clusters;  // in the order of their first point
  for (std::size_t i = 0; i < points; ++i) {
    std::int64_t& cluster = cluster_of_root[static_cast<std::size_t>(component_of_point[i])];
    if (cluster < 0) {
      cluster = static_cast<std::int64_t>(clusters.size());
      clusters.emplace_back();
    }
    clusters[static_cast<std::size_t>(cluster)].push_back(static_cast<std::int64_t>(i));
  }
  clusters.erase(
      std::remove_if(clusters.begin(), clusters.end(),
                     [&](const auto& c) { return c.size() < min_size || c.size() > max_size; }),
      clusters.end());
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace

std::vector<std::vector<std::int64_t>> euclideanClusters(const PointCloud& cloud, double tolerance,
                                                         std::size_t min_size,
                                                         std::size_t max_size) {
  if (!(tolerance > 0))
    throw InvalidInput("euclidean clustering: tolerance must be > 0");
  if (cloud.empty())
    return {};
  requireFiniteNonEmpty(view(cloud), "clustering input");
  CellGrid grid;
  if (cloud.size() > std::numeric_limits<std::uint32_t>::max() / 2 ||
      !grid.build(cloud, tolerance / std::sqrt(3.0) * (1 - 1e-6)))
    return euclideanClustersByRadiusSearch(cloud, tolerance, min_size, max_size);
  // Points closer than the tolerance lie at most two cells apart on each axis: each cell is
  // joined to the later half of its 5 x 5 x 5 neighbourhood where a pair of points touches.
  std::vector<std::int64_t> offsets;
  for (int dx = -2; dx <= 2; ++dx)
    for (int dy = -2; dy <= 2; ++dy)
      for (int dz = -2; dz <= 2; ++dz)
        if (CellGrid::offset(dx, dy, dz) > 0)
          offsets.push_back(CellGrid::offset(dx, dy, dz));
  DisjointSets sets(grid.keys.size());
  const double squared_tolerance = tolerance * tolerance;
  for (std::size_t a = 0; a < grid.keys.size(); ++a) {
    for (const std::int64_t offset : offsets) {
      const std::int64_t b = grid.find(grid.keys[a] + offset);
      if (b < 0 ||
          sets.find(static_cast<std::uint32_t>(a)) == sets.find(static_cast<std::uint32_t>(b)))
        continue;
      if (cellsTouch(cloud, grid, a, static_cast<std::size_t>(b), squared_tolerance))
        sets.unite(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b));
    }
  }
  return clustersOf(grid, sets, cloud.size(), min_size, max_size);
}

#define LC_INSTANTIATE(S)                                                                      \
  template struct RaggedBatch<S>;                                                              \
  template RaggedBatch<S> uniformBatch<S>(const S*, std::size_t, std::size_t);                 \
  template void nearestNeighbors<S>(CloudView<S>, CloudView<S>, std::int64_t*, S*,             \
                                    const NearestNeighborConfig&);                             \
  template void bidirectionalNearestNeighbors<S>(const RaggedBatch<S>&, const RaggedBatch<S>&, \
                                                 const BidirectionalBuffers<S>&,               \
                                                 const NearestNeighborConfig&);                \
  template class KdTree<S>;
LC_INSTANTIATE(float)
LC_INSTANTIATE(double)
#undef LC_INSTANTIATE

IndexedCloud::IndexedCloud(PointCloud cloud) : points(std::move(cloud)), tree(view(points)) {}

}  // namespace lidar_completion
