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
  index_ = index.release();
}

ReferenceBank::~ReferenceBank() {
  delete index_;
}

ReferenceBank::ReferenceBank(ReferenceBank&& other) noexcept
    : clouds_(std::move(other.clouds_)),
      names_(std::move(other.names_)),
      trees_(std::move(other.trees_)),
      index_(other.index_) {
  other.index_ = nullptr;
}

ReferenceBank& ReferenceBank::operator=(ReferenceBank&& other) noexcept {
  if (this != &other) {
    delete index_;
    clouds_ = std::move(other.clouds_);
    names_ = std::move(other.names_);
    trees_ = std::move(other.trees_);
    index_ = other.index_;
    other.index_ = nullptr;
  }
  return *this;
}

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

bool ReferenceBank::within(const PointCloud& completion, double threshold, Match* match,
                           SearchStats* stats, bool quick_bound) const {
  if (!(threshold >= 0) || !std::isfinite(threshold))
    throw InvalidInput("ReferenceBank::within: the threshold must be finite and >= 0");
  requireFiniteNonEmpty(view(completion), "completion");
  SearchStats quick;
  Match found = quick_bound ? quickUpperBound(completion, threshold, &quick)
                            : Match{threshold, clouds_.size()};
  if (found.index >= clouds_.size()) {  // not proven by the quick bound: the full search
    found = search(completion, BankSearch::kPruned, stats, threshold);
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

ReferenceBank::Match ReferenceBank::quickUpperBound(const PointCloud& completion, double threshold,
                                                    SearchStats* stats) const {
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
  const KdTree<double> tree(view(completion));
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

ReferenceBank::Match ReferenceBank::search(const PointCloud& input, BankSearch search,
                                           SearchStats* stats, double threshold) const {
  requireFiniteNonEmpty(view(input), "completion");
  SearchStats local;
  SearchStats& s = stats ? *stats : local;
  s = SearchStats{};
  // The pruned search reads the completion in grid order (for memory locality, as the bank).
  PointCloud sorted;
  if (search == BankSearch::kPruned) {
    sorted = input;
    sortByNode(index_->field_grid, &sorted);
  }
  const PointCloud& completion = search == BankSearch::kPruned ? sorted : input;
  const KdTree<double> completion_tree(view(completion));
  const std::size_t n = completion.size();
  const double inv_n = 1.0 / static_cast<double>(n);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Gate mode (a finite threshold): the first bank cloud proven within it ends the search;
  // `best` starts at the threshold with no cloud (index = size()).
  const bool gate = threshold < kInf;
  Match best = gate ? Match{threshold, clouds_.size()} : Match{kInf, 0};
  std::int64_t nearest;
  double d2;

  if (search != BankSearch::kPruned) {
    for (std::size_t i = 0; i < clouds_.size(); ++i) {
      const PointCloud& reference = clouds_[i];
      const double inv_m = 1.0 / static_cast<double>(reference.size());
      const double stop = search == BankSearch::kEarlyExit ? best.cd_l2 : kInf;
      // CD-L2 = sum_x d^2 / n + sum_y d^2 / m: both sums only grow.
      double value = 0;
      ++s.exact_started;
      for (std::size_t j = 0; j < n && value < stop; ++j, ++s.exact_queries) {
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

  const Index& index = *index_;
  const Grid& grid = index.field_grid;
  const std::size_t banks = clouds_.size();
  const int threads = index.pool->threads();
  WorkerPool& pool = *index.pool;
  std::atomic<std::size_t> field_queries{0}, exact_queries{0}, exact_started{0}, exact_completed{0},
      second_bounds{0}, certified{0}, bank_points{0};

  // The completion's exact distance field on the coarse grid, at every node that holds bank
  // points: far from the completion, where the splatted field below does not reach.
  // Buffers of the size of the grids, kept between searches: allocating them anew costs page
  // faults. A second search running at the same time gets its own.
  std::unique_lock<std::mutex> scratch_lock(index.scratch_mutex, std::try_to_lock);
  SearchScratch own;
  SearchScratch& scratch = scratch_lock.owns_lock() ? index.scratch : own;
  scratch.prepare(index.coarse_grid.nodes(), index.fine_slots, n, banks);
  std::vector<float>& coarse_field = scratch.coarse_field;
  const auto& used = index.coarse_nodes_used;
  pool.run(static_cast<std::size_t>(threads), [&](std::size_t t) {
    std::int64_t nearest_local;
    double d2_local;
    for (std::size_t u = t; u < used.size(); u += static_cast<std::size_t>(threads)) {
      const Eigen::Vector3d p = index.coarse_grid.position(used[u]);
      completion_tree.nearest(p.data(), &nearest_local, &d2_local);
      coarse_field[used[u]] = floatDown(std::sqrt(d2_local));
    }
  });
  field_queries += used.size();

  // Stage 1, for every bank cloud: completion -> bank from the 8 corners of each completion
  // point's cell (rows of the node-major fields are contiguous across the bank), the better of
  //  - Lipschitz: d_B(q) >= d_B(c) - |q - c| for every corner c;
  //  - concavity: d_B(x)^2 - |x|^2 = min_b (|b|^2 - 2 x.b) is concave, so with q's trilinear
  //    weights w_c (convex, sum_c w_c c = q): d_B(q)^2 >= sum_c w_c d_B(c)^2 - sum_c w_c |c - q|^2,
  //    tighter than Lipschitz a cell or more away from the cloud;
  // plus bank -> completion on the coarse grid by clusters (for the points of one coarse node,
  // the mean of max(0, d_Q(node) - delta)^2 is at least its value at their mean delta: Jensen,
  // the function is convex in delta).
  std::vector<std::uint32_t>& corner = scratch.corner;
  std::vector<double>& corner_distance = scratch.corner_distance;
  const float* to_bank_terms = scratch.to_bank_terms.data();
  std::vector<double> to_bank(banks, 0.0), first_bound(banks, 0.0);
  {
    // Completion points in one chunk per thread, each with its own sums.
    const auto chunks = static_cast<std::size_t>(threads);
    std::vector<std::vector<double>> partial(chunks, std::vector<double>(banks, 0.0));
    pool.run(chunks, [&](std::size_t chunk) {
      std::vector<float> lipschitz(banks), weighted(banks);
      std::vector<double>& sum = partial[chunk];
      const double cell_sq = grid.cell * grid.cell;
      for (std::size_t j = n * chunk / chunks; j < n * (chunk + 1) / chunks; ++j) {
        std::array<double, 8> weight{};
        const bool inside =
            grid.cellCorners(completion[j], &corner[8 * j], &corner_distance[8 * j], weight.data());
        // spread = sum_c w_c |c - q|^2, rounded up, with an absolute margin for the rounding of
        // the weights themselves; outside the grid the weights are not convex: no such bound.
        double spread = 0;
        std::array<float, 8> weight_f{};
        for (std::size_t c = 0; c < 8; ++c) {
          spread += weight[c] * corner_distance[8 * j + c] * corner_distance[8 * j + c];
          weight_f[c] = static_cast<float>(weight[c]);
        }
        const float spread_up =
            inside ? floatUp(spread + 1e-9 * cell_sq) : std::numeric_limits<float>::infinity();
        std::fill(lipschitz.begin(), lipschitz.end(), 0.0f);
        std::fill(weighted.begin(), weighted.end(), 0.0f);
        for (std::size_t c = 8 * j; c < 8 * j + 8; ++c) {
          const float* row = &index.distance_field[static_cast<std::size_t>(corner[c]) * banks];
          const float offset = floatUp(corner_distance[c]);
          const float w = weight_f[c - 8 * j];
          for (std::size_t i = 0; i < banks; ++i) {
            lipschitz[i] = std::max(lipschitz[i], (row[i] - offset) * kFloatShrink);
            weighted[i] += w * row[i] * row[i];
          }
        }
        float* terms = &scratch.to_bank_terms[j * banks];
        for (std::size_t i = 0; i < banks; ++i) {
          // In float for speed: fields are rounded down, offsets and spread up, and the shrink
          // factors cover the rounding of the float arithmetic (weighted sums of 8 products:
          // under 2^-20 relative), so both stay lower bounds.
          const float concave = (weighted[i] * kFloatSumShrink - spread_up) * kFloatShrink;
          const float term =
              std::max(lipschitz[i] * lipschitz[i] * kFloatShrink, std::max(concave, 0.0f));
          terms[i] = term;
          sum[i] += static_cast<double>(term);
        }
      }
    });
    for (const auto& sum : partial) {
      for (std::size_t i = 0; i < banks; ++i)
        to_bank[i] += sum[i];
    }
  }
  pool.run(banks, [&](std::size_t i) {
    double clustered = 0;
    for (const auto& cluster : index.clusters[i]) {
      clustered += static_cast<double>(cluster.count) *
                   squaredPositive(static_cast<double>(coarse_field[cluster.node]) -
                                   static_cast<double>(cluster.mean_offset));
    }
    to_bank[i] *= inv_n;
    first_bound[i] = to_bank[i] + clustered / static_cast<double>(clouds_[i].size());
  });

  // Stage 2, bank -> completion: the completion splatted on the bank grid. Every completion
  // point writes its squared distance into the nodes within splat_cells of its own node, and
  // each node keeps its kSplatList nearest completion points. A completion point missing from a
  // node's list is at least as far from the node as the last entry (or splat_radius when the
  // list is not full).
  const float cap_sq = floatDown(index.splat_radius * index.splat_radius);
  SplatNode empty_node;
  empty_node.squared.fill(cap_sq);
  empty_node.point.fill(kNone);
  SplatNode* splat = scratch.splat.data();
  const std::int32_t* slot_of = index.fine_slot.data();
  const long reach = index.splat_cells;
  // Threads own disjoint x-slabs of the grid (and fill their slots first), so they never write
  // the same node.
  const long slab = (grid.dims[0] + threads - 1) / threads;
  const std::size_t plane =
      static_cast<std::size_t>(grid.dims[1]) * static_cast<std::size_t>(grid.dims[2]);
  pool.run(static_cast<std::size_t>(threads), [&](std::size_t t) {
    const long slab_begin = static_cast<long>(t) * slab;
    const long slab_end = std::min(static_cast<long>(grid.dims[0]), slab_begin + slab) - 1;
    if (slab_end < slab_begin)
      return;
    for (std::size_t node = static_cast<std::size_t>(slab_begin) * plane;
         node < static_cast<std::size_t>(slab_end + 1) * plane; ++node) {
      if (slot_of[node] >= 0)
        splat[static_cast<std::size_t>(slot_of[node])] = empty_node;
    }
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d& q = completion[j];
      std::array<long, 3> lo_i{}, hi_i{};
      for (int a = 0; a < 3; ++a) {
        const long c = std::lround((q[a] - grid.origin[a]) / grid.cell);
        lo_i[a] = std::max(0L, c - reach);
        hi_i[a] = std::min(static_cast<long>(grid.dims[a]) - 1, c + reach);
      }
      lo_i[0] = std::max(lo_i[0], slab_begin);
      hi_i[0] = std::min(hi_i[0], slab_end);
      for (long ix = lo_i[0]; ix <= hi_i[0]; ++ix) {
        const double dx = grid.origin[0] + grid.cell * static_cast<double>(ix) - q[0];
        for (long iy = lo_i[1]; iy <= hi_i[1]; ++iy) {
          const double dy = grid.origin[1] + grid.cell * static_cast<double>(iy) - q[1];
          const double dxy = dx * dx + dy * dy;
          if (!(dxy < static_cast<double>(cap_sq)))
            continue;  // the whole row is beyond the cap: nothing would change
          // Only the nodes of the row inside the cap's sphere can change (a third of the cube's
          // nodes are outside it); one node of margin on each side for rounding.
          const double half_chord = std::sqrt(static_cast<double>(cap_sq) - dxy) / grid.cell;
          const double z_center = (q[2] - grid.origin[2]) / grid.cell;
          const long z_begin =
              std::max(lo_i[2], static_cast<long>(std::floor(z_center - half_chord)));
          const long z_end = std::min(hi_i[2], static_cast<long>(std::ceil(z_center + half_chord)));
          const std::int32_t* row_slots =
              slot_of + grid.node(static_cast<std::size_t>(ix), static_cast<std::size_t>(iy), 0);
          for (long iz = z_begin; iz <= z_end; ++iz) {
            if (row_slots[iz] < 0)
              continue;  // no bank point reads this node
            const double dz = grid.origin[2] + grid.cell * static_cast<double>(iz) - q[2];
            const float v = floatDown(dxy + dz * dz);
            SplatNode& node = splat[static_cast<std::size_t>(row_slots[iz])];
            if (!(v < node.squared[kSplatList - 1]))
              continue;
            std::size_t r = kSplatList - 1;
            for (; r > 0 && v < node.squared[r - 1]; --r) {
              node.squared[r] = node.squared[r - 1];
              node.point[r] = node.point[r - 1];
            }
            node.squared[r] = v;
            node.point[r] = static_cast<std::uint32_t>(j);
          }
        }
      }
    }
  });

  // For a bank point b at node v (|b - v| = delta), every completion point off v's list is at
  // least last(v) - delta from b: when the nearest listed point is closer than that, it is b's
  // exact nearest neighbour and needs no search. The others keep a lower and an upper bound and
  // are searched only if the candidate is evaluated.
  struct Open {
    std::uint32_t point;
    double lower;  ///< squared-distance bounds
    double slack;  ///< upper - lower
  };
  struct BankSide {
    double certified = 0;  ///< sum of exact squared distances
    double bound = 0;      ///< sum of the open points' lower bounds
    std::vector<Open> open;
  };
  // `limit`: the candidate is ruled out (nullopt) as soon as to_bank plus the partial sum passes
  // it (every term is >= 0), checked every 256 points.
  auto bankSide = [&](std::size_t i, double limit) -> std::optional<BankSide> {
    BankSide side;
    const PointCloud& cloud = clouds_[i];
    const auto& fine_node = index.fine_node[i];
    const auto& fine_offset = index.fine_offset[i];
    const double inv_m = 1.0 / static_cast<double>(cloud.size());
    for (std::size_t k = 0; k < cloud.size(); ++k) {
      if ((k & 255) == 255 && to_bank[i] + (side.certified + side.bound) * inv_m > limit) {
        bank_points += k;
        return std::nullopt;
      }
      const SplatNode& node = splat[fine_node[k]];  // fine_node holds slots
      const double delta = static_cast<double>(fine_offset[k]);
      double listed_sq = kInf;
      for (std::size_t r = 0; r < kSplatList && node.point[r] != kNone; ++r)
        listed_sq = std::min(listed_sq, (cloud[k] - completion[node.point[r]]).squaredNorm());
      const double off_list = std::sqrt(static_cast<double>(node.squared[kSplatList - 1])) - delta;
      if (off_list > 0 && listed_sq <= off_list * off_list) {
        side.certified += listed_sq;
        continue;
      }
      const double listed = std::sqrt(listed_sq);
      const double coarse = static_cast<double>(coarse_field[index.coarse_node[i][k]]);
      const double coarse_offset = static_cast<double>(index.coarse_offset[i][k]);
      const double lower =
          squaredPositive(std::max(std::min(listed, off_list), coarse - coarse_offset));
      const double upper = std::min(listed, coarse + coarse_offset);
      side.bound += lower;
      side.open.push_back({static_cast<std::uint32_t>(k), lower, upper * upper - lower});
    }
    certified += cloud.size() - side.open.size();
    bank_points += cloud.size();
    return side;
  };

  struct Candidate {
    double bound = 0;
    std::size_t index = 0;
    BankSide side;
  };
  // The best so far, shared by the evaluating threads: a candidate is dropped only when its
  // bound exceeds a value that some bank cloud reaches, so the answer stays exact.
  std::mutex best_mutex;
  std::atomic<double> best_value{best.cd_l2};
  std::atomic<bool> found{false};  // gate mode: some cloud is proven within the threshold
  auto offer = [&](double value, std::size_t i) {
    std::lock_guard<std::mutex> lock(best_mutex);
    if (gate) {
      if (!found.load())
        best = {value, i};
      found.store(true);
      return;
    }
    if (value < best.cd_l2 || (value == best.cd_l2 && i < best.index)) {
      best = {value, i};
      best_value.store(value);
    }
  };
  // The exact CD-L2 of a candidate, abandoned once its bound, with the bound terms replaced one
  // by one by exact ones, exceeds the best so far (the relative slack keeps exact ties). Terms
  // go loosest first (upper minus lower bound, times the direction's 1/size), both directions
  // mixed, so that a loser is dropped after as few searches as possible.
  auto evaluate = [&](const Candidate& c) {
    const std::size_t i = c.index;
    const PointCloud& reference = clouds_[i];
    const double inv_m = 1.0 / static_cast<double>(reference.size());
    struct Term {
      double weighted_slack;
      double lower;  ///< lower bound of the squared distance
      std::uint32_t point;
      bool from_completion;
    };
    std::vector<Term> terms;
    terms.reserve(c.side.open.size() + n);
    for (const Open& o : c.side.open)
      terms.push_back({o.slack * inv_m, o.lower, o.point, false});
    for (std::size_t j = 0; j < n; ++j) {
      double upper = kInf;
      for (std::size_t k = 8 * j; k < 8 * j + 8; ++k)
        upper =
            std::min(upper, static_cast<double>(index.field(corner[k], i)) + corner_distance[k]);
      // The very value stage 1 summed into the candidate's bound, so that replacing it by the
      // exact value keeps the running sum a bound.
      const auto lower = static_cast<double>(to_bank_terms[j * banks + i]);
      terms.push_back(
          {(upper * upper - lower) * inv_n, lower, static_cast<std::uint32_t>(j), true});
    }
    // Loosest first, by octave of weighted slack (a counting sort, not a heap: a loser is
    // usually dropped after a small share of its terms, and within an octave the grid order of
    // the points keeps the trees' leaves in cache).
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
    double tightened = c.bound, exact = c.side.certified * inv_m;
    // Gate mode: an upper bound of the candidate's CD-L2, tightened like the lower one; the
    // factor covers the float rounding of the stored fields (relative 2^-23 on a square).
    double upper = c.bound;
    for (std::size_t t = 0; gate && t < terms.size(); ++t)
      upper += terms[t].weighted_slack;
    auto provenWithin = [&] { return gate && upper * (1 + 1e-6) <= threshold; };
    if (gate && (found.load() || provenWithin())) {
      if (!found.load())
        offer(upper * (1 + 1e-6), i);
      return;
    }
    std::int64_t nearest_local;
    double d2_local;
    std::size_t queries = 0;
    bool dropped = false;
    ++exact_started;
    for (std::size_t t = 0; t < order.size() && !dropped; ++t) {
      const Term& term = terms[order[t]];
      double weight;
      if (term.from_completion) {
        trees_[i].nearest(completion[term.point].data(), &nearest_local, &d2_local);
        weight = inv_n;
      } else {
        completion_tree.nearest(reference[term.point].data(), &nearest_local, &d2_local);
        weight = inv_m;
      }
      ++queries;
      exact += d2_local * weight;
      tightened += (d2_local - term.lower) * weight;
      dropped = tightened > best_value.load(std::memory_order_relaxed) * (1 + 1e-12);
      if (gate) {
        upper += (d2_local - term.lower) * weight - term.weighted_slack;
        if (found.load(std::memory_order_relaxed))
          break;  // another cloud answered: this one's value is not needed
        if (provenWithin()) {
          exact_queries += queries;
          offer(upper * (1 + 1e-6), i);
          return;
        }
      }
    }
    exact_queries += queries;
    if (gate && found.load())
      return;
    if (!dropped) {
      ++exact_completed;
      offer(exact, i);
    }
  };
  // The first candidate is summed in full, both directions in chunks shared by the threads.
  auto evaluateInFull = [&](const Candidate& c) {
    const std::size_t i = c.index;
    const PointCloud& reference = clouds_[i];
    const std::size_t open = c.side.open.size();
    constexpr std::size_t kChunks = 16;  // per direction
    std::array<double, 2 * kChunks> part{};
    pool.run(2 * kChunks, [&](std::size_t item) {
      std::int64_t nearest_local;
      double d2_local, sum = 0;
      const std::size_t chunk = item % kChunks;
      if (item < kChunks) {
        for (std::size_t o = open * chunk / kChunks; o < open * (chunk + 1) / kChunks; ++o) {
          completion_tree.nearest(reference[c.side.open[o].point].data(), &nearest_local,
                                  &d2_local);
          sum += d2_local;
        }
      } else {
        for (std::size_t j = n * chunk / kChunks; j < n * (chunk + 1) / kChunks; ++j) {
          trees_[i].nearest(completion[j].data(), &nearest_local, &d2_local);
          sum += d2_local;
        }
      }
      part[item] = sum;
    });
    double bank_side = c.side.certified, completion_side = 0;
    for (std::size_t chunk = 0; chunk < kChunks; ++chunk) {
      bank_side += part[chunk];
      completion_side += part[kChunks + chunk];
    }
    ++exact_started;
    ++exact_completed;
    exact_queries += open + n;
    offer(completion_side * inv_n + bank_side / static_cast<double>(reference.size()), i);
  };
  // Stage 2 of one candidate, or false once it is ruled out against `limit`.
  auto secondBound = [&](std::size_t i, double limit, Candidate* out) {
    ++second_bounds;
    if (first_bound[i] > limit)
      return false;
    std::optional<BankSide> side = bankSide(i, limit);
    if (!side)
      return false;
    const double bound =
        to_bank[i] + (side->certified + side->bound) / static_cast<double>(clouds_[i].size());
    if (bound > limit)
      return false;
    *out = {bound, i, std::move(*side)};
    return true;
  };
  auto byBound = [](const Candidate& a, const Candidate& b) { return a.bound < b.bound; };

  std::vector<std::size_t> order(banks);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return first_bound[a] < first_bound[b]; });
  // Before any exact value is known, the few best by stage 1 get stage 2, and the best of those
  // is summed in full: the first upper bound on the answer.
  // In gate mode the threshold is that bound already, and candidates are taken one at a time in
  // the order of their first bounds: the answer is usually the first one (a yes by its upper
  // bound, often without an exact query) or none (every first bound above the threshold).
  if (gate) {
    for (std::size_t r = 0; r < banks && !found.load(); ++r) {
      if (first_bound[order[r]] > threshold)
        break;  // sorted: every later candidate is ruled out as well
      Candidate c;
      if (secondBound(order[r], threshold, &c))
        evaluate(c);
    }
  }
  constexpr std::size_t kSeedCandidates = 3;
  const std::size_t seeds = gate ? 0 : std::min(kSeedCandidates, banks);
  std::vector<Candidate> candidates(seeds);
  if (!gate) {
    pool.run(seeds, [&](std::size_t r) { secondBound(order[r], kInf, &candidates[r]); });
    std::sort(candidates.begin(), candidates.end(), byBound);
    evaluateInFull(candidates.front());
    candidates.erase(candidates.begin());
  }
  // Stage 2 for the rest that stage 1 cannot rule out, then exact values in order of bound
  // (nothing is left in gate mode).
  std::size_t rest = seeds;
  while (!gate && rest < banks && first_bound[order[rest]] <= best.cd_l2)
    ++rest;
  std::vector<Candidate> more(rest - seeds);
  std::vector<char> kept(more.size(), 0);
  const double limit = best.cd_l2;
  pool.run(more.size(),
           [&](std::size_t r) { kept[r] = secondBound(order[seeds + r], limit, &more[r]); });
  for (std::size_t r = 0; r < more.size(); ++r) {
    if (kept[r])
      candidates.push_back(std::move(more[r]));
  }
  std::sort(candidates.begin(), candidates.end(), byBound);
  pool.run(candidates.size(), [&](std::size_t r) {
    if (candidates[r].bound <= best_value.load() * (1 + 1e-12))
      evaluate(candidates[r]);
  });
  s.field_queries = field_queries;
  s.exact_queries = exact_queries;
  s.exact_started = exact_started;
  s.exact_completed = exact_completed;
  s.second_bounds = second_bounds;
  s.certified = certified;
  s.bank_points = bank_points;
  return best;
}

}  // namespace lidar_completion
