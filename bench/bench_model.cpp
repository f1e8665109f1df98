// Per-object latency of the completion networks on a CPU (not a test; see docs/BENCHMARKS.md).
// Inputs: point counts drawn from the distribution of cars in simulated drives (median ~200,
// capped at 2,048), 2 threads; a 2048x512x512 GEMM in the same run as the GFLOP/s reference.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/point_support.h"
#include "lidar_completion/core/reference_bank.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/model/networks.h"

namespace lc = lidar_completion;

namespace {

/// Benchmark argument -> network: 0 online, 1 seeded (128 seeds of 4 x 4), 2 seeded with 512
/// seeds of 2 x 2 (config/train/seeds512_landau.yaml), 3 the same with the folding twice as
/// wide (config/train/seeds512w256_splice_landau_bf16.yaml), 4 arch 2 with the mirror encoder
/// (the shipped model since session 25), 5 arch 4 with the encoder twice as wide
/// (config/train/seeds512_splice_landau_visible_mirrorenc_bigenc.yaml).
lc::NetworkConfig networkFor(std::int64_t architecture) {
  if (architecture == 0)
    return lc::NetworkConfig::online();
  lc::NetworkConfig c = lc::NetworkConfig::seeded();
  if (architecture >= 2) {
    c.coarse_points = 384;
    c.input_seeds = 64;
    c.grid_size = 2;
    c.grid_scale = 0.015;
  }
  if (architecture == 3)
    c.fold_hidden = 256;
  c.mirror_encoder = architecture >= 4;
  if (architecture == 5) {
    c.encoder1_hidden = 64;
    c.encoder1_out = 128;
    c.encoder2_hidden = 256;
    c.global_features = 512;
  }
  return c;
}

/// The model BM_ShippedCompleter and BM_SurfaceProjection load: models/online_landau.pt, or the
/// file named by LC_BENCH_MODEL (to time an earlier model in the same session).
std::string benchModelPath() {
  const char* path = std::getenv("LC_BENCH_MODEL");
  return path != nullptr && *path != '\0' ? std::string(path)
                                          : std::string(LC_SOURCE_DIR) + "/models/online_landau.pt";
}

/// Points per car of simulated drive views (docs/DATA.md): log-uniform between 20 and 2,048,
/// which puts the median near 200 as in the data set.
std::vector<std::int64_t> inputSizes(std::size_t count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(std::log(20.0), std::log(2048.0));
  std::vector<std::int64_t> sizes;
  for (std::size_t i = 0; i < count; ++i)
    sizes.push_back(static_cast<std::int64_t>(std::exp(u(rng))));
  return sizes;
}

/// Multiply-adds of one forward pass for n input points (the dominant linear layers).
double forwardFlops(const lc::NetworkConfig& c, std::int64_t n) {
  const double s2 = c.grid_size * c.grid_size, m = c.seedCount(), h = c.fold_hidden;
  const double enc =
      n * (3.0 * c.encoder1_hidden + c.encoder1_hidden * c.encoder1_out +
           2.0 * c.encoder1_out * c.encoder2_hidden + c.encoder2_hidden * c.global_features);
  const double coarse = c.global_features * c.coarse_hidden + c.coarse_hidden * c.coarse_hidden +
                        c.coarse_hidden * 3.0 * c.coarse_points;
  const double fold = m * s2 * (h * h + h * 3) + m * 3 * h + c.global_features * h;
  return 2 * (enc + coarse + fold);
}

void BM_OnlineModel(benchmark::State& state) {
  if (state.range(1))
    lc::tuneAllocatorForTorch();
  lc::setComputeThreads(static_cast<int>(state.range(0)));
  torch::manual_seed(1);
  lc::CompletionNet net(networkFor(state.range(2)));
  net->eval();
  const auto sizes = inputSizes(512);
  std::vector<torch::Tensor> inputs;
  for (auto n : sizes)
    inputs.push_back(torch::rand({1, n, 3}) - 0.5);
  std::vector<double> ms;
  double flops = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    c10::InferenceMode guard;
    const auto t0 = std::chrono::steady_clock::now();
    const auto out = net->forward(inputs[i % inputs.size()]);
    benchmark::DoNotOptimize(out.fine.data_ptr<float>());
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    flops += forwardFlops(net->config(), sizes[i % sizes.size()]);
    ++i;
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  state.counters["GFLOPs"] = benchmark::Counter(flops / 1e9, benchmark::Counter::kIsRate);
  state.counters["params"] = static_cast<double>(net->parameterCount());
}

void BM_OnlineModelMaxInput(benchmark::State& state) {
  lc::tuneAllocatorForTorch();
  lc::setComputeThreads(2);
  lc::CompletionNet net(lc::NetworkConfig::online());
  net->eval();
  const torch::Tensor x = torch::rand({1, 2048, 3});
  for (auto _ : state) {
    c10::InferenceMode guard;
    benchmark::DoNotOptimize(net->forward(x).fine.data_ptr<float>());
  }
  state.counters["GFLOPs"] = benchmark::Counter(
      forwardFlops(net->config(), 2048) * static_cast<double>(state.iterations()) / 1e9,
      benchmark::Counter::kIsRate);
}

void BM_TenCarScan(benchmark::State& state) {
  lc::tuneAllocatorForTorch();
  lc::setComputeThreads(2);
  lc::CompletionNet net(networkFor(state.range(0)));
  net->eval();
  const auto sizes = inputSizes(10);
  std::vector<torch::Tensor> inputs;
  for (auto n : sizes)
    inputs.push_back(torch::rand({1, n, 3}));
  for (auto _ : state) {
    c10::InferenceMode guard;
    for (const auto& x : inputs)
      benchmark::DoNotOptimize(net->forward(x).fine.data_ptr<float>());
  }
}

/// The same ten cars in one batched forward pass (padded to the largest, with lengths): what a
/// sweep-at-once inference would cost.
void BM_TenCarScanBatched(benchmark::State& state) {
  lc::tuneAllocatorForTorch();
  lc::setComputeThreads(2);
  lc::CompletionNet net(lc::NetworkConfig::online());
  net->eval();
  const auto sizes = inputSizes(10);
  const std::int64_t longest = *std::max_element(sizes.begin(), sizes.end());
  torch::Tensor points = torch::zeros({static_cast<std::int64_t>(sizes.size()), longest, 3});
  for (std::size_t b = 0; b < sizes.size(); ++b)
    points[static_cast<std::int64_t>(b)].narrow(0, 0, sizes[b]).copy_(torch::rand({sizes[b], 3}));
  const torch::Tensor lengths = torch::tensor(sizes, torch::kLong);
  for (auto _ : state) {
    c10::InferenceMode guard;
    benchmark::DoNotOptimize(net->forward(points, lengths).fine.data_ptr<float>());
  }
}
/// The same ten cars packed without padding ([P, 3] and lengths, the trainer's path) in one
/// forwardPacked call: sweep-at-once inference without paying for padding.
void BM_TenCarScanPacked(benchmark::State& state) {
  lc::tuneAllocatorForTorch();
  lc::setComputeThreads(2);
  lc::CompletionNet net(networkFor(state.range(0)));
  net->eval();
  const auto sizes = inputSizes(10);
  std::int64_t total = 0;
  for (auto n : sizes)
    total += n;
  const torch::Tensor packed = torch::rand({total, 3});
  const torch::Tensor lengths = torch::tensor(sizes, torch::kLong);
  for (auto _ : state) {
    c10::InferenceMode guard;
    benchmark::DoNotOptimize(net->forwardPacked(packed, lengths).fine.data_ptr<float>());
  }
}

void BM_PcnPaper(benchmark::State& state) {
  lc::tuneAllocatorForTorch();
  lc::setComputeThreads(2);
  lc::CompletionNet net(lc::NetworkConfig::pcn());
  net->eval();
  const torch::Tensor x = torch::rand({1, 2048, 3});
  for (auto _ : state) {
    c10::InferenceMode guard;
    benchmark::DoNotOptimize(net->forward(x).fine.data_ptr<float>());
  }
  state.counters["params"] = static_cast<double>(net->parameterCount());
}

void BM_Gemm(benchmark::State& state) {
  lc::tuneAllocatorForTorch();
  lc::setComputeThreads(2);
  const torch::Tensor a = torch::rand({2048, 512}), b = torch::rand({512, 512});
  torch::Tensor c = torch::empty({2048, 512});
  for (auto _ : state) {
    torch::mm_out(c, a, b);
    benchmark::DoNotOptimize(c.data_ptr<float>());
  }
  state.counters["GFLOPs"] =
      benchmark::Counter(2.0 * 2048 * 512 * 512 * static_cast<double>(state.iterations()) / 1e9,
                         benchmark::Counter::kIsRate);
}

/// The encoder's max-pool as training runs it, forward and backward: 16 objects of the
/// inputSizes() point counts packed, 256 channels. impl 0: torch::segment_reduce("max") (the code
/// before session 16), 1: lc::segmentMax; dtype 0 float32, 1 bfloat16.
void BM_SegmentMax(benchmark::State& state) {
  lc::tuneAllocatorForTorch();
  lc::setComputeThreads(2);
  const torch::Tensor lengths = torch::tensor(inputSizes(16), torch::kLong);
  const auto dtype = state.range(1) == 0 ? torch::kFloat : torch::kBFloat16;
  const torch::Tensor features =
      torch::randn({lengths.sum().item<std::int64_t>(), 256}).to(dtype).requires_grad_(true);
  for (auto _ : state) {
    const torch::Tensor pooled = state.range(0) == 0
                                     ? torch::segment_reduce(features, "max", lengths)
                                     : lc::segmentMax(features, lengths);
    pooled.sum().backward();
    benchmark::DoNotOptimize(features.grad().data_ptr());
  }
  state.counters["points"] = static_cast<double>(features.size(0));
}

/// A scan-like input of n points: the near side and the front of a car-sized box (canonical frame:
/// length 1 along x, up y, 0.4 wide) with 2 mm of noise, as a sensor sees two faces of a car.
lc::PointCloud scanLikeInput(std::int64_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> noise(0, 0.002);
  lc::PointCloud cloud;
  for (std::int64_t i = 0; i < n; ++i) {
    const double a = u(rng), b = 0.3 * u(rng);                        // along the face, up the face
    cloud.emplace_back(i % 4 == 0 ? Eigen::Vector3d(0.5, b, 0.4 * a)  // the front
                                  : Eigen::Vector3d(a, b, -0.2));     // the near side
    cloud.back() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  }
  return cloud;
}

/// The shipped model through Completer (what the node runs per object): radius 0 (the network's
/// points) against the default surface projection, on scan-like inputs of the inputSizes() point
/// counts; arg: radius in thousandths of the car length.
void BM_ShippedCompleter(benchmark::State& state) {
  lc::CompleterConfig config;
  config.model_path = benchModelPath();
  config.num_threads = 2;
  config.surface_projection.radius = static_cast<double>(state.range(0)) / 1000.0;
  const auto completer = lc::Completer::load(config);
  std::mt19937_64 rng(3);
  std::vector<lc::PointCloud> inputs;
  for (auto n : inputSizes(256))
    inputs.push_back(scanLikeInput(n, rng));
  std::vector<double> ms;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(completer->complete(inputs[i++ % inputs.size()]).data());
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
}

/// The shipped Completer on `threads` threads (default projection) and ten scan-like cars of the
/// inputSizes() point counts: the input of both ten-car scans through the Completer.
struct ShippedTenCars {
  std::unique_ptr<lc::Completer> completer;
  std::vector<lc::PointCloud> inputs;
  explicit ShippedTenCars(int threads) {
    lc::CompleterConfig config;
    config.model_path = benchModelPath();
    config.num_threads = threads;
    completer = lc::Completer::load(config);
    std::mt19937_64 rng(3);
    for (auto n : inputSizes(10))
      inputs.push_back(scanLikeInput(n, rng));
  }
};

/// A scan of ten cars through the shipped Completer, one after the other, as the node completes
/// a sweep's objects when they arrive one at a time: the network (with the manifest's input cap)
/// and the default surface projection; arg: threads (2: the budget; 1: each of the
/// node's two objects or batches at a time); the same ten point counts as BM_TenCarScan.
void BM_ShippedTenCarScan(benchmark::State& state) {
  const ShippedTenCars cars(static_cast<int>(state.range(0)));
  for (auto _ : state)
    for (const auto& input : cars.inputs)
      benchmark::DoNotOptimize(cars.completer->complete(input).data());
}

/// The same ten cars through the same Completer in one completeBatch call: one packed forward
/// pass for all ten, then each one's projection; arg: threads.
void BM_ShippedTenCarScanBatched(benchmark::State& state) {
  const ShippedTenCars cars(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(cars.completer->completeBatch(cars.inputs).data());
}

/// The surface projection alone (core/surface_projection.h), on the shipped model's own points
/// for the scan-like inputs of BM_ShippedCompleter, one thread (as each of the node's two objects
/// at a time); args: the mirror off or on, and the input's point count (0: the inputSizes()
/// counts, up to 2,048; the projection uses every input point, and close cars have 5,000-30,000).
void BM_SurfaceProjection(benchmark::State& state) {
  lc::CompleterConfig config;
  config.model_path = benchModelPath();
  config.surface_projection.radius = 0;
  const auto completer = lc::Completer::load(config);
  lc::SurfaceProjectionConfig projection;
  projection.mirror = state.range(0) != 0;
  std::mt19937_64 rng(3);
  std::vector<lc::PointCloud> inputs, completions;
  for (auto n : inputSizes(256)) {
    inputs.push_back(scanLikeInput(state.range(1) > 0 ? state.range(1) : n, rng));
    completions.push_back(completer->complete(inputs.back()));
  }
  std::vector<double> ms;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % inputs.size();
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(
        lc::projectOntoMeasuredSurface(completions[k], inputs[k], projection).data());
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
}

/// The per-object quality metrics of CompletionPipeline::measureQuality on the shipped model's
/// completions (projected, as the node publishes) of real test views (`data/cars/test/partial`,
/// the first 8 views of each test mesh; `LC_BENCH_DATA` for another data set), against the
/// node's MMD bank (the data set's `train/complete`, 33 x 16,384 points; search on 2 threads, as
/// the node's): arg 0 Fidelity, 1 the MMD gate (within 0.01, the default max_mmd), 2 Consistency
/// (CD-L1 to the completion of the same view with 5 mm of noise: the track's previous sweep),
/// 3 all three with each building its own trees (the node before session 28), 4 all three as the
/// node runs them since: the completion indexed once (IndexedCloud), the previous one's tree kept
/// from its sweep. Skipped when the data set is missing.
void BM_ObjectMetrics(benchmark::State& state) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("LC_BENCH_DATA");
  const fs::path data =
      env != nullptr && *env != '\0' ? fs::path(env) : fs::path(LC_SOURCE_DIR) / "data/cars";
  if (!fs::is_directory(data / "test/partial") || !fs::is_directory(data / "train/complete")) {
    state.SkipWithError(("no data set at " + data.string()).c_str());
    return;
  }
  lc::CompleterConfig config;
  config.model_path = benchModelPath();
  config.num_threads = 1;  // each of the node's two objects at a time
  const auto completer = lc::Completer::load(config);
  lc::ReferenceBankConfig bank_config;
  bank_config.num_threads = bank_config.search_threads = 2;
  const auto bank =
      lc::ReferenceBank::loadDirectory((data / "train/complete").string(), bank_config);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.005);
  std::vector<lc::PointCloud> inputs, completions, previous;
  std::vector<std::unique_ptr<const lc::IndexedCloud>> previous_indexed;
  std::vector<fs::path> meshes;
  for (const auto& e : fs::directory_iterator(data / "test/partial"))
    meshes.push_back(e.path());
  std::sort(meshes.begin(), meshes.end());
  for (const auto& mesh : meshes) {
    for (int v = 0; v < 8; ++v) {
      char name[16];
      std::snprintf(name, sizeof name, "%03d.pcd", v);
      inputs.push_back(lc::loadPointCloud((mesh / name).string()));
      completions.push_back(completer->complete(inputs.back()));
      lc::PointCloud jittered = inputs.back();
      for (auto& p : jittered)
        p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      previous.push_back(completer->complete(jittered));
      previous_indexed.push_back(std::make_unique<const lc::IndexedCloud>(previous.back()));
    }
  }
  const int part = static_cast<int>(state.range(0));
  std::vector<double> ms;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % inputs.size();
    const auto t0 = std::chrono::steady_clock::now();
    if (part == 0 || part == 3)
      benchmark::DoNotOptimize(lc::fidelity(inputs[k], completions[k]));
    if (part == 1 || part == 3)
      benchmark::DoNotOptimize(bank.within(completions[k], 0.01));
    if (part == 2 || part == 3)
      benchmark::DoNotOptimize(lc::chamferMetrics(previous[k], completions[k]).cd_l1);
    if (part == 4) {
      const lc::IndexedCloud indexed(completions[k]);
      benchmark::DoNotOptimize(lc::fidelity(inputs[k], indexed));
      benchmark::DoNotOptimize(bank.within(indexed, 0.01));
      benchmark::DoNotOptimize(lc::chamferL1(*previous_indexed[k], indexed));
    }
    if (part == 5) {  // the node's point_support (the cost only: a default box's mirror plane is
                      // y = 0, not the canonical frame's z = 0)
      const lc::PointSupport support =
          lc::pointSupport(completions[k], inputs[k], lc::OrientedBox());
      benchmark::DoNotOptimize(support.mirror_m.data());
    }
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
}

}  // namespace

