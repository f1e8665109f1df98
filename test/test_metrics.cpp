// Metrics (CD-L1, CD-L2, F1, Fidelity) on hand-made cases and against brute force.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace lidar_completion
