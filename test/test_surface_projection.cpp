#include "lidar_completion/core/surface_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace lc = lidar_completion;

namespace {

/// A square grid of measured points on the plane z = 0, spacing `step`, centred on 0.
lc::PointCloud planeGrid(int half, double step) {
  lc::PointCloud cloud;
  for (int i = -half; i <= half; ++i)
    for (int j = -half; j <= half; ++j)
      cloud.emplace_back(i * step, j * step, 0.0);
  return cloud;
}

/// Scattered points on the unit sphere (radius 1), deterministic.
lc::PointCloud spherePoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  lc::PointCloud cloud;
  while (cloud.size() < n) {
    Eigen::Vector3d p(g(rng), g(rng), g(rng));
    if (p.norm() > 1e-6)
      cloud.push_back(p.normalized());
  }
  return cloud;
}

}  // namespace

TEST(SurfaceProjection, MovesPointsOntoTheMeasuredPlaneAlongItsNormalOnly) {
  const lc::PointCloud measured = planeGrid(20, 0.005);  // 0.2 x 0.2, 1,681 points
  const lc::PointCloud completion{{0.012, -0.031, 0.02}, {-0.04, 0.017, -0.015}};
  const lc::PointCloud out =
      lc::projectOntoMeasuredSurface(completion, measured, lc::SurfaceProjectionConfig{});
  ASSERT_EQ(out.size(), completion.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out[i].z(), 0.0, 1e-9) << i;                // onto the surface
    EXPECT_NEAR(out[i].x(), completion[i].x(), 1e-9) << i;  // not along it
    EXPECT_NEAR(out[i].y(), completion[i].y(), 1e-9) << i;
  }
}

TEST(SurfaceProjection, LeavesPointsOutOfReachAndOrderAlone) {
  const lc::PointCloud measured = planeGrid(20, 0.005);
  // Above the plane by more than the radius; beyond its edge; then one in reach.
  const lc::PointCloud completion{{0, 0, 0.06}, {0.5, 0.5, 0.01}, {0.01, 0.01, 0.01}};
  const lc::PointCloud out =
      lc::projectOntoMeasuredSurface(completion, measured, lc::SurfaceProjectionConfig{});
  EXPECT_EQ(out[0], completion[0]);
  EXPECT_EQ(out[1], completion[1]);
  EXPECT_NEAR(out[2].z(), 0.0, 1e-9);
}

TEST(SurfaceProjection, NeedsMinNeighborsMeasuredPointsInReach) {
  const lc::PointCloud measured{{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0.01, 0.01, 0}};
  const lc::PointCloud completion{{0.005, 0.005, 0.01}};
  lc::SurfaceProjectionConfig config;  // min_neighbors 5: four are not enough
  EXPECT_EQ(lc::projectOntoMeasuredSurface(completion, measured, config)[0], completion[0]);
  config.min_neighbors = 3;
  EXPECT_NEAR(lc::projectOntoMeasuredSurface(completion, measured, config)[0].z(), 0.0, 1e-12);
}

TEST(SurfaceProjection, BringsOffsetPointsCloserToACurvedSurface) {
  const lc::PointCloud measured = spherePoints(20000, 1);
  lc::PointCloud completion;
  for (const auto& p : spherePoints(500, 2))
    completion.push_back(p * (1.0 + 0.02 * (p.x() > 0 ? 1 : -1)));  // 2% out or in
  lc::SurfaceProjectionConfig config;
  config.radius = 0.1;
  const lc::PointCloud out = lc::projectOntoMeasuredSurface(completion, measured, config);
  double before = 0, after = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    before += std::abs(completion[i].norm() - 1.0);
    after += std::abs(out[i].norm() - 1.0);
  }
  EXPECT_LT(after, 0.15 * before) << "mean offset " << before / out.size() << " -> "
                                  << after / out.size();
}

TEST(SurfaceProjection, RadiusZeroIsTheCompletionUnchanged) {
  const lc::PointCloud measured = planeGrid(5, 0.01);
  const lc::PointCloud completion{{0.01, 0.02, 0.005}};
  lc::SurfaceProjectionConfig off;
  off.radius = 0;
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(lc::projectOntoMeasuredSurface(completion, measured, off), completion);
}