BENCHMARK(BM_ObjectMetrics)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShippedCompleter)
    ->Arg(0)
    ->Arg(50)
    ->ArgName("radius_x1e3")
    ->Iterations(1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ShippedTenCarScan)
    ->Arg(2)
    ->Arg(1)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ShippedTenCarScanBatched)
    ->Arg(2)
    ->Arg(1)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SurfaceProjection)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 8192})
    ->Args({1, 32768})
    ->ArgNames({"mirror", "points"})
    ->Iterations(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SegmentMax)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->ArgNames({"impl", "bf16"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Gemm)->Unit(benchmark::kMillisecond)->UseRealTime();
// Untuned first: tuning is process-wide and cannot be undone.
// Args: threads, allocator tuned (0/1), architecture (networkFor).
BENCHMARK(BM_OnlineModel)
    ->Args({2, 0, 0})
    ->Args({1, 1, 0})
    ->Args({2, 1, 0})
    ->Args({1, 1, 1})
    ->Args({2, 1, 1})
    ->Args({1, 1, 2})
    ->Args({2, 1, 2})
    ->Args({1, 1, 3})
    ->Args({2, 1, 3})
    ->Args({1, 1, 4})
    ->Args({2, 1, 4})
    ->Args({1, 1, 5})
    ->Args({2, 1, 5})
    ->ArgNames({"threads", "tuned", "arch"})
    ->Iterations(1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_OnlineModelMaxInput)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TenCarScan)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Arg(4)
    ->Arg(5)
    ->ArgName("arch")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TenCarScanBatched)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TenCarScanPacked)
    ->Arg(0)
    ->Arg(2)
    ->Arg(4)
    ->ArgName("arch")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_PcnPaper)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(20);
BENCHMARK_MAIN();
