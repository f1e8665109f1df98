// Metrics (CD-L1, CD-L2, F1, Fidelity, the low band's coverage) on hand-made cases and against
// brute force.
#include <gtest/gtest.h>

#include <cmath>

#include "lidar_completion/core/metrics.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

using test::randomCloud;
using test::testSeed;

TEST(Metrics, HandComputedChamferAndFScore) {
  const PointCloud pred{{0, 0, 0}}, gt{{1, 0, 0}, {0, 2, 0}};
  const ChamferMetrics m = chamferMetrics(pred, gt, 1.5);
  EXPECT_DOUBLE_EQ(m.cd_l1, 0.5 * (1.0 + 1.5));
  EXPECT_DOUBLE_EQ(m.cd_l1_to_truth, 1.0);   // the one output point to its nearest truth point
  EXPECT_DOUBLE_EQ(m.cd_l1_to_output, 1.5);  // (1 + 2) / 2 over the truth points
  EXPECT_DOUBLE_EQ(m.cd_l2, 1.0 + 2.5);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_DOUBLE_EQ(m.recall, 0.5);
  EXPECT_NEAR(m.f_score, 2.0 / 3.0, 1e-15);
  const ChamferMetrics none = chamferMetrics(pred, gt, 0.5);
  EXPECT_EQ(none.f_score, 0.0);
}

TEST(Metrics, IdenticalCloudsAreZeroAndPerfect) {
  std::mt19937 rng(testSeed(3));
  const PointCloud c = randomCloud(rng, 500);
  const ChamferMetrics m = chamferMetrics(c, c);
  EXPECT_EQ(m.cd_l1, 0.0);
  EXPECT_EQ(m.cd_l2, 0.0);
  EXPECT_EQ(m.f_score, 1.0);
  EXPECT_EQ(fidelity(c, c), 0.0);
}

TEST(Metrics, FidelityIsOneSidedMeanSquaredDistance) {
  const PointCloud input{{0, 0, 0}, {3, 0, 0}}, output{{1, 0, 0}};
  EXPECT_DOUBLE_EQ(fidelity(input, output), (1.0 + 4.0) / 2.0);
  // Extra output points far from the input do not change Fidelity.
  const PointCloud more{{1, 0, 0}, {100, 100, 100}};
  EXPECT_DOUBLE_EQ(fidelity(input, more), 2.5);
}

TEST(Metrics, BadInputIsAClearError) {
  const PointCloud ok{{0, 0, 0}}, empty, nan{{0, std::nan(""), 0}};
  EXPECT_THROW(chamferMetrics(ok, empty), InvalidInput);
  EXPECT_THROW(chamferMetrics(nan, ok), InvalidInput);
  EXPECT_THROW(fidelity(ok, nan), InvalidInput);
  EXPECT_THROW(chamferMetrics(ok, ok, 0.0), InvalidInput);
}

TEST(Metrics, IndexedCloudsGiveTheSameFidelityAndCdL1) {
  // The node indexes each completion once (IndexedCloud) for Fidelity, the MMD gate and
  // Consistency: the same values as the pairwise functions, to the last bit, for clouds above
  // and below the brute-force size.
  std::mt19937 rng(testSeed(17));
  for (const std::size_t n : {2048u, 20u}) {
    const PointCloud x = randomCloud(rng, n), y = randomCloud(rng, 2048),
                     input = randomCloud(rng, 300);
    const IndexedCloud ix(x), iy(y);
    EXPECT_EQ(chamferL1(ix, iy), chamferMetrics(x, y).cd_l1) << n;
    EXPECT_EQ(chamferL1(iy, ix), chamferMetrics(y, x).cd_l1) << n;
    EXPECT_EQ(fidelity(input, ix), fidelity(input, x)) << n;
  }
  const PointCloud ok{{0, 0, 0}}, nan{{0, std::nan(""), 0}};
  EXPECT_THROW(IndexedCloud(PointCloud{}), InvalidInput);
  EXPECT_THROW(fidelity(nan, IndexedCloud(ok)), InvalidInput);
  EXPECT_THROW(chamferL1(IndexedCloud(ok), IndexedCloud(nan)), InvalidInput);
}

TEST(Metrics, TheLowBandIsTheTruthsLowestPointsAndItsCoverageCountsThem) {
  // A car side in the canonical frame (y up): wheels at y in [0, 0.1], the body above.
  const PointCloud gt{{-0.3, 0.02, 0}, {0.3, 0.05, 0}, {0.3, 0.1, 0}, {0, 0.2, 0}, {0, 0.3, 0}};
  EXPECT_DOUBLE_EQ(lowBandTop(gt, 0.1), 0.12);  // lowest y 0.02
  const PointCloud low = pointsBelow(gt, lowBandTop(gt, 0.1));
  ASSERT_EQ(low.size(), 3u);
  // A body without wheels covers none of the band; one wheel covers two of its three points.
  EXPECT_EQ(coverage(PointCloud{{0, 0.2, 0}, {0, 0.3, 0}}, low, 0.01), 0.0);
  EXPECT_DOUBLE_EQ(coverage(PointCloud{{0.3, 0.051, 0}, {0.3, 0.099, 0}}, low, 0.01), 2.0 / 3.0);
  EXPECT_EQ(coveredPoints(PointCloud{{0.3, 0.051, 0}}, low, 0.01),
            (std::vector<bool>{false, true, false}));
  EXPECT_EQ(coverage(PointCloud{{0, 0, 0}}, PointCloud{}, 0.01), 0.0);
  // What a completion keeps of what the input shows: of the two points shown, one is kept.
  const std::vector<bool> shown{true, true, false}, drawn{true, false, true};
  EXPECT_DOUBLE_EQ(keptShare(shown, drawn), 0.5);
  EXPECT_TRUE(std::isnan(keptShare({false, false}, {true, true})));  // nothing shown
  EXPECT_THROW(keptShare(shown, {true}), InvalidInput);
  EXPECT_THROW(lowBandTop(PointCloud{}), InvalidInput);
  EXPECT_THROW(lowBandTop(gt, 0.0), InvalidInput);
  EXPECT_THROW(coverage(PointCloud{}, low), InvalidInput);
  EXPECT_THROW(coverage(gt, low, -1.0), InvalidInput);
}

TEST(Metrics, TheBandsPrecisionCountsOnlyTheOutputsPointsInTheBand) {
  const PointCloud gt{{-0.3, 0.02, 0}, {0.3, 0.05, 0}, {0.3, 0.1, 0}, {0, 0.2, 0}, {0, 0.3, 0}};
  // In the band (y <= 0.12): one point on a wheel, one body side drawn where the wheel is not.
  // The point above the band is on the truth but not counted.
  const PointCloud out{{0.3, 0.051, 0}, {0, 0.05, 0}, {0, 0.3, 0}};
  EXPECT_DOUBLE_EQ(lowBandPrecision(out, gt, 0.01), 0.5);
  EXPECT_TRUE(std::isnan(lowBandPrecision(PointCloud{{0, 0.3, 0}}, gt)));  // none in the band
  EXPECT_THROW(lowBandPrecision(out, PointCloud{}), InvalidInput);
}

}  // namespace
}  // namespace lidar_completion
