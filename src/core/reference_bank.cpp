#include "lidar_completion/core/reference_bank.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/parallel.h"

namespace lidar_completion {

namespace {

/// A regular grid of nodes over a box; points outside use the nearest border nodes, which keeps
/// every bound valid (bounds use the true distance to a node), only looser.
struct Grid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double cell = 1;
  std::array<int, 3> dims{1, 1, 1};

  std::size_t nodes() const {
    return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) *
           static_cast<std::size_t>(dims[2]);
  }
  std::size_t node(std::size_t ix, std::size_t iy, std::size_t iz) const {
    return (ix * static_cast<std::size_t>(dims[1]) + iy) * static_cast<std::size_t>(dims[2]) + iz;
  }
  Eigen::Vector3d position(std::size_t node) const {
    const std::size_t yz = static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(dims[2]);
    const auto ix = static_cast<double>(node / yz);
    const auto iy = static_cast<double>((node / static_cast<std::size_t>(dims[2])) %
                                        static_cast<std::size_t>(dims[1]));
    const auto iz = static_cast<double>(node % static_cast<std::size_t>(dims[2]));
    return origin + cell * Eigen::Vector3d(ix, iy, iz);
  }
  /// The node nearest to p (clamped to the grid) and the distance from p to it.
  std::uint32_t nearestNode(const Eigen::Vector3d& p, double* distance) const {
    std::array<std::size_t, 3> i{};
    for (int a = 0; a < 3; ++a) {
      const double t = std::round((p[a] - origin[a]) / cell);
      i[a] = static_cast<std::size_t>(std::clamp(t, 0.0, static_cast<double>(dims[a] - 1)));
    }
    const std::size_t n = node(i[0], i[1], i[2]);
    *distance = (p - position(n)).norm();
    return static_cast<std::uint32_t>(n);
  }
  /// The 8 corners of the cell that holds p (the border cell when p is outside), the distances
  /// from p to them and p's trilinear weights in the cell (corner c: x bit 2, y bit 1, z bit 0).
  /// Returns false when p is outside the grid: the weights are then not convex.
  bool cellCorners(const Eigen::Vector3d& p, std::uint32_t* corner, double* distance,
                   double* weight) const {
    std::array<std::size_t, 3> i{};
    std::array<double, 3> t{};
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - origin[a]) / cell;
      i[a] = static_cast<std::size_t>(
          std::clamp(std::floor(u), 0.0, static_cast<double>(dims[a] - 2)));
      t[a] = u - static_cast<double>(i[a]);
      inside = inside && t[a] >= 0 && t[a] <= 1;
    }
    for (int c = 0; c < 8; ++c) {
      const std::size_t n = node(i[0] + (c >> 2), i[1] + ((c >> 1) & 1), i[2] + (c & 1));
      corner[c] = static_cast<std::uint32_t>(n);
      distance[c] = (p - position(n)).norm();
      weight[c] = ((c >> 2) ? t[0] : 1 - t[0]) * (((c >> 1) & 1) ? t[1] : 1 - t[1]) *
                  ((c & 1) ? t[2] : 1 - t[2]);
    }
    return inside;
  }
};

Grid makeGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::size_t target_nodes) {
  Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-6);
  double cell = std::cbrt(extent.prod() / static_cast<double>(target_nodes));
  Grid grid;
  for (int attempt = 0; attempt < 64; ++attempt) {
    // Two cells of margin on each side so that completions slightly larger than the bank cars
    // still fall inside.
    grid.cell = cell;
    grid.origin = lo - Eigen::Vector3d::Constant(2 * cell);
    for (int a = 0; a < 3; ++a)
      grid.dims[a] = static_cast<int>(std::ceil(extent[a] / cell)) + 5;
    if (grid.nodes() <= target_nodes)
      break;
    cell *= 1.05;
  }
  return grid;
}

/// Rounding a double to float moves it by less than 2^-24 of its value, so shrinking (growing)
/// it by 2^-22 first gives a float below (above) it: lower bounds stay lower bounds when stored
/// as float, with no branch or libm call in the inner loops. For x >= 0.
constexpr double kFloatSafety = 1.0 / (1 << 22);
inline float floatDown(double x) {
  return static_cast<float>(x * (1.0 - kFloatSafety));
}
inline float floatUp(double x) {
  return static_cast<float>(x * (1.0 + kFloatSafety));
}
/// Shrink factors for float arithmetic on rounded-down values: one operation, and a sum of up to
/// 8 products (relative error under 2^-20).
constexpr float kFloatShrink = 1.0f - 1.0f / (1 << 20);
constexpr float kFloatSumShrink = 1.0f - 1.0f / (1 << 18);

/// Sorts points by their nearest grid node (x-major, z fastest).
void sortByNode(const Grid& grid, PointCloud* cloud) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(cloud->size());
  double offset;
  for (std::size_t k = 0; k < cloud->size(); ++k)
    keyed[k] = {grid.nearestNode((*cloud)[k], &offset), static_cast<std::uint32_t>(k)};
  std::sort(keyed.begin(), keyed.end());
  PointCloud sorted(cloud->size());
  for (std::size_t k = 0; k < keyed.size(); ++k)
    sorted[k] = (*cloud)[keyed[k].second];
  *cloud = std::move(sorted);
}

/// The completion's splatted distance field at one node of the bank grid: its kSplatList nearest
/// completion points (squared distances rounded down, ascending).
constexpr std::size_t kSplatList = 8;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
struct alignas(64) SplatNode {  // one cache line: one miss per node visited
  std::array<float, kSplatList> squared;
  std::array<std::uint32_t, kSplatList> point;
};

/// Per-search buffers; every element the search reads it writes first.
struct SearchScratch {
  std::vector<float> coarse_field;
  std::vector<SplatNode> splat;
  std::vector<std::uint32_t> corner;
  std::vector<double> corner_distance;
  std::vector<float> to_bank_terms;  ///< [point * banks + bank]: stage 1's squared lower bounds
  void prepare(std::size_t coarse_nodes, std::size_t fine_slots, std::size_t completion_points,
               std::size_t banks) {
    coarse_field.resize(coarse_nodes);
    splat.resize(fine_slots);
    corner.resize(8 * completion_points);
    corner_distance.resize(8 * completion_points);
    to_bank_terms.resize(completion_points * banks);
  }
};

