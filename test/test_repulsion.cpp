// Training's added terms: the repulsion term (losses/repulsion.h: a hand-computed value, its
// gradient against finite differences and its direction, spaced points untouched, bad input) and
// the low band's terms (losses/low_band.h: hand-computed values, only band points pulled, the
// miss term's hits left alone, bad input).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <limits>

#include "lidar_completion/core/point_cloud.h"
#include "lidar_completion/losses/low_band.h"
#include "lidar_completion/losses/repulsion.h"

namespace lidar_completion {
namespace {

torch::Tensor twoElements() {
  // Element 0: one pair 0.01 apart and a far point; element 1: every point 0.5 apart.
  return torch::tensor({0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 1.0, 0.0, 0.0,  //
                        0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.5, 0.0},
                       torch::kDouble)
      .reshape({2, 3, 3});
}

TEST(Repulsion, HandComputedValueAndAGradientThatPushesApart) {
  torch::Tensor pred = twoElements().requires_grad_(true);
  const torch::Tensor loss = repulsionLoss(pred, 0.03);
  // One close pair, each point the other's neighbour: 2 x (0.03 - 0.01)^2, per output point of
  // the batch (2 x 3).
  EXPECT_NEAR(loss.item<double>(), 2 * 0.02 * 0.02 / 6.0, 1e-15);
  loss.backward();
  const torch::Tensor g = pred.grad();
  EXPECT_GT(g[0][0][0].item<double>(), 0) << "descent moves the first point away (-x)";
  EXPECT_LT(g[0][1][0].item<double>(), 0) << "and the second away (+x)";
  EXPECT_EQ(g[0][2].abs().sum().item<double>(), 0.0) << "the far point is untouched";
  EXPECT_EQ(g[1].abs().sum().item<double>(), 0.0) << "spaced points are untouched";
  // Central finite differences on every coordinate.
  const double h = 1e-7;
  const torch::Tensor base = twoElements();
  for (std::int64_t e = 0; e < base.numel(); ++e) {
    torch::Tensor plus = base.clone(), minus = base.clone();
    plus.view({-1})[e] += h;
    minus.view({-1})[e] -= h;
    const double numeric =
        (repulsionLoss(plus, 0.03).item<double>() - repulsionLoss(minus, 0.03).item<double>()) /
        (2 * h);
    EXPECT_NEAR(g.view({-1})[e].item<double>(), numeric, 1e-7) << "coordinate " << e;
  }
}

TEST(Repulsion, SpacedPointsGiveZeroAndFloat32Works) {
  torch::Tensor spaced = twoElements()[1].unsqueeze(0).to(torch::kFloat).requires_grad_(true);
  const torch::Tensor loss = repulsionLoss(spaced, 0.3);
  EXPECT_EQ(loss.scalar_type(), torch::kFloat);
  EXPECT_EQ(loss.item<float>(), 0.0f);
  loss.backward();
  EXPECT_EQ(spaced.grad().abs().sum().item<float>(), 0.0f);
  // Coincident points: the largest penalty, and a finite gradient.
  torch::Tensor same = torch::zeros({1, 2, 3}, torch::kFloat).requires_grad_(true);
  const torch::Tensor both = repulsionLoss(same, 0.1);
  EXPECT_NEAR(both.item<float>(), 2 * 0.01f / 2.0f, 1e-6f);
  both.backward();
  EXPECT_TRUE(torch::isfinite(same.grad()).all().item<bool>());
}

TEST(Repulsion, OnlyTheNearestNeighboursCount) {
  // 20 coincident points: each has 19 others at distance 0, of which the 8 nearest count.
  const torch::Tensor collapsed = torch::zeros({1, 20, 3}, torch::kDouble);
  EXPECT_NEAR(repulsionLoss(collapsed, 0.1).item<double>(), 8 * 0.01, 1e-5);
  EXPECT_NEAR(repulsionLoss(collapsed, 0.1, 3).item<double>(), 3 * 0.01, 1e-5);
}

TEST(Repulsion, BadInputIsAClearError) {
  EXPECT_THROW(repulsionLoss(torch::zeros({4, 3}), 0.03), InvalidInput);
  EXPECT_THROW(repulsionLoss(torch::zeros({1, 4, 2}), 0.03), InvalidInput);
  EXPECT_THROW(repulsionLoss(torch::zeros({1, 0, 3}), 0.03), InvalidInput);
  torch::Tensor nan = torch::zeros({1, 2, 3});
  nan[0][1][0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(repulsionLoss(nan, 0.03), InvalidInput);
  EXPECT_THROW(repulsionLoss(torch::zeros({1, 2, 3}), 0.0), std::invalid_argument);
  EXPECT_THROW(repulsionLoss(torch::zeros({1, 2, 3}), 2.0), std::invalid_argument);
  EXPECT_THROW(repulsionLoss(torch::zeros({1, 2, 3}), 0.03, 0), std::invalid_argument);
}

TEST(LowBand, HandComputedValueAndOnlyTheBandsPointsPulled) {
  // The truth: a floor point (y = 0) and a roof point (y = 1); the band is y <= 0.1.
  const torch::Tensor gt =
      torch::tensor({0.0, 0.0, 0.0, 0.0, 1.0, 0.0}, torch::kDouble).reshape({1, 2, 3});
  // Two predicted points in the band (0.05 and 0.3 from the floor point) and one above it.
  torch::Tensor pred =
      torch::tensor({0.05, 0.0, 0.0, 0.0, 0.08, 0.3, 0.0, 0.5, 0.6}, torch::kDouble)
          .reshape({1, 3, 3})
          .requires_grad_(true);
  const torch::Tensor loss = lowBandPrecisionLoss(pred, gt, 0.1);
  EXPECT_NEAR(loss.item<double>(), (0.05 + std::hypot(0.08, 0.3)) / 2, 1e-9);
  loss.backward();
  const torch::Tensor g = pred.grad();
  EXPECT_GT(g[0][0][0].item<double>(), 0) << "descent moves the first point towards the floor";
  EXPECT_EQ(g[0][2].abs().sum().item<double>(), 0) << "a point above the band is not pulled";
  // A batch element with no point in its band adds 0 to the batch mean.
  const torch::Tensor high = torch::tensor({0.0, 0.9, 0.0}, torch::kDouble).reshape({1, 1, 3});
  EXPECT_EQ(lowBandPrecisionLoss(high, gt, 0.1).item<double>(), 0.0);
  EXPECT_THROW(lowBandPrecisionLoss(pred, gt, 0.0), std::invalid_argument);
  EXPECT_THROW(lowBandPrecisionLoss(pred, gt, 1.5), std::invalid_argument);
  EXPECT_THROW(lowBandPrecisionLoss(torch::zeros({1, 0, 3}, torch::kDouble), gt, 0.1),
               InvalidInput);
}

TEST(LowBand, TheTwoSidedTermAlsoAsksForTheBandToBeDrawn) {
  const torch::Tensor gt =
      torch::tensor({0.0, 0.0, 0.0, 0.0, 1.0, 0.0}, torch::kDouble).reshape({1, 2, 3});
  // No predicted point in the band: the precision half is 0, the truth's floor point is 0.5 from
  // the nearest predicted point.
  torch::Tensor pred =
      torch::tensor({0.0, 0.5, 0.0, 0.0, 1.0, 0.0}, torch::kDouble).reshape({1, 2, 3});
  pred.requires_grad_(true);
  EXPECT_EQ(lowBandPrecisionLoss(pred, gt, 0.1).item<double>(), 0.0);
  const torch::Tensor loss = lowBandChamferLoss(pred, gt, 0.1);
  EXPECT_NEAR(loss.item<double>(), 0.5 / 2, 1e-9);
  loss.backward();
  EXPECT_GT(pred.grad()[0][0][1].item<double>(), 0) << "descent moves the point down to the floor";
  EXPECT_THROW(lowBandChamferLoss(pred, gt, 2.0), std::invalid_argument);
}

TEST(LowBand, TheMissTermPullsOnlyPointsBeyondItsMargin) {
  const torch::Tensor gt =
      torch::tensor({0.0, 0.0, 0.0, 0.0, 1.0, 0.0}, torch::kDouble).reshape({1, 2, 3});
  // In the band: a hit 0.01 from the floor point and a miss 0.3 from it; above it: a far point.
  torch::Tensor pred = torch::tensor({0.01, 0.0, 0.0, 0.0, 0.0, 0.3, 0.0, 0.5, 0.6}, torch::kDouble)
                           .reshape({1, 3, 3})
                           .requires_grad_(true);
  const torch::Tensor loss = lowBandMissLoss(pred, gt, 0.1, 0.02);
  EXPECT_NEAR(loss.item<double>(), (0.0 + (0.3 - 0.02)) / 2, 1e-9);
  loss.backward();
  const torch::Tensor g = pred.grad();
  EXPECT_EQ(g[0][0].abs().sum().item<double>(), 0) << "a hit within the margin is not pulled";
  EXPECT_GT(g[0][1][2].item<double>(), 0) << "descent moves the miss towards the floor";
  EXPECT_EQ(g[0][2].abs().sum().item<double>(), 0) << "a point above the band is not pulled";
  // Margin 0 is the precision half itself.
  EXPECT_NEAR(lowBandMissLoss(pred, gt, 0.1, 0.0).item<double>(),
              lowBandPrecisionLoss(pred, gt, 0.1).item<double>(), 1e-12);
  EXPECT_THROW(lowBandMissLoss(pred, gt, 0.1, -0.01), std::invalid_argument);
  EXPECT_THROW(lowBandMissLoss(pred, gt, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(lowBandMissLoss(pred, gt, 0.0, 0.02), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lowBandMissLoss(pred, gt, 0.1, nan), std::invalid_argument);
}

}  // namespace
}  // namespace lidar_completion