TEST(SurfaceProjection, RejectsBadConfigsNamingTheField) {
  const auto expectThrowNaming = [](lc::SurfaceProjectionConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  lc::SurfaceProjectionConfig c;
  c.radius = -0.01;
  expectThrowNaming(c, "radius");
  c.radius = std::numeric_limits<double>::quiet_NaN();
  expectThrowNaming(c, "radius");
  c.radius = 2;
  expectThrowNaming(c, "radius");
  c = {};
  c.min_neighbors = 2;
  expectThrowNaming(c, "min_neighbors");
  c = {};
  c.max_neighbors = 4;
  expectThrowNaming(c, "max_neighbors");
  c = {};
  c.max_measured_points = 3;
  expectThrowNaming(c, "max_measured_points");
  c.max_measured_points = 0;  // all of them
  EXPECT_NO_THROW(c.validate());
}

TEST(SurfaceProjection, ThinsLargeScansTheSameWayEachTime) {
  // A curved surface, so that which measured points are kept changes the result.
  const lc::PointCloud measured = spherePoints(40000, 5);  // ~25 points within the radius
  lc::PointCloud completion;
  for (const Eigen::Vector3d& p : spherePoints(300, 6))
    completion.push_back(1.02 * p);  // 0.02 off the surface, within the radius
  lc::SurfaceProjectionConfig thinned;
  thinned.max_measured_points = 12000;  // ~7.5 within the radius
  lc::SurfaceProjectionConfig all = thinned;
  all.max_measured_points = 0;
  const lc::PointCloud a = lc::projectOntoMeasuredSurface(completion, measured, thinned);
  const lc::PointCloud b = lc::projectOntoMeasuredSurface(completion, measured, thinned);
  const lc::PointCloud c = lc::projectOntoMeasuredSurface(completion, measured, all);
  EXPECT_EQ(a, b);  // a fixed seed: the same input gives the same output
  EXPECT_NE(a, c);  // and it did thin
  std::size_t on_surface_thinned = 0, on_surface_all = 0;  // a few lack 5 neighbours when thinned
  for (std::size_t i = 0; i < completion.size(); ++i) {
    on_surface_thinned += std::abs(a[i].norm() - 1.0) < 0.005;
    on_surface_all += std::abs(c[i].norm() - 1.0) < 0.005;
  }
  EXPECT_GE(on_surface_thinned, 290u);
  EXPECT_EQ(on_surface_all, completion.size());
  // A scan under the limit is used whole.
  const lc::PointCloud small = spherePoints(8000, 7);
  EXPECT_EQ(lc::projectOntoMeasuredSurface(completion, small, thinned),
            lc::projectOntoMeasuredSurface(completion, small, all));
}

TEST(SurfaceProjection, RejectsEmptyAndNonFiniteClouds) {
  const lc::PointCloud measured = planeGrid(5, 0.01);
  const lc::SurfaceProjectionConfig config;
  EXPECT_THROW(lc::projectOntoMeasuredSurface({}, measured, config), lc::InvalidInput);
  EXPECT_THROW(lc::projectOntoMeasuredSurface({{0, 0, 0}}, {}, config), lc::InvalidInput);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lc::projectOntoMeasuredSurface({{nan, 0, 0}}, measured, config), lc::InvalidInput);
  lc::PointCloud bad = measured;
  bad[3].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(lc::projectOntoMeasuredSurface({{0, 0, 0}}, bad, config), lc::InvalidInput);
}

TEST(SurfaceProjection, LeavesPointsAloneWhereTheMeasuredPointsAreOneScanLine) {
  lc::PointCloud line;  // one scan line along x: it fixes no plane
  for (int i = -20; i <= 20; ++i)
    line.emplace_back(0.002 * i, 0, 0);
  const lc::PointCloud completion{{0.01, 0.01, 0.01}};
  // The seen side only: these lines lie in z = 0, where the mirror image of every point is the
  // point itself, and the duplicates would fill the 16 neighbours from the nearer line alone.
  lc::SurfaceProjectionConfig seen_side;
  seen_side.mirror = false;
  EXPECT_EQ(lc::projectOntoMeasuredSurface(completion, line, seen_side)[0], completion[0]);
  lc::PointCloud two_lines = line;  // a second line 1 cm away makes it a plane (z = 0)
  for (const auto& p : line)
    two_lines.emplace_back(p.x(), 0.01, 0);
  EXPECT_NEAR(lc::projectOntoMeasuredSurface(completion, two_lines, seen_side)[0].z(), 0.0, 1e-9);
}

TEST(SurfaceProjection, TheMirroredScanStandsInForTheUnseenSide) {
  lc::PointCloud near_side = planeGrid(20, 0.005);  // the seen side at z = -0.2
  for (auto& p : near_side)
    p = Eigen::Vector3d(p.x(), p.y(), -0.2);
  const lc::PointCloud completion{{0.01, 0.02, 0.21}, {0.01, 0.02, -0.19}};  // far and near side
  lc::SurfaceProjectionConfig config;
  ASSERT_TRUE(config.mirror);  // the default
  const lc::PointCloud mirrored = lc::projectOntoMeasuredSurface(completion, near_side, config);
  EXPECT_NEAR(mirrored[0].z(), 0.2, 1e-9);
  EXPECT_NEAR(mirrored[1].z(), -0.2, 1e-9);
  config.mirror = false;
  const lc::PointCloud seen_only = lc::projectOntoMeasuredSurface(completion, near_side, config);
  EXPECT_EQ(seen_only[0], completion[0]);
  EXPECT_NEAR(seen_only[1].z(), -0.2, 1e-9);
}