double squaredPositive(double x) {
  return x > 0 ? x * x : 0.0;
}

}  // namespace

struct ReferenceBank::Index {
  Grid field_grid;   ///< the bank clouds' distance fields; also the completion's splatted field
  Grid coarse_grid;  ///< the completion's distance field sampled exactly where needed
  double splat_radius = 0;  ///< the splatted field is exact below this distance
  int splat_cells = 2;
  std::unique_ptr<WorkerPool> pool;  ///< search_threads threads, the caller's included
  mutable std::mutex scratch_mutex;
  mutable SearchScratch scratch;  ///< under scratch_mutex
  /// Coarse nodes that hold at least one bank point: where a completion's field is needed.
  std::vector<std::uint32_t> coarse_nodes_used;
  /// Per fine node, its slot among the fine nodes that hold bank points (-1: none): the
  /// completion is splatted only where a bank point will read it.
  std::vector<std::int32_t> fine_slot;
  std::size_t fine_slots = 0;
  /// distance_field[node * banks + i]: distance from the node to bank cloud i, rounded down.
  /// Node-major, so that stage 1 reads one contiguous row per completion point.
  std::vector<float> distance_field;
  std::size_t banks = 0;
  float field(std::size_t node, std::size_t i) const { return distance_field[node * banks + i]; }
  /// Per bank cloud and point: its nearest node in each grid (for the fine grid: that node's
  /// slot, see fine_slot) and the distance to it, rounded up.
  std::vector<std::vector<std::uint32_t>> fine_node, coarse_node;
  std::vector<std::vector<float>> fine_offset, coarse_offset;
  /// Per bank cloud, its points grouped by coarse node: the node, how many points, and their
  /// mean distance to it (rounded up), for a cheap bank -> completion bound over every cloud.
  struct Cluster {
    std::uint32_t node;
    float count;
    float mean_offset;
  };
  std::vector<std::vector<Cluster>> clusters;
  /// Per bank cloud, its points grouped by fine node, for the gate's quick upper bound of
  /// bank -> completion: d(b, Q) <= d(node, Q) + |b - node|, summed per node from the count and
  /// the sums of the offsets and of their squares (both rounded up).
  struct FineCluster {
    std::uint32_t node;
    float count;
    float offset_sum;
    float offset_square_sum;
  };
  std::vector<std::vector<FineCluster>> fine_clusters;
  /// Points grouped by their fine node (node ids and offsets rounded up, one per point).
  static std::vector<FineCluster> groupByNode(const std::vector<std::uint32_t>& node,
                                              const std::vector<float>& offset);
};

std::vector<ReferenceBank::Index::FineCluster> ReferenceBank::Index::groupByNode(
    const std::vector<std::uint32_t>& node, const std::vector<float>& offset) {
  std::vector<std::size_t> order(node.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return node[a] < node[b]; });
  std::vector<FineCluster> clusters;
  for (std::size_t begin = 0; begin < order.size();) {
    double sum = 0, square_sum = 0;
    std::size_t end = begin;
    for (; end < order.size() && node[order[end]] == node[order[begin]]; ++end) {
      const double e = offset[order[end]];
      sum += e;
      square_sum += e * e;
    }
    // The sums are rounded up (relative 1e-9 covers double summation), then stored as float up.
    clusters.push_back({node[order[begin]], static_cast<float>(end - begin),
                        floatUp(sum * (1 + 1e-9)), floatUp(square_sum * (1 + 1e-9))});
    begin = end;
  }
  return clusters;
}

void ReferenceBankConfig::validate() const {
  if (distance_field_nodes < 64 || distance_field_nodes > (std::size_t{1} << 26))
    throw InvalidInput("reference bank: distance_field_nodes must be in [64, 2^26]");
  if (completion_cell_factor < 1 || completion_cell_factor > 64)
    throw InvalidInput("reference bank: completion_cell_factor must be in [1, 64]");
  if (completion_splat_cells < 1 || completion_splat_cells > 8)
    throw InvalidInput("reference bank: completion_splat_cells must be in [1, 8]");
  if (num_threads < 1)
    throw InvalidInput("reference bank: num_threads must be >= 1");
  if (search_threads < 1)
    throw InvalidInput("reference bank: search_threads must be >= 1");
}

