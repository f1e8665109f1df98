#include "lidar_completion/core/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  m.cd_l1_to_truth = l1_x / nx;
  m.cd_l1_to_output = l1_y / ny;
  m.cd_l1 = 0.5 * (m.cd_l1_to_truth + m.cd_l1_to_output);
  m.cd_l2 = l2_x / nx + l2_y / ny;
  m.precision = static_cast<double>(hits_x) / nx;
  m.recall = static_cast<double>(hits_y) / ny;
  m.f_score =
      m.precision + m.recall > 0 ? 2.0 * m.precision * m.recall / (m.precision + m.recall) : 0.0;
  return m;
}

double lowBandTop(const PointCloud& gt, double band) {
  requireFiniteNonEmpty(view(gt), "ground truth");
  if (!(band > 0.0))
    throw InvalidInput("low band height must be > 0");
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& p : gt)
    lowest = std::min(lowest, p.y());
  return lowest + band;
}

PointCloud pointsBelow(const PointCloud& cloud, double top) {
  PointCloud below;
  for (const auto& p : cloud)
    if (p.y() <= top)
      below.push_back(p);
  return below;
}

std::vector<bool> coveredPoints(const PointCloud& cloud, const PointCloud& gt, double tau,
                                const NearestNeighborConfig& config) {
  requireFiniteNonEmpty(view(cloud), "covering cloud");
  if (!(tau > 0.0))
    throw InvalidInput("coverage threshold tau must be > 0");
  std::vector<bool> covered(gt.size());
  if (gt.empty())
    return covered;
  std::vector<std::int64_t> index(gt.size());
  std::vector<double> squared(gt.size());
  nearestNeighbors(view(gt), view(cloud), index.data(), squared.data(), config);
  for (std::size_t k = 0; k < gt.size(); ++k)
    covered[k] = squared[k] < tau * tau;
  return covered;
}

double coverage(const PointCloud& cloud, const PointCloud& gt, double tau,
                const NearestNeighborConfig& config) {
  return trueShare(coveredPoints(cloud, gt, tau, config));
}

double lowBandPrecision(const PointCloud& output, const PointCloud& gt, double tau,
                        const NearestNeighborConfig& config) {
  const PointCloud band = pointsBelow(output, lowBandTop(gt));
  return band.empty() ? std::numeric_limits<double>::quiet_NaN() : coverage(gt, band, tau, config);
}

double trueShare(const std::vector<bool>& mask) {
  if (mask.empty())
    return 0.0;
  return static_cast<double>(std::count(mask.begin(), mask.end(), true)) /
         static_cast<double>(mask.size());
}

double keptShare(const std::vector<bool>& shown, const std::vector<bool>& kept) {
  if (shown.size() != kept.size())
    throw InvalidInput("keptShare: masks of different sizes");
  std::size_t seen = 0, both = 0;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    seen += shown[k];
    both += shown[k] && kept[k];
  }
  return seen ? static_cast<double>(both) / static_cast<double>(seen) : std::nan("");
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

namespace {

/// Mean over `from`'s points of the squared distance to the nearest point of `to` (`squared`),
/// or of the distance, summed in `from`'s order as the pairwise metrics sum.
double meanNearest(const PointCloud& from, const IndexedCloud& to, bool squared) {
  std::int64_t index;
  double d2, sum = 0;
  for (const auto& p : from) {
    to.tree.nearest(p.data(), &index, &d2);
    sum += squared ? d2 : std::sqrt(d2);
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace

double fidelity(const PointCloud& input, const IndexedCloud& output) {
  requireFiniteNonEmpty(view(input), "input");
  requireFiniteNonEmpty(view(output.points), "output");
  return meanNearest(input, output, /*squared=*/true);
}

double chamferL1(const IndexedCloud& x, const IndexedCloud& y) {
  requireFiniteNonEmpty(view(x.points), "prediction");
  requireFiniteNonEmpty(view(y.points), "ground truth");
  return 0.5 * (meanNearest(x.points, y, false) + meanNearest(y.points, x, false));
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
