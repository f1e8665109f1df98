#include "lidar_completion/core/point_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace lc = lidar_completion;

namespace {

lc::PointCloud randomCloud(std::size_t n, unsigned seed, double scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  lc::PointCloud cloud(n);
  for (auto& p : cloud)
    p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return cloud;
}

double bruteNearest(const Eigen::Vector3d& p, const lc::PointCloud& cloud) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : cloud)
    best = std::min(best, (p - q).norm());
  return best;
}

lc::OrientedBox turnedBox() {
  lc::OrientedBox box;
  box.center = Eigen::Vector3d(12.0, -3.0, 0.8);
  box.length = 4.5;
  box.width = 1.8;
  box.height = 1.5;
  box.yaw = 0.7;
  return box;
}

}  // namespace

TEST(PointSupport, DistancesAreTheExactNearestMeasuredPointAndItsMirrorImage) {
  const lc::OrientedBox box = turnedBox();
  lc::PointCloud measured = randomCloud(500, 1, 2.0), points = randomCloud(300, 2, 2.5);
  for (auto* cloud : {&measured, &points})
    for (auto& p : *cloud)
      p += box.center;
  const lc::PointSupport s = lc::pointSupport(points, measured, box);
  ASSERT_EQ(s.seen_m.size(), points.size());
  ASSERT_EQ(s.mirror_m.size(), points.size());
  lc::PointCloud mirrored;
  for (const auto& q : measured)
    mirrored.push_back(lc::mirrorInBox(q, box));
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(s.seen_m[i], bruteNearest(points[i], measured), 1e-5) << i;
    EXPECT_NEAR(s.mirror_m[i], bruteNearest(points[i], mirrored), 1e-5) << i;
  }
}

TEST(PointSupport, TheMirrorIsTheBoxsPlaneOfSymmetry) {
  const lc::OrientedBox box = turnedBox();
  // A point 0.6 m to the box's left (its +y side) mirrors to 0.6 m to its right; the centre line
  // and the length axis stay where they are.
  const Eigen::Vector3d left_axis(-std::sin(box.yaw), std::cos(box.yaw), 0);
  const Eigen::Vector3d forward(std::cos(box.yaw), std::sin(box.yaw), 0);
  const Eigen::Vector3d p =
      box.center + 1.5 * forward + 0.6 * left_axis + Eigen::Vector3d(0, 0, 0.3);
  const Eigen::Vector3d m = lc::mirrorInBox(p, box);
  EXPECT_NEAR(
      (m - (box.center + 1.5 * forward - 0.6 * left_axis + Eigen::Vector3d(0, 0, 0.3))).norm(), 0,
      1e-12);
  EXPECT_NEAR(
      (lc::mirrorInBox(box.center + 2.0 * forward, box) - (box.center + 2.0 * forward)).norm(), 0,
      1e-12);
  // The seen side's scan supports the unseen side through the mirror only.
  const lc::PointSupport s = lc::pointSupport({m}, {p}, box);
  EXPECT_NEAR(s.seen_m[0], 1.2, 1e-6);
  EXPECT_NEAR(s.mirror_m[0], 0.0, 1e-6);
}

TEST(PointSupport, RefusesAnEmptyOrNonFiniteScanAndTakesAnEmptyCompletion) {
  const lc::OrientedBox box = turnedBox();
  EXPECT_THROW(lc::pointSupport({Eigen::Vector3d::Zero()}, {}, box), lc::InvalidInput);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lc::pointSupport({Eigen::Vector3d::Zero()}, {{nan, 0, 0}}, box), lc::InvalidInput);
  EXPECT_THROW(lc::pointSupport({{0, nan, 0}}, {Eigen::Vector3d::Zero()}, box), lc::InvalidInput);
  EXPECT_TRUE(lc::pointSupport({}, {Eigen::Vector3d::Zero()}, box).seen_m.empty());
}