ReferenceBank::ReferenceBank(std::vector<PointCloud> clouds, std::vector<std::string> names,
                             const ReferenceBankConfig& config)
    : clouds_(std::move(clouds)), names_(std::move(names)) {
  config.validate();
  if (clouds_.empty())
    throw InvalidInput("reference bank: no clouds");
  if (names_.empty()) {
    for (std::size_t i = 0; i < clouds_.size(); ++i)
      names_.push_back(std::to_string(i));
  }
  if (names_.size() != clouds_.size())
    throw InvalidInput("reference bank: one name per cloud");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < clouds_.size(); ++i) {
    requireFiniteNonEmpty(view(clouds_[i]), "reference bank cloud '" + names_[i] + "'");
    const AxisAlignedBox box = boundingBox(clouds_[i]);
    lo = lo.cwiseMin(box.min);
    hi = hi.cwiseMax(box.max);
  }

  auto index = std::make_unique<Index>();
  index->field_grid = makeGrid(lo, hi, config.distance_field_nodes);
  // Points in grid order (a cloud is a set): the search then reads the per-node data and the
  // trees' leaves nearly in memory order.
  trees_.reserve(clouds_.size());
  for (auto& cloud : clouds_) {
    sortByNode(index->field_grid, &cloud);
    trees_.emplace_back(view(cloud));
  }
  index->coarse_grid = index->field_grid;
  index->coarse_grid.cell *= config.completion_cell_factor;
  for (int a = 0; a < 3; ++a) {
    index->coarse_grid.dims[a] =
        (index->field_grid.dims[a] - 1) / config.completion_cell_factor + 2;
  }
  index->splat_cells = config.completion_splat_cells;
  index->splat_radius = (config.completion_splat_cells + 0.5) * index->field_grid.cell;
  const std::size_t banks = clouds_.size();
  index->banks = banks;
  index->fine_node.resize(banks);
  index->coarse_node.resize(banks);
  index->fine_offset.resize(banks);
  index->coarse_offset.resize(banks);
  index->clusters.resize(banks);
  index->fine_clusters.resize(banks);
  const Grid& field_grid = index->field_grid;
  const Grid& coarse_grid = index->coarse_grid;
  // One work item per slab of nodes (all bank clouds) plus one per bank cloud for its points.
  const std::size_t slabs = 64, nodes = field_grid.nodes();
  index->distance_field.resize(nodes * banks);
  parallelFor(slabs + banks, config.num_threads, [&](std::size_t item) {
    if (item < slabs) {
      const std::size_t begin = nodes * item / slabs, end = nodes * (item + 1) / slabs;
      std::int64_t nearest;
      double d2;
      for (std::size_t node = begin; node < end; ++node) {
        const Eigen::Vector3d p = field_grid.position(node);
        for (std::size_t i = 0; i < banks; ++i) {
          trees_[i].nearest(p.data(), &nearest, &d2);
          index->distance_field[node * banks + i] = floatDown(std::sqrt(d2));
        }
      }
      return;
    }
    const std::size_t i = item - slabs;
    {
      const PointCloud& cloud = clouds_[i];
      index->fine_node[i].resize(cloud.size());
      index->coarse_node[i].resize(cloud.size());
      index->fine_offset[i].resize(cloud.size());
      index->coarse_offset[i].resize(cloud.size());
      for (std::size_t k = 0; k < cloud.size(); ++k) {
        double offset;
        index->fine_node[i][k] = field_grid.nearestNode(cloud[k], &offset);
        index->fine_offset[i][k] = floatUp(offset);
        index->coarse_node[i][k] = coarse_grid.nearestNode(cloud[k], &offset);
        index->coarse_offset[i][k] = floatUp(offset);
      }
      std::vector<std::size_t> by_node(cloud.size());
      std::iota(by_node.begin(), by_node.end(), 0);
      std::sort(by_node.begin(), by_node.end(), [&](std::size_t a, std::size_t b) {
        return index->coarse_node[i][a] < index->coarse_node[i][b];
      });
      for (std::size_t begin = 0; begin < by_node.size();) {
        const std::uint32_t node = index->coarse_node[i][by_node[begin]];
        std::size_t end = begin;
        double offsets = 0;
        for (; end < by_node.size() && index->coarse_node[i][by_node[end]] == node; ++end)
          offsets += static_cast<double>(index->coarse_offset[i][by_node[end]]);
        const double count = static_cast<double>(end - begin);
        index->clusters[i].push_back(
            {node, static_cast<float>(count), floatUp(offsets / count * (1 + 1e-9))});
        begin = end;
      }
      index->fine_clusters[i] = Index::groupByNode(index->fine_node[i], index->fine_offset[i]);
    }
  });
  std::vector<char> used(coarse_grid.nodes(), 0);
  for (const auto& clusters : index->clusters) {
    for (const auto& cluster : clusters)
      used[cluster.node] = 1;
  }
  for (std::size_t node = 0; node < used.size(); ++node) {
    if (used[node])
      index->coarse_nodes_used.push_back(static_cast<std::uint32_t>(node));
  }
  // Slots in node order, so that a row of the splat is contiguous in memory.
  index->fine_slot.assign(field_grid.nodes(), -1);
  for (const auto& nodes_of_cloud : index->fine_node) {
    for (const std::uint32_t node : nodes_of_cloud)
      index->fine_slot[node] = 0;
  }
  for (auto& slot : index->fine_slot) {
    if (slot == 0)
      slot = static_cast<std::int32_t>(index->fine_slots++);
  }
  // Bank points refer to their slot directly.
  for (auto& nodes_of_cloud : index->fine_node) {
    for (std::uint32_t& node : nodes_of_cloud)
      node = static_cast<std::uint32_t>(index->fine_slot[node]);
  }
  index->pool = std::make_unique<WorkerPool>(config.search_threads);
  index_ = std::move(index);
}

// Defined here, where Index is complete (the header only declares it).
ReferenceBank::~ReferenceBank() = default;
ReferenceBank::ReferenceBank(ReferenceBank&&) noexcept = default;
ReferenceBank& ReferenceBank::operator=(ReferenceBank&&) noexcept = default;

ReferenceBank ReferenceBank::loadDirectory(const std::string& directory,
                                           const ReferenceBankConfig& config) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {
    throw PointCloudIoError(directory + ": reference bank directory does not exist");
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(directory)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".pcd" || ext == ".ply"))
      files.push_back(entry.path());
  }
  if (files.empty())
    throw PointCloudIoError(directory + ": no .pcd or .ply file in the bank");
  std::sort(files.begin(), files.end());
  std::vector<PointCloud> clouds;
  std::vector<std::string> names;
  for (const auto& file : files) {
    clouds.push_back(loadPointCloud(file.string()));
    names.push_back(file.filename().string());
  }
  return ReferenceBank(std::move(clouds), std::move(names), config);
}

std::size_t ReferenceBank::indexBytes() const {
  std::size_t bytes = 0;
  bytes += index_->distance_field.size() * sizeof(float);
  for (std::size_t i = 0; i < clouds_.size(); ++i)
    bytes += index_->fine_node[i].size() * 2 * (sizeof(std::uint32_t) + sizeof(float)) +
             index_->clusters[i].size() * sizeof(Index::Cluster) +
             index_->fine_clusters[i].size() * sizeof(Index::FineCluster);
  return bytes;
}

double ReferenceBank::gridCell() const {
  return index_->field_grid.cell;
}

ReferenceBank::Match ReferenceBank::closest(const PointCloud& completion, BankSearch search,
                                            SearchStats* stats) const {
  return this->search(completion, search, stats, std::numeric_limits<double>::infinity());
}

namespace {

void checkWithin(const PointCloud& completion, double threshold) {
  if (!(threshold >= 0) || !std::isfinite(threshold))
    throw InvalidInput("ReferenceBank::within: the threshold must be finite and >= 0");
  requireFiniteNonEmpty(view(completion), "completion");
}

}  // namespace

bool ReferenceBank::within(const PointCloud& completion, double threshold, Match* match,
                           SearchStats* stats, bool quick_bound) const {
  checkWithin(completion, threshold);  // before the tree: its errors name less
  return within(IndexedCloud(completion), threshold, match, stats, quick_bound);
}

