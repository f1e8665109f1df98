// The nearest-neighbour engine against an exhaustive double-precision search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "lidar_completion/core/nearest_neighbor.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

using test::randomCloud;
using test::testSeed;

struct Exhaustive {
  std::vector<std::int64_t> index;
  std::vector<double> squared;
};

Exhaustive exhaustive(const PointCloud& q, const PointCloud& r) {
  Exhaustive e;
  for (const auto& p : q) {
    double best = std::numeric_limits<double>::max();
    std::int64_t best_k = -1;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double d = (p - r[k]).squaredNorm();
      if (d < best) {
        best = d;
        best_k = static_cast<std::int64_t>(k);
      }
    }
    e.index.push_back(best_k);
    e.squared.push_back(best);
  }
  return e;
}

template <typename Scalar>
std::vector<Scalar> flatten(const PointCloud& c) {
  std::vector<Scalar> out;
  for (const auto& p : c) {
    out.push_back(static_cast<Scalar>(p.x()));
    out.push_back(static_cast<Scalar>(p.y()));
    out.push_back(static_cast<Scalar>(p.z()));
  }
  return out;
}

/// Checks distances against the exhaustive search; indices must agree unless the nearest
/// distance is tied (then the returned point must be at the same distance).
template <typename Scalar>
void expectMatches(const PointCloud& q, const PointCloud& r, const std::int64_t* index,
                   const Scalar* squared, double tolerance) {
  const Exhaustive e = exhaustive(q, r);
  for (std::size_t i = 0; i < q.size(); ++i) {
    ASSERT_NEAR(squared[i], e.squared[i], tolerance * (1 + e.squared[i])) << "query " << i;
    ASSERT_GE(index[i], 0);
    ASSERT_LT(index[i], static_cast<std::int64_t>(r.size()));
    const double returned = (q[i] - r[static_cast<std::size_t>(index[i])]).squaredNorm();
    EXPECT_NEAR(returned, e.squared[i], tolerance * (1 + e.squared[i])) << "query " << i;
  }
}

class NearestNeighborSizes : public ::testing::TestWithParam<std::tuple<int, int, int>> {};

TEST_P(NearestNeighborSizes, BothDirectionsMatchExhaustiveSearchDouble) {
  const auto [n, m, threads] = GetParam();
  const auto seed = testSeed(1000 + n + 7 * m);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  const PointCloud x = randomCloud(rng, n), y = randomCloud(rng, m);
  NearestNeighborConfig config;
  config.num_threads = threads;
  config.query_chunk = 64;  // several work items per direction even for small sets
  const auto result = bidirectionalNearestNeighbors(x, y, config);
  expectMatches(x, y, result.x_to_y_index.data(), result.x_to_y_squared.data(), 1e-12);
  expectMatches(y, x, result.y_to_x_index.data(), result.y_to_x_squared.data(), 1e-12);
}

