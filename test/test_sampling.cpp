// Point subsampling (core/sampling.h): farthest point sampling and the uniform random subset.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "lidar_completion/core/sampling.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

using test::randomCloud;
using test::testSeed;

TEST(FarthestPointSampling, SpreadsOverTheCloud) {
  // Two clusters far apart: a sample of two must take one point from each.
  PointCloud c{{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {10, 0, 0}, {10.01, 0, 0}};
  const auto idx = farthestPointSample(view(c), 2);
  ASSERT_EQ(idx.size(), 2u);
  EXPECT_EQ(idx[0], 0);
  EXPECT_EQ(idx[1], 4);
  const auto all = farthestPointSample(view(c), c.size());
  std::vector<std::int64_t> sorted = all;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_THROW(farthestPointSample(view(c), 6), InvalidInput);
  EXPECT_THROW(farthestPointSample(view(c), 0), InvalidInput);
}

TEST(RandomSubset, AllPointsWhenFewerElseADistinctUniformSampleOfThem) {
  std::mt19937 make(7);
  const PointCloud cloud = randomCloud(make, 200);
  std::mt19937_64 rng(1);
  EXPECT_EQ(randomSubset(cloud, 200, rng), cloud) << "never padded, never reordered";
  EXPECT_EQ(randomSubset(cloud, 1 << 20, rng), cloud) << "never upsampled";
  const PointCloud fifty = randomSubset(cloud, 50, rng);
  ASSERT_EQ(fifty.size(), 50u);
  std::vector<std::size_t> picked;
  for (const auto& p : fifty) {
    const auto it = std::find(cloud.begin(), cloud.end(), p);
    ASSERT_NE(it, cloud.end()) << "a point not in the cloud";
    picked.push_back(static_cast<std::size_t>(it - cloud.begin()));
  }
  std::sort(picked.begin(), picked.end());
  EXPECT_EQ(std::unique(picked.begin(), picked.end()), picked.end()) << "drawn without replacement";
  std::mt19937_64 a(3), b(3);
  EXPECT_EQ(randomSubset(cloud, 50, a), randomSubset(cloud, 50, b))
      << "the same seed, the same subset";
  // Uniform: over many draws of 50 of 200, every point is drawn about a quarter of the time.
  std::vector<int> hits(cloud.size(), 0);
  for (int draw = 0; draw < 2000; ++draw) {
    for (const auto& p : randomSubset(cloud, 50, rng))
      ++hits[static_cast<std::size_t>(std::find(cloud.begin(), cloud.end(), p) - cloud.begin())];
  }
  for (int h : hits)
    EXPECT_NEAR(h, 500, 100);
  EXPECT_TRUE(randomSubset(PointCloud{}, 5, rng).empty());
}

}  // namespace
}  // namespace lidar_completion
