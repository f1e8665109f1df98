// Simulator throughput (not a test; see docs/BENCHMARKS.md): full HDL-64E sweeps of a street
// scene with 10 cars, and data set views per second.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "lidar_completion/sim/dataset.h"

namespace lc = lidar_completion;

namespace {

const lc::MeshLibrary& library() {
  static const lc::MeshLibrary lib = [] {
    lc::MeshLibraryConfig config;
    config.catalogue = std::string(LC_SOURCE_DIR) + "/config/meshes.yaml";
    if (const char* sources = std::getenv("LC_BENCH_SOURCES"))
      config.sources = {sources};
    return lc::MeshLibrary::load(config);
  }();
  return lib;
}

std::vector<lc::LaserCalibration> lasers() {
  return lc::loadLaserCalibration(std::string(LC_SOURCE_DIR) +
                                  "/config/sensors/hdl64e_s2.1_calibration.json");
}

void BM_SweepTenCars(benchmark::State& state) {
  std::vector<const lc::LibraryMesh*> meshes;
  for (const auto& m : library().meshes())
    meshes.push_back(&m);
  lc::SceneConfig scene_config;
  scene_config.min_cars = scene_config.max_cars = 10;
  auto scene = lc::StreetScene::random(meshes, scene_config, 1.73, 3);
  lc::LidarConfig config;
  config.num_threads = static_cast<int>(state.range(0));
  const lc::LidarSimulator sim(lasers(), config);
  std::size_t points = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const lc::Sweep sweep = sim.sweep(scene->rays(), ++seed);
    points = sweep.points.size();
    benchmark::DoNotOptimize(sweep.points.data());
  }
  state.counters["cars"] = static_cast<double>(scene->objects().size());
  state.counters["points"] = static_cast<double>(points);
  state.counters["sweeps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_DatasetViews(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "lc_bench_dataset";
  std::size_t views = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
    lc::DatasetConfig config;
    config.out_dir = dir.string();
    config.views_per_mesh = 4;
    config.num_threads = static_cast<int>(state.range(0));
    const lc::DatasetSummary s = lc::buildDataset(library(), lasers(), config);
    views += s.written;
  }
  std::filesystem::remove_all(dir);
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(views), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_SweepTenCars)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_DatasetViews)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);
BENCHMARK_MAIN();