bool ReferenceBank::within(const IndexedCloud& completion, double threshold, Match* match,
                           SearchStats* stats, bool quick_bound) const {
  checkWithin(completion.points, threshold);
  SearchStats quick;
  Match found = quick_bound ? quickUpperBound(completion, threshold, &quick)
                            : Match{threshold, clouds_.size()};
  if (found.index >= clouds_.size()) {  // not proven by the quick bound: the full search
    found = search(completion.points, BankSearch::pruned, stats, threshold);
    if (stats) {
      stats->quick_bounds = quick.quick_bounds;
      stats->exact_queries += quick.exact_queries;
    }
  } else if (stats) {
    *stats = quick;
  }
  if (found.index >= clouds_.size())
    return false;
  if (match)
    *match = found;
  return true;
}

ReferenceBank::Match ReferenceBank::quickUpperBound(const IndexedCloud& indexed, double threshold,
                                                    SearchStats* stats) const {
  const PointCloud& completion = indexed.points;
  // Completion -> bank for every cloud from each point's nearest node:
  // d(q, B) <= d_B(node) + |q - node| (the stored field is rounded down: scaled up first).
  const Index& index = *index_;
  const std::size_t banks = clouds_.size(), n = completion.size();
  constexpr double kFieldUp = 1 + 1.0 / (1 << 20);
  std::vector<double> to_bank(banks, 0.0);
  for (const auto& q : completion) {
    double offset;
    const std::size_t node = index.field_grid.nearestNode(q, &offset);
    const float* row = &index.distance_field[node * banks];
    for (std::size_t i = 0; i < banks; ++i) {
      const double d = static_cast<double>(row[i]) * kFieldUp + offset;
      to_bank[i] += d * d;
    }
  }
  std::vector<std::size_t> order(banks);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return to_bank[a] < to_bank[b]; });
  // Bank -> completion for the most promising clouds, per fine node of the cloud:
  // sum_b (D + e_b)^2 = count D^2 + 2 D sum e_b + sum e_b^2 with D = d(node, Q) exact.
  const KdTree<double>& tree = indexed.tree;
  const double inv_n = 1.0 / static_cast<double>(n);
  constexpr std::size_t kTries = 2;
  for (std::size_t r = 0; r < std::min(kTries, banks); ++r) {
    const std::size_t i = order[r];
    const double from_completion = to_bank[i] * inv_n;
    if (from_completion > threshold)
      break;
    ++stats->quick_bounds;
    // The sum only grows: abandoned once it cannot end within the threshold.
    const double limit = (threshold - from_completion) * static_cast<double>(clouds_[i].size());
    double from_bank = 0;
    std::int64_t nearest;
    double d2;
    for (const auto& c : index.fine_clusters[i]) {
      if (from_bank > limit)
        break;
      const Eigen::Vector3d p = index.field_grid.position(c.node);
      tree.nearest(p.data(), &nearest, &d2);
      ++stats->exact_queries;
      const double d = std::sqrt(d2);
      from_bank += c.count * d2 + 2 * d * c.offset_sum + c.offset_square_sum;
    }
    // A relative 1e-9 covers the rounding of the double sums above.
    const double bound =
        (from_completion + from_bank / static_cast<double>(clouds_[i].size())) * (1 + 1e-9);
    if (bound <= threshold)
      return {bound, i};
  }
  return {threshold, banks};
}

