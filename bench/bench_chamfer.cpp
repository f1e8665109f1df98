// Benchmarks of the nearest-neighbour engine and the losses (not tests; see docs/BENCHMARKS.md).
// Every engine figure is "both directions, tree builds included"; baselines run in the same
// process on the same clouds.
#include <benchmark/benchmark.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <torch/torch.h>

#include <nanoflann.hpp>
#include <random>

#include "lidar_completion/losses/registry.h"

namespace lc = lidar_completion;

namespace {

// Sizes: {batch, pred points, gt points}.
void sizes(benchmark::internal::Benchmark* b) {
  b->Args({1, 2048, 2048})->Args({1, 2048, 16384})->Args({16, 2048, 16384});
  b->ArgNames({"B", "N", "M"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

torch::Tensor cloud(std::int64_t b, std::int64_t n, std::uint64_t seed) {
  torch::manual_seed(seed);
  return torch::rand({b, n, 3}, torch::kFloat) * 2 - 1;
}

void BM_Engine(benchmark::State& state, int threads) {
  const auto x = cloud(state.range(0), state.range(1), 1),
             y = cloud(state.range(0), state.range(2), 2);
  lc::ChamferOptions options;
  options.nearest_neighbor.num_threads = threads;
  for (auto _ : state) {
    c10::InferenceMode guard;
    const lc::NearestPairs pairs = lc::nearestPairs(x, y, options);
    benchmark::DoNotOptimize(pairs.pred_to_gt_squared.data_ptr<float>());
  }
  state.counters["threads"] = threads;
}

// The engine on raw buffers: the search alone, without the libtorch gather and distances.
void BM_EngineCore(benchmark::State& state, int threads) {
  const auto x = cloud(state.range(0), state.range(1), 1),
             y = cloud(state.range(0), state.range(2), 2);
  const auto xb = lc::uniformBatch(x.data_ptr<float>(), state.range(0), state.range(1));
  const auto yb = lc::uniformBatch(y.data_ptr<float>(), state.range(0), state.range(2));
  std::vector<std::int64_t> xi(xb.totalPoints()), yi(yb.totalPoints());
  std::vector<float> xd(xb.totalPoints()), yd(yb.totalPoints());
  lc::NearestNeighborConfig config;
  config.num_threads = threads;
  for (auto _ : state) {
    lc::bidirectionalNearestNeighbors<float>(xb, yb, {xi.data(), xd.data(), yi.data(), yd.data()},
                                             config);
    benchmark::DoNotOptimize(xd.data());
  }
  state.counters["threads"] = threads;
}

void BM_TorchCdist(benchmark::State& state) {
  at::set_num_threads(2);
  const auto x = cloud(state.range(0), state.range(1), 1),
             y = cloud(state.range(0), state.range(2), 2);
  for (auto _ : state) {
    c10::InferenceMode guard;
    const auto d = torch::cdist(x, y);
    const auto a = std::get<0>(d.min(2)), b = std::get<0>(d.min(1));
    benchmark::DoNotOptimize(a.data_ptr<float>());
    benchmark::DoNotOptimize(b.data_ptr<float>());
  }
  state.counters["threads"] = 2;
  at::set_num_threads(1);
}

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const torch::Tensor& t, std::int64_t b) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const float* p = t[b].contiguous().data_ptr<float>();
  for (std::int64_t i = 0; i < t.size(1); ++i)
    out->push_back(pcl::PointXYZ(p[3 * i], p[3 * i + 1], p[3 * i + 2]));
  return out;
}

void BM_PclKdTreeLoop(benchmark::State& state) {
  const auto x = cloud(state.range(0), state.range(1), 1),
             y = cloud(state.range(0), state.range(2), 2);
  std::vector<pcl::PointCloud<pcl::PointXYZ>::Ptr> xs, ys;
  for (std::int64_t b = 0; b < state.range(0); ++b) {
    xs.push_back(toPcl(x, b));
    ys.push_back(toPcl(y, b));
  }
  std::vector<int> index(1);
  std::vector<float> squared(1);
  for (auto _ : state) {
    double sum = 0;
    for (std::size_t b = 0; b < xs.size(); ++b) {
      pcl::KdTreeFLANN<pcl::PointXYZ> tx, ty;
      ty.setInputCloud(ys[b]);
      tx.setInputCloud(xs[b]);
      for (const auto& p : xs[b]->points) {
        ty.nearestKSearch(p, 1, index, squared);
        sum += squared[0];
      }
      for (const auto& p : ys[b]->points) {
        tx.nearestKSearch(p, 1, index, squared);
        sum += squared[0];
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["threads"] = 1;
}

struct Adaptor {
  const float* p;
  std::size_t n;
  std::size_t kdtree_get_point_count() const { return n; }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return p[3 * i + d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using PlainTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3>;

void BM_PlainNanoflann(benchmark::State& state) {
  const auto x = cloud(state.range(0), state.range(1), 1),
             y = cloud(state.range(0), state.range(2), 2);
  const std::int64_t n = state.range(1), m = state.range(2);
  for (auto _ : state) {
    double sum = 0;
    for (std::int64_t b = 0; b < state.range(0); ++b) {
      const float* xp = x.data_ptr<float>() + b * n * 3;
      const float* yp = y.data_ptr<float>() + b * m * 3;
      Adaptor ax{xp, static_cast<std::size_t>(n)}, ay{yp, static_cast<std::size_t>(m)};
      PlainTree tx(3, ax), ty(3, ay);  // default leaf size 10
      std::size_t index;
      float squared;
      for (std::int64_t i = 0; i < n; ++i) {
        nanoflann::KNNResultSet<float> r(1);
        r.init(&index, &squared);
        ty.findNeighbors(r, xp + 3 * i, nanoflann::SearchParams());
        sum += squared;
      }
      for (std::int64_t k = 0; k < m; ++k) {
        nanoflann::KNNResultSet<float> r(1);
        r.init(&index, &squared);
        tx.findNeighbors(r, yp + 3 * k, nanoflann::SearchParams());
        sum += squared;
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["threads"] = 1;
}

void BM_LossForwardBackward(benchmark::State& state, const std::string& name) {
  at::set_num_threads(2);
  const auto loss = lc::makeLoss({name, {}, lc::Reduction::mean});
  const auto x = cloud(state.range(0), state.range(1), 1),
             y = cloud(state.range(0), state.range(2), 2);
  lc::ChamferOptions options;
  options.nearest_neighbor.num_threads = 2;
  for (auto _ : state) {
    const torch::Tensor pred = x.clone().requires_grad_(true);
    const torch::Tensor value = (*loss)(pred, y, options);
    value.backward();
    benchmark::DoNotOptimize(pred.grad().data_ptr<float>());
  }
  state.counters["threads"] = 2;
  at::set_num_threads(1);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Engine, threads1, 1)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Engine, threads2, 2)->Apply(sizes);
BENCHMARK_CAPTURE(BM_EngineCore, threads1, 1)->Apply(sizes);
BENCHMARK_CAPTURE(BM_EngineCore, threads2, 2)->Apply(sizes);
BENCHMARK(BM_PlainNanoflann)->Apply(sizes);
BENCHMARK(BM_PclKdTreeLoop)->Apply(sizes);
BENCHMARK(BM_TorchCdist)->Apply(sizes)->Iterations(3);
BENCHMARK_CAPTURE(BM_LossForwardBackward, cd_l1, std::string("cd_l1"))
    ->Args({16, 2048, 16384})
    ->ArgNames({"B", "N", "M"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LossForwardBackward, landau, std::string("landau"))
    ->Args({16, 2048, 16384})
    ->ArgNames({"B", "N", "M"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LossForwardBackward, hyper_cd, std::string("hyper_cd"))
    ->Args({16, 2048, 16384})
    ->ArgNames({"B", "N", "M"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
