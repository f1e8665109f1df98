#include "lidar_completion/core/metrics.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "lidar_completion/core/io.h"

namespace lidar_completion {

ChamferMetrics chamferMetrics(const PointCloud& pred, const PointCloud& gt, double tau,
                              const NearestNeighborConfig& config) {
  requireFiniteNonEmpty(view(pred), "prediction");
  requireFiniteNonEmpty(view(gt), "ground truth");
  if (!(tau > 0.0))
    throw InvalidInput("F-score threshold tau must be > 0");
  const auto nn = bidirectionalNearestNeighbors(pred, gt, config);
  double l1_x = 0, l2_x = 0, l1_y = 0, l2_y = 0;
  std::size_t hits_x = 0, hits_y = 0;
  for (double d2 : nn.x_to_y_squared) {
    l1_x += std::sqrt(d2);
    l2_x += d2;
    hits_x += std::sqrt(d2) < tau;
  }
  for (double d2 : nn.y_to_x_squared) {
    l1_y += std::sqrt(d2);
    l2_y += d2;
    hits_y += std::sqrt(d2) < tau;
  }
  const double nx = static_cast<double>(pred.size()), ny = static_cast<double>(gt.size());
  ChamferMetrics m;
  m.cd_l1 = 0.5 * (l1_x / nx + l1_y / ny);
  m.cd_l2 = l2_x / nx + l2_y / ny;
  m.precision = static_cast<double>(hits_x) / nx;
  m.recall = static_cast<double>(hits_y) / ny;
  m.f_score =
      m.precision + m.recall > 0 ? 2.0 * m.precision * m.recall / (m.precision + m.recall) : 0.0;
  return m;
}

double fidelity(const PointCloud& input, const PointCloud& output,
                const NearestNeighborConfig& config) {
  requireFiniteNonEmpty(view(input), "input");
  requireFiniteNonEmpty(view(output), "output");
  std::vector<std::int64_t> index(input.size());
  std::vector<double> squared(input.size());
  nearestNeighbors(view(input), view(output), index.data(), squared.data(), config);
  double sum = 0;
  for (double d2 : squared)
    sum += d2;
  return sum / static_cast<double>(input.size());
}

ReferenceBank::ReferenceBank(std::vector<PointCloud> clouds, std::vector<std::string> names)
    : clouds_(std::move(clouds)), names_(std::move(names)) {
  if (clouds_.empty())
    throw InvalidInput("reference bank: no clouds");
  if (names_.empty()) {
    for (std::size_t i = 0; i < clouds_.size(); ++i)
      names_.push_back(std::to_string(i));
  }
  if (names_.size() != clouds_.size())
    throw InvalidInput("reference bank: one name per cloud");
  trees_.reserve(clouds_.size());
  for (std::size_t i = 0; i < clouds_.size(); ++i) {
    requireFiniteNonEmpty(view(clouds_[i]), "reference bank cloud '" + names_[i] + "'");
    trees_.emplace_back(view(clouds_[i]));
  }
}

ReferenceBank ReferenceBank::loadDirectory(const std::string& directory) {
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
  return ReferenceBank(std::move(clouds), std::move(names));
}

ReferenceBank::Match ReferenceBank::closest(const PointCloud& completion) const {
  requireFiniteNonEmpty(view(completion), "completion");
  const KdTree<double> completion_tree(view(completion));
  const double n = static_cast<double>(completion.size());
  Match best{std::numeric_limits<double>::infinity(), 0};
  for (std::size_t i = 0; i < clouds_.size(); ++i) {
    const PointCloud& reference = clouds_[i];
    const double m = static_cast<double>(reference.size());
    // CD-L2 = sum_x d^2 / n + sum_y d^2 / m: both sums only grow, so stop once over the best.
    double value = 0;
    std::int64_t index;
    double d2;
    for (std::size_t j = 0; j < completion.size() && value < best.cd_l2; ++j) {
      trees_[i].nearest(completion[j].data(), &index, &d2);
      value += d2 / n;
    }
    for (std::size_t k = 0; k < reference.size() && value < best.cd_l2; ++k) {
      completion_tree.nearest(reference[k].data(), &index, &d2);
      value += d2 / m;
    }
    if (value < best.cd_l2)
      best = {value, i};
  }
  return best;
}

double minimumMatchingDistance(const std::vector<PointCloud>& completions,
                               const ReferenceBank& bank) {
  if (completions.empty())
    throw InvalidInput("MMD: no completions");
  double sum = 0;
  for (const auto& completion : completions)
    sum += bank.closest(completion).cd_l2;
  return sum / static_cast<double>(completions.size());
}

}  // namespace lidar_completion