ReferenceBank::Match ReferenceBank::exhaustive(const PointCloud& completion, BankSearch search,
                                               SearchStats& s, double threshold) const {
  const KdTree<double> completion_tree(view(completion));
  const double inv_n = 1.0 / static_cast<double>(completion.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Match best = threshold < kInf ? Match{threshold, clouds_.size()} : Match{kInf, 0};
  std::int64_t nearest;
  double d2;
  for (std::size_t i = 0; i < clouds_.size(); ++i) {
    const PointCloud& reference = clouds_[i];
    const double inv_m = 1.0 / static_cast<double>(reference.size());
    const double stop = search == BankSearch::early_exit ? best.cd_l2 : kInf;
    // CD-L2 = sum_x d^2 / n + sum_y d^2 / m: both sums only grow.
    double value = 0;
    ++s.exact_started;
    for (std::size_t j = 0; j < completion.size() && value < stop; ++j, ++s.exact_queries) {
      trees_[i].nearest(completion[j].data(), &nearest, &d2);
      value += d2 * inv_n;
    }
    for (std::size_t k = 0; k < reference.size() && value < stop; ++k, ++s.exact_queries) {
      completion_tree.nearest(reference[k].data(), &nearest, &d2);
      value += d2 * inv_m;
    }
    if (value < best.cd_l2) {
      best = {value, i};
      ++s.exact_completed;
    }
  }
  return best;
}

/// The pruned exact search of one completion: stage 1 bounds every bank cloud from the bank's
/// distance fields and the completion's coarse field; stage 2 tightens the bank -> completion
/// side of the likely ones from the completion splatted on the bank grid; candidates are then
/// evaluated exactly in order of bound, each abandoned once its tightened bound exceeds the
/// best value found (gate mode: the first cloud proven within the threshold ends the search).
class ReferenceBank::PrunedSearch {
 public:
  PrunedSearch(const ReferenceBank& bank, const PointCloud& input, double threshold)
      : bank_(bank),
        index_(*bank.index_),
        grid_(index_.field_grid),
        pool_(*index_.pool),
        threads_(index_.pool->threads()),
        completion_(sortedByNode(input, grid_)),
        tree_(view(completion_)),
        n_(completion_.size()),
        banks_(bank.clouds_.size()),
        inv_n_(1.0 / static_cast<double>(n_)),
        gate_(threshold < kInf),
        threshold_(threshold),
        scratch_lock_(index_.scratch_mutex, std::try_to_lock),
        scratch_(scratch_lock_.owns_lock() ? index_.scratch : own_scratch_),
        best_(gate_ ? Match{threshold, banks_} : Match{kInf, 0}),
        best_value_(best_.cd_l2) {
    // Buffers of the size of the grids, kept between searches: allocating them anew costs page
    // faults. A second search running at the same time gets its own.
    scratch_.prepare(index_.coarse_grid.nodes(), index_.fine_slots, n_, banks_);
  }

  Match run(SearchStats& s) {
    completionField();
    firstBounds();
    splatCompletion();
    evaluateCandidates();
    s.field_queries = field_queries_;
    s.exact_queries = exact_queries_;
    s.exact_started = exact_started_;
    s.exact_completed = exact_completed_;
    s.second_bounds = second_bounds_;
    s.certified = certified_;
    s.bank_points = bank_points_;
    return best_;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  /// A bank point whose nearest completion point stage 2 could not certify: squared-distance
  /// bounds, searched only if its cloud is evaluated.
  struct Open {
    std::uint32_t point;
    double lower;
    double slack;  ///< upper - lower
  };
  struct BankSide {
    double certified = 0;  ///< sum of exact squared distances
    double bound = 0;      ///< sum of the open points' lower bounds
    std::vector<Open> open;
  };
  struct Candidate {
    double bound = 0;
    std::size_t index = 0;
    BankSide side;
  };
  /// One squared distance of a candidate's CD-L2 still bounded, not exact.
  struct Term {
    double weighted_slack;
    double lower;  ///< lower bound of the squared distance
    std::uint32_t point;
    bool from_completion;
  };

  /// The pruned search reads the completion in grid order (for memory locality, as the bank).
  static PointCloud sortedByNode(const PointCloud& input, const Grid& grid) {
    PointCloud sorted = input;
    sortByNode(grid, &sorted);
    return sorted;
  }

  /// The completion's exact distance field on the coarse grid, at every node that holds bank
  /// points: far from the completion, where the splatted field of stage 2 does not reach.
  void completionField() {
    const auto& used = index_.coarse_nodes_used;
    pool_.run(static_cast<std::size_t>(threads_), [&](std::size_t t) {
      std::int64_t nearest;
      double d2;
      for (std::size_t u = t; u < used.size(); u += static_cast<std::size_t>(threads_)) {
        const Eigen::Vector3d p = index_.coarse_grid.position(used[u]);
        tree_.nearest(p.data(), &nearest, &d2);
        scratch_.coarse_field[used[u]] = floatDown(std::sqrt(d2));
      }
    });
    field_queries_ += used.size();
  }

  /// Stage 1, for every bank cloud: completion -> bank from the 8 corners of each completion
  /// point's cell (rows of the node-major fields are contiguous across the bank), the better of
  ///  - Lipschitz: d_B(q) >= d_B(c) - |q - c| for every corner c;
  ///  - concavity: d_B(x)^2 - |x|^2 = min_b (|b|^2 - 2 x.b) is concave, so with q's trilinear
  ///    weights w_c (convex, sum_c w_c c = q): d_B(q)^2 >= sum_c w_c d_B(c)^2 - sum_c w_c
  ///    |c - q|^2, tighter than Lipschitz a cell or more away from the cloud;
  /// plus bank -> completion on the coarse grid by clusters (for the points of one coarse node,
  /// the mean of max(0, d_Q(node) - delta)^2 is at least its value at their mean delta: Jensen,
  /// the function is convex in delta).
  void firstBounds() {
    to_bank_.assign(banks_, 0.0);
    first_bound_.assign(banks_, 0.0);
    // Completion points in one chunk per thread, each with its own sums.
    const auto chunks = static_cast<std::size_t>(threads_);
    std::vector<std::vector<double>> partial(chunks, std::vector<double>(banks_, 0.0));
    pool_.run(chunks, [&](std::size_t chunk) {
      std::vector<float> lipschitz(banks_), weighted(banks_);
      for (std::size_t j = n_ * chunk / chunks; j < n_ * (chunk + 1) / chunks; ++j)
        completionToBankTerms(j, lipschitz, weighted, partial[chunk]);
    });
    for (const auto& sum : partial) {
      for (std::size_t i = 0; i < banks_; ++i)
        to_bank_[i] += sum[i];
    }
    pool_.run(banks_, [&](std::size_t i) {
      double clustered = 0;
      for (const auto& cluster : index_.clusters[i]) {
        clustered += static_cast<double>(cluster.count) *
                     squaredPositive(static_cast<double>(scratch_.coarse_field[cluster.node]) -
                                     static_cast<double>(cluster.mean_offset));
      }
      to_bank_[i] *= inv_n_;
      first_bound_[i] = to_bank_[i] + clustered / static_cast<double>(bank_.clouds_[i].size());
    });
  }

  /// Stage 1's lower bounds of completion point j's squared distance to every bank cloud, into
  /// to_bank_terms and added to `sum` (lipschitz and weighted: the caller's buffers, one entry
  /// per bank cloud).
  void completionToBankTerms(std::size_t j, std::vector<float>& lipschitz,
                             std::vector<float>& weighted, std::vector<double>& sum) {
    std::uint32_t* corner = &scratch_.corner[8 * j];
    double* corner_distance = &scratch_.corner_distance[8 * j];
    std::array<double, 8> weight{};
    const bool inside = grid_.cellCorners(completion_[j], corner, corner_distance, weight.data());
    // spread = sum_c w_c |c - q|^2, rounded up, with an absolute margin for the rounding of the
    // weights themselves; outside the grid the weights are not convex: no such bound.
    double spread = 0;
    std::array<float, 8> weight_f{};
    for (std::size_t c = 0; c < 8; ++c) {
      spread += weight[c] * corner_distance[c] * corner_distance[c];
      weight_f[c] = static_cast<float>(weight[c]);
    }
    const float spread_up = inside ? floatUp(spread + 1e-9 * grid_.cell * grid_.cell)
                                   : std::numeric_limits<float>::infinity();
    std::fill(lipschitz.begin(), lipschitz.end(), 0.0f);
    std::fill(weighted.begin(), weighted.end(), 0.0f);
    for (std::size_t c = 0; c < 8; ++c) {
      const float* row = &index_.distance_field[static_cast<std::size_t>(corner[c]) * banks_];
      const float offset = floatUp(corner_distance[c]);
      for (std::size_t i = 0; i < banks_; ++i) {
        lipschitz[i] = std::max(lipschitz[i], (row[i] - offset) * kFloatShrink);
        weighted[i] += weight_f[c] * row[i] * row[i];
      }
    }
    float* terms = &scratch_.to_bank_terms[j * banks_];
    for (std::size_t i = 0; i < banks_; ++i) {
      // In float for speed: fields are rounded down, offsets and spread up, and the shrink
      // factors cover the rounding of the float arithmetic (weighted sums of 8 products: under
      // 2^-20 relative), so both stay lower bounds.
      const float concave = (weighted[i] * kFloatSumShrink - spread_up) * kFloatShrink;
      terms[i] = std::max(lipschitz[i] * lipschitz[i] * kFloatShrink, std::max(concave, 0.0f));
      sum[i] += static_cast<double>(terms[i]);
    }
  }

  /// Stage 2, bank -> completion: the completion splatted on the bank grid. Every completion
  /// point writes its squared distance into the nodes within splat_cells of its own node, and
  /// each node keeps its kSplatList nearest completion points. A completion point missing from
  /// a node's list is at least as far from the node as the last entry (or splat_radius when the
  /// list is not full). Threads own disjoint x-slabs of the grid (and fill their slots first),
  /// so they never write the same node.
  void splatCompletion() {
    const long slab = (grid_.dims[0] + threads_ - 1) / threads_;
    const std::size_t plane =
        static_cast<std::size_t>(grid_.dims[1]) * static_cast<std::size_t>(grid_.dims[2]);
    SplatNode empty_node;
    empty_node.squared.fill(capSquared());
    empty_node.point.fill(kNone);
    pool_.run(static_cast<std::size_t>(threads_), [&](std::size_t t) {
      const long slab_begin = static_cast<long>(t) * slab;
      const long slab_end = std::min(static_cast<long>(grid_.dims[0]), slab_begin + slab) - 1;
      if (slab_end < slab_begin)
        return;
      for (std::size_t node = static_cast<std::size_t>(slab_begin) * plane;
           node < static_cast<std::size_t>(slab_end + 1) * plane; ++node) {
        if (index_.fine_slot[node] >= 0)
          scratch_.splat[static_cast<std::size_t>(index_.fine_slot[node])] = empty_node;
      }
      for (std::size_t j = 0; j < n_; ++j)
        splatPoint(j, slab_begin, slab_end);
    });
  }

  float capSquared() const { return floatDown(index_.splat_radius * index_.splat_radius); }

  /// Completion point j into the nodes of x-slab [slab_begin, slab_end] within its reach.
  void splatPoint(std::size_t j, long slab_begin, long slab_end) {
    const Eigen::Vector3d& q = completion_[j];
    const long reach = index_.splat_cells;
    const float cap_sq = capSquared();
    SplatNode* const splat = scratch_.splat.data();  // local: stores through it alias nothing
    const std::int32_t* const slot_of = index_.fine_slot.data();
    std::array<long, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      const long c = std::lround((q[a] - grid_.origin[a]) / grid_.cell);
      lo[a] = std::max(0L, c - reach);
      hi[a] = std::min(static_cast<long>(grid_.dims[a]) - 1, c + reach);
    }
    lo[0] = std::max(lo[0], slab_begin);
    hi[0] = std::min(hi[0], slab_end);
    for (long ix = lo[0]; ix <= hi[0]; ++ix) {
      const double dx = grid_.origin[0] + grid_.cell * static_cast<double>(ix) - q[0];
      for (long iy = lo[1]; iy <= hi[1]; ++iy) {
        const double dy = grid_.origin[1] + grid_.cell * static_cast<double>(iy) - q[1];
        const double dxy = dx * dx + dy * dy;
        if (!(dxy < static_cast<double>(cap_sq)))
          continue;  // the whole row is beyond the cap: nothing would change
        // Only the nodes of the row inside the cap's sphere can change (a third of the cube's
        // nodes are outside it); one node of margin on each side for rounding.
        const double half_chord = std::sqrt(static_cast<double>(cap_sq) - dxy) / grid_.cell;
        const double z_center = (q[2] - grid_.origin[2]) / grid_.cell;
        const long z_begin = std::max(lo[2], static_cast<long>(std::floor(z_center - half_chord)));
        const long z_end = std::min(hi[2], static_cast<long>(std::ceil(z_center + half_chord)));
        const std::int32_t* row_slots =
            slot_of + grid_.node(static_cast<std::size_t>(ix), static_cast<std::size_t>(iy), 0);
        for (long iz = z_begin; iz <= z_end; ++iz) {
          if (row_slots[iz] < 0)
            continue;  // no bank point reads this node
          const double dz = grid_.origin[2] + grid_.cell * static_cast<double>(iz) - q[2];
          insertListed(splat[static_cast<std::size_t>(row_slots[iz])], floatDown(dxy + dz * dz),
                       static_cast<std::uint32_t>(j));
        }
      }
    }
  }

  /// Keeps the node's list of its kSplatList nearest completion points sorted.
  static void insertListed(SplatNode& node, float squared, std::uint32_t point) {
    if (!(squared < node.squared[kSplatList - 1]))
      return;
    std::size_t r = kSplatList - 1;
    for (; r > 0 && squared < node.squared[r - 1]; --r) {
      node.squared[r] = node.squared[r - 1];
      node.point[r] = node.point[r - 1];
    }
    node.squared[r] = squared;
    node.point[r] = point;
  }

  /// For a bank point b at node v (|b - v| = delta), every completion point off v's list is at
  /// least last(v) - delta from b: when the nearest listed point is closer than that, it is b's
  /// exact nearest neighbour and needs no search. The others keep a lower and an upper bound.
  /// The candidate is ruled out (nullopt) as soon as to_bank plus the partial sum passes
  /// `limit` (every term is >= 0), checked every 256 points.
  std::optional<BankSide> bankSide(std::size_t i, double limit) {
    BankSide side;
    const PointCloud& cloud = bank_.clouds_[i];
    const double inv_m = 1.0 / static_cast<double>(cloud.size());
    const SplatNode* const splat = scratch_.splat.data();
    const float* const coarse_field = scratch_.coarse_field.data();
    const auto& fine_node = index_.fine_node[i];
    const auto& fine_offset = index_.fine_offset[i];
    for (std::size_t k = 0; k < cloud.size(); ++k) {
      if ((k & 255) == 255 && to_bank_[i] + (side.certified + side.bound) * inv_m > limit) {
        bank_points_ += k;
        return std::nullopt;
      }
      const SplatNode& node = splat[fine_node[k]];  // fine_node holds slots
      const double delta = static_cast<double>(fine_offset[k]);
      double listed_sq = kInf;
      for (std::size_t r = 0; r < kSplatList && node.point[r] != kNone; ++r)
        listed_sq = std::min(listed_sq, (cloud[k] - completion_[node.point[r]]).squaredNorm());
      const double off_list = std::sqrt(static_cast<double>(node.squared[kSplatList - 1])) - delta;
      if (off_list > 0 && listed_sq <= off_list * off_list) {
        side.certified += listed_sq;
        continue;
      }
      const double listed = std::sqrt(listed_sq);
      const double coarse = static_cast<double>(coarse_field[index_.coarse_node[i][k]]);
      const double coarse_offset = static_cast<double>(index_.coarse_offset[i][k]);
      const double lower =
          squaredPositive(std::max(std::min(listed, off_list), coarse - coarse_offset));
      const double upper = std::min(listed, coarse + coarse_offset);
      side.bound += lower;
      side.open.push_back({static_cast<std::uint32_t>(k), lower, upper * upper - lower});
    }
    certified_ += cloud.size() - side.open.size();
    bank_points_ += cloud.size();
    return side;
  }

  /// Stage 2 of one candidate, or false once it is ruled out against `limit`.
  bool secondBound(std::size_t i, double limit, Candidate* out) {
    ++second_bounds_;
    if (first_bound_[i] > limit)
      return false;
    std::optional<BankSide> side = bankSide(i, limit);
    if (!side)
      return false;
    const double bound = to_bank_[i] + (side->certified + side->bound) /
                                           static_cast<double>(bank_.clouds_[i].size());
    if (bound > limit)
      return false;
    *out = {bound, i, std::move(*side)};
    return true;
  }

  /// The best so far, shared by the evaluating threads: a candidate is dropped only when its
  /// bound exceeds a value that some bank cloud reaches, so the answer stays exact.
  void offer(double value, std::size_t i) {
    std::lock_guard<std::mutex> lock(best_mutex_);
    if (gate_) {
      if (!found_.load())
        best_ = {value, i};
      found_.store(true);
      return;
    }
    if (value < best_.cd_l2 || (value == best_.cd_l2 && i < best_.index)) {
      best_ = {value, i};
      best_value_.store(value);
    }
  }

  /// The candidate's bounded terms, both directions, with their slack weighted by 1/size.
  std::vector<Term> termsOf(const Candidate& c) const {
    const std::size_t i = c.index;
    const double inv_m = 1.0 / static_cast<double>(bank_.clouds_[i].size());
    std::vector<Term> terms;
    terms.reserve(c.side.open.size() + n_);
    for (const Open& o : c.side.open)
      terms.push_back({o.slack * inv_m, o.lower, o.point, false});
    for (std::size_t j = 0; j < n_; ++j) {
      double upper = kInf;
      for (std::size_t k = 8 * j; k < 8 * j + 8; ++k) {
        upper = std::min(upper, static_cast<double>(index_.field(scratch_.corner[k], i)) +
                                    scratch_.corner_distance[k]);
      }
      // The very value stage 1 summed into the candidate's bound, so that replacing it by the
      // exact value keeps the running sum a bound.
      const auto lower = static_cast<double>(scratch_.to_bank_terms[j * banks_ + i]);
      terms.push_back(
          {(upper * upper - lower) * inv_n_, lower, static_cast<std::uint32_t>(j), true});
    }
    return terms;
  }

  /// Term indices loosest first, by octave of weighted slack (a counting sort, not a heap: a
  /// loser is usually dropped after a small share of its terms, and within an octave the grid
  /// order of the points keeps the trees' leaves in cache).
  static std::vector<std::uint32_t> loosestFirst(const std::vector<Term>& terms) {
    constexpr int kOctaves = 24;
    double max_slack = 0;
    for (const Term& term : terms)
      max_slack = std::max(max_slack, term.weighted_slack);
    const int top = max_slack > 0 ? std::ilogb(max_slack) : 0;
    auto octave = [&](const Term& term) {
      if (!(term.weighted_slack > 0))
        return kOctaves - 1;
      return std::min(kOctaves - 1, top - std::ilogb(term.weighted_slack));
    };
    std::array<std::uint32_t, kOctaves + 1> start{};
    for (const Term& term : terms)
      ++start[static_cast<std::size_t>(octave(term)) + 1];
    for (std::size_t o = 1; o <= kOctaves; ++o)
      start[o] += start[o - 1];
    std::vector<std::uint32_t> order(terms.size());
    for (std::size_t t = 0; t < terms.size(); ++t)
      order[start[static_cast<std::size_t>(octave(terms[t]))]++] = static_cast<std::uint32_t>(t);
    return order;
  }

  /// The exact CD-L2 of a candidate, abandoned once its bound, with the bound terms replaced
  /// one by one by exact ones (loosest first), exceeds the best so far (the relative slack
  /// keeps exact ties). Gate mode also tightens an upper bound (the factor covers the float
  /// rounding of the stored fields: relative 2^-23 on a square) and stops at a proven yes.
  void evaluate(const Candidate& c) {
    const std::size_t i = c.index;
    const PointCloud& reference = bank_.clouds_[i];
    const double inv_m = 1.0 / static_cast<double>(reference.size());
    const std::vector<Term> terms = termsOf(c);
    const std::vector<std::uint32_t> order = loosestFirst(terms);
    double tightened = c.bound, exact = c.side.certified * inv_m, upper = c.bound;
    for (std::size_t t = 0; gate_ && t < terms.size(); ++t)
      upper += terms[t].weighted_slack;
    auto provenWithin = [&] { return gate_ && upper * (1 + 1e-6) <= threshold_; };
    if (gate_ && (found_.load() || provenWithin())) {
      if (!found_.load())
        offer(upper * (1 + 1e-6), i);
      return;
    }
    std::int64_t nearest;
    double d2;
    std::size_t queries = 0;
    bool dropped = false;
    ++exact_started_;
    for (std::size_t t = 0; t < order.size() && !dropped; ++t) {
      const Term& term = terms[order[t]];
      if (term.from_completion)
        bank_.trees_[i].nearest(completion_[term.point].data(), &nearest, &d2);
      else
        tree_.nearest(reference[term.point].data(), &nearest, &d2);
      const double weight = term.from_completion ? inv_n_ : inv_m;
      ++queries;
      exact += d2 * weight;
      tightened += (d2 - term.lower) * weight;
      dropped = tightened > best_value_.load(std::memory_order_relaxed) * (1 + 1e-12);
      if (gate_) {
        upper += (d2 - term.lower) * weight - term.weighted_slack;
        if (found_.load(std::memory_order_relaxed))
          break;  // another cloud answered: this one's value is not needed
        if (provenWithin()) {
          exact_queries_ += queries;
          offer(upper * (1 + 1e-6), i);
          return;
        }
      }
    }
    exact_queries_ += queries;
    if (gate_ && found_.load())
      return;
    if (!dropped) {
      ++exact_completed_;
      offer(exact, i);
    }
  }

  /// The first candidate is summed in full, both directions in chunks shared by the threads.
  void evaluateInFull(const Candidate& c) {
    const std::size_t i = c.index;
    const PointCloud& reference = bank_.clouds_[i];
    const std::size_t open = c.side.open.size();
    constexpr std::size_t kChunks = 16;  // per direction
    std::array<double, 2 * kChunks> part{};
    pool_.run(2 * kChunks, [&](std::size_t item) {
      std::int64_t nearest;
      double d2, sum = 0;
      const std::size_t chunk = item % kChunks;
      if (item < kChunks) {
        for (std::size_t o = open * chunk / kChunks; o < open * (chunk + 1) / kChunks; ++o) {
          tree_.nearest(reference[c.side.open[o].point].data(), &nearest, &d2);
          sum += d2;
        }
      } else {
        for (std::size_t j = n_ * chunk / kChunks; j < n_ * (chunk + 1) / kChunks; ++j) {
          bank_.trees_[i].nearest(completion_[j].data(), &nearest, &d2);
          sum += d2;
        }
      }
      part[item] = sum;
    });
    double bank_side = c.side.certified, completion_side = 0;
    for (std::size_t chunk = 0; chunk < kChunks; ++chunk) {
      bank_side += part[chunk];
      completion_side += part[kChunks + chunk];
    }
    ++exact_started_;
    ++exact_completed_;
    exact_queries_ += open + n_;
    offer(completion_side * inv_n_ + bank_side / static_cast<double>(reference.size()), i);
  }

  /// Candidates in order of their first bounds. Gate mode: one at a time (the answer is usually
  /// the first one, a yes by its upper bound, or none: every first bound above the threshold).
  /// Otherwise the few best get stage 2 and the best of those is summed in full (the first
  /// upper bound on the answer); the rest that stage 1 cannot rule out get stage 2, then exact
  /// values in order of bound.
  void evaluateCandidates() {
    std::vector<std::size_t> order(banks_);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return first_bound_[a] < first_bound_[b]; });
    if (gate_) {
      for (std::size_t r = 0; r < banks_ && !found_.load(); ++r) {
        if (first_bound_[order[r]] > threshold_)
          break;  // sorted: every later candidate is ruled out as well
        Candidate c;
        if (secondBound(order[r], threshold_, &c))
          evaluate(c);
      }
      return;
    }
    auto byBound = [](const Candidate& a, const Candidate& b) { return a.bound < b.bound; };
    constexpr std::size_t kSeedCandidates = 3;
    const std::size_t seeds = std::min(kSeedCandidates, banks_);
    std::vector<Candidate> candidates(seeds);
    pool_.run(seeds, [&](std::size_t r) { secondBound(order[r], kInf, &candidates[r]); });
    std::sort(candidates.begin(), candidates.end(), byBound);
    evaluateInFull(candidates.front());
    candidates.erase(candidates.begin());
    std::size_t rest = seeds;
    while (rest < banks_ && first_bound_[order[rest]] <= best_.cd_l2)
      ++rest;
    std::vector<Candidate> more(rest - seeds);
    std::vector<char> kept(more.size(), 0);
    const double limit = best_.cd_l2;
    pool_.run(more.size(),
              [&](std::size_t r) { kept[r] = secondBound(order[seeds + r], limit, &more[r]); });
    for (std::size_t r = 0; r < more.size(); ++r) {
      if (kept[r])
        candidates.push_back(std::move(more[r]));
    }
    std::sort(candidates.begin(), candidates.end(), byBound);
    pool_.run(candidates.size(), [&](std::size_t r) {
      if (candidates[r].bound <= best_value_.load() * (1 + 1e-12))
        evaluate(candidates[r]);
    });
  }

  const ReferenceBank& bank_;
  const Index& index_;
  const Grid& grid_;
  WorkerPool& pool_;
  const int threads_;
  const PointCloud completion_;
  const KdTree<double> tree_;
  const std::size_t n_, banks_;
  const double inv_n_;
  const bool gate_;  ///< a finite threshold: the first cloud proven within it ends the search
  const double threshold_;
  std::unique_lock<std::mutex> scratch_lock_;
  SearchScratch own_scratch_;
  SearchScratch& scratch_;
  std::vector<double> to_bank_, first_bound_;
  std::mutex best_mutex_;
  Match best_;  ///< gate mode: starts at the threshold with no cloud (index = size())
  std::atomic<double> best_value_;
  std::atomic<bool> found_{false};  ///< gate mode: some cloud is proven within the threshold
  std::atomic<std::size_t> field_queries_{0}, exact_queries_{0}, exact_started_{0},
      exact_completed_{0}, second_bounds_{0}, certified_{0}, bank_points_{0};
};

ReferenceBank::Match ReferenceBank::search(const PointCloud& input, BankSearch search,
                                           SearchStats* stats, double threshold) const {
  requireFiniteNonEmpty(view(input), "completion");
  SearchStats local;
  SearchStats& s = stats ? *stats : local;
  s = SearchStats{};
  if (search != BankSearch::pruned)
    return exhaustive(input, search, s, threshold);
  return PrunedSearch(*this, input, threshold).run(s);
}

}  // namespace lidar_completion