TEST_P(NearestNeighborSizes, SinglePrecisionMatchesExhaustiveSearch) {
  const auto [n, m, threads] = GetParam();
  const auto seed = testSeed(2000 + n + 7 * m);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  const PointCloud x = randomCloud(rng, n), y = randomCloud(rng, m);
  // Compare in the float-rounded coordinates the engine sees.
  const auto xf = flatten<float>(x), yf = flatten<float>(y);
  PointCloud xr, yr;
  for (std::size_t i = 0; i < xf.size(); i += 3)
    xr.push_back({xf[i], xf[i + 1], xf[i + 2]});
  for (std::size_t i = 0; i < yf.size(); i += 3)
    yr.push_back({yf[i], yf[i + 1], yf[i + 2]});
  std::vector<std::int64_t> index(x.size());
  std::vector<float> squared(x.size());
  NearestNeighborConfig config;
  config.num_threads = threads;
  nearestNeighbors<float>({xf.data(), x.size()}, {yf.data(), y.size()}, index.data(),
                          squared.data(), config);
  expectMatches(xr, yr, index.data(), squared.data(), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Sizes, NearestNeighborSizes,
                         ::testing::Values(std::make_tuple(1, 1, 1), std::make_tuple(5, 3, 1),
                                           std::make_tuple(40, 32, 2), std::make_tuple(33, 700, 2),
                                           std::make_tuple(2048, 500, 1),
                                           std::make_tuple(700, 3000, 2)));

TEST(NearestNeighbor, RaggedBatchWithoutPadding) {
  const auto seed = testSeed(77);
  LC_SEED_TRACE(seed);
  std::mt19937 rng(seed);
  const std::vector<std::size_t> nx{1, 50, 300, 17}, ny{200, 2, 64, 1000};
  std::vector<PointCloud> xs, ys;
  PointCloud xall, yall;
  RaggedBatch<double> xb, yb;
  for (std::size_t b = 0; b < nx.size(); ++b) {
    xs.push_back(randomCloud(rng, nx[b]));
    ys.push_back(randomCloud(rng, ny[b]));
    xall.insert(xall.end(), xs.back().begin(), xs.back().end());
    yall.insert(yall.end(), ys.back().begin(), ys.back().end());
    xb.offsets.push_back(xb.offsets.back() + nx[b]);
    yb.offsets.push_back(yb.offsets.back() + ny[b]);
  }
  xb.xyz = xall.front().data();
  yb.xyz = yall.front().data();
  std::vector<std::int64_t> xi(xall.size()), yi(yall.size());
  std::vector<double> xd(xall.size()), yd(yall.size());
  NearestNeighborConfig config;
  config.num_threads = 2;
  bidirectionalNearestNeighbors<double>(xb, yb, {xi.data(), xd.data(), yi.data(), yd.data()},
                                        config);
  for (std::size_t b = 0; b < nx.size(); ++b) {
    SCOPED_TRACE("element " + std::to_string(b));
    expectMatches(xs[b], ys[b], xi.data() + xb.offsets[b], xd.data() + xb.offsets[b], 1e-12);
    expectMatches(ys[b], xs[b], yi.data() + yb.offsets[b], yd.data() + yb.offsets[b], 1e-12);
  }
}

TEST(NearestNeighbor, ThreadCountDoesNotChangeResults) {
  std::mt19937 rng(testSeed(5));
  const PointCloud x = randomCloud(rng, 3000), y = randomCloud(rng, 5000);
  NearestNeighborConfig one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  two.query_chunk = 100;
  const auto a = bidirectionalNearestNeighbors(x, y, one);
  const auto b = bidirectionalNearestNeighbors(x, y, two);
  EXPECT_EQ(a.x_to_y_index, b.x_to_y_index);
  EXPECT_EQ(a.y_to_x_index, b.y_to_x_index);
  EXPECT_EQ(a.x_to_y_squared, b.x_to_y_squared);
}

TEST(NearestNeighbor, DuplicatePointsAndIdenticalClouds) {
  std::mt19937 rng(testSeed(9));
  PointCloud x = randomCloud(rng, 200);
  x.insert(x.end(), x.begin(), x.begin() + 100);  // 100 exact duplicates
  const auto result = bidirectionalNearestNeighbors(x, x);
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_EQ(result.x_to_y_squared[i], 0.0);
}

TEST(NearestNeighbor, EmptyInputIsAClearError) {
  const PointCloud empty, one{{0, 0, 0}};
  EXPECT_THROW(bidirectionalNearestNeighbors(empty, one), InvalidInput);
  EXPECT_THROW(bidirectionalNearestNeighbors(one, empty), InvalidInput);
  std::int64_t index;
  double d;
  EXPECT_THROW(nearestNeighbors<double>(view(one), view(empty), &index, &d), InvalidInput);
  try {
    bidirectionalNearestNeighbors(one, empty);
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

TEST(NearestNeighbor, MismatchedBatchesAreRejected) {
  const PointCloud a{{0, 0, 0}, {1, 1, 1}};
  RaggedBatch<double> x = uniformBatch(a.front().data(), 2, 1);
  RaggedBatch<double> y = uniformBatch(a.front().data(), 1, 2);
  std::vector<std::int64_t> i(2);
  std::vector<double> d(2);
  EXPECT_THROW(
      bidirectionalNearestNeighbors<double>(x, y, {i.data(), d.data(), i.data(), d.data()}),
      InvalidInput);
}

TEST(NearestNeighbor, InvalidConfigIsRejected) {
  NearestNeighborConfig config;
  config.num_threads = -1;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config.num_threads = 0;
  EXPECT_NO_THROW(config.validate());
  EXPECT_GE(config.resolvedThreads(), 1);
}

/// The squared distances from `query` to the points of `r` at most `bound` (squared) away,
/// nearest first, at most `k` of them: what KdTree::nearestK must return, by exhaustive search.
std::vector<double> exhaustiveNearestK(const PointCloud& r, const Eigen::Vector3d& query,
                                       std::size_t k,
                                       double bound = std::numeric_limits<double>::infinity()) {
  std::vector<double> within;
  for (const auto& p : r)
    if ((p - query).squaredNorm() <= bound)
      within.push_back((p - query).squaredNorm());
  std::sort(within.begin(), within.end());
  within.resize(std::min(within.size(), k));
  return within;
}

TEST(KdTree, NearestKAreTheKClosestInOrder) {
  std::mt19937 rng(testSeed(12));
  const PointCloud r = randomCloud(rng, 500), q = randomCloud(rng, 40, 1.5);
  const KdTree<double> tree(view(r));
  std::vector<std::int64_t> index;
  std::vector<double> squared;
  for (const auto& query : q) {
    const std::vector<double> all = exhaustiveNearestK(r, query, 7);
    tree.nearestK(query.data(), 7, index, squared);
    ASSERT_EQ(index.size(), 7u);
    ASSERT_EQ(squared.size(), 7u);
    for (std::size_t n = 0; n < 7; ++n) {
      EXPECT_NEAR(squared[n], all[n], 1e-12) << n;
      EXPECT_NEAR((r[static_cast<std::size_t>(index[n])] - query).squaredNorm(), squared[n], 1e-12);
    }
  }
  tree.nearestK(q[0].data(), 10000, index, squared);  // more than there are: all of them
  EXPECT_EQ(index.size(), r.size());
}

TEST(KdTree, BoundedNearestKAreTheClosestWithinTheBound) {
  std::mt19937 rng(testSeed(13));
  const PointCloud r = randomCloud(rng, 2000), q = randomCloud(rng, 60, 1.5);
  const KdTree<double> tree(view(r));
  std::vector<std::int64_t> index;
  std::vector<double> squared;
  for (const double bound : {0.0, 0.01, 0.05, 0.3, 10.0}) {
    for (const auto& query : q) {
      const std::vector<double> within = exhaustiveNearestK(r, query, 16, bound);
      tree.nearestK(query.data(), 16, index, squared, bound);
      ASSERT_EQ(squared.size(), within.size()) << bound;
      ASSERT_EQ(index.size(), within.size());
      for (std::size_t n = 0; n < within.size(); ++n) {
        EXPECT_NEAR(squared[n], within[n], 1e-12) << bound << " " << n;
        EXPECT_NEAR((r[static_cast<std::size_t>(index[n])] - query).squaredNorm(), squared[n],
                    1e-12);
      }
    }
  }
  // A point exactly at the bound is inside it (the bound is inclusive, as `<=` above).
  const PointCloud grid = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  const KdTree<double> grid_tree(view(grid));
  const double origin[3] = {0, 0, 0};
  grid_tree.nearestK(origin, 4, index, squared, 4.0);
  EXPECT_EQ(index, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(squared, (std::vector<double>{0, 1, 4}));
}

TEST(KdTree, MatchesExhaustiveSearch) {
  std::mt19937 rng(testSeed(11));
  const PointCloud r = randomCloud(rng, 4000), q = randomCloud(rng, 300, 1.5);
  const KdTree<double> tree(view(r));
  std::vector<std::int64_t> index(q.size());
  std::vector<double> squared(q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    tree.nearest(q[i].data(), &index[i], &squared[i]);
  expectMatches(q, r, index.data(), squared.data(), 1e-12);
  EXPECT_EQ(tree.size(), r.size());
}

}  // namespace
}  // namespace lidar_completion
