// bench_train: seconds per training step with a breakdown by phase (data, forward, loss,
// backward, optimiser), for today's path and the alternatives, measured in one process run
// after the other. Usage:
//   bench_train --config config/train/X.yaml --dataset DIR [--steps 40] [--warmup 5]
//               [--paths packed,padded] [--matmul-dtypes float32,bfloat16] [--threads 2]
//               [--no-tune-allocator]
// The allocator setting and OPENBLAS_THREAD_TIMEOUT are process-wide, so compare them across
// invocations (scripts/bench_train).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include "lidar_completion/model/networks.h"
#include "lidar_completion/train/trainer.h"

namespace lc = lidar_completion;

namespace {

double median(std::vector<double> v) {
  if (v.empty())
    return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct PathResult {
  std::string path, matmul_dtype;
  std::vector<lc::StepTimes> steps;
};

PathResult runPath(lc::TrainConfig config, const std::string& path, int warmup) {
  config.packed_inputs = path == "packed";
  config.out_dir = (std::filesystem::temp_directory_path() / ("bench_train_" + path)).string();
  std::filesystem::remove_all(config.out_dir);
  config.val_every = config.checkpoint_every = config.steps + 1;  // time steps, not validation
  // The trainer uses float32 products where bfloat16 ones would sum in bfloat16: say so.
  const bool fallback =
      config.training_matmul_dtype == "bfloat16" && !lc::bfloat16ProductsAccumulateInFloat();
  PathResult r{path, fallback ? "float32 (bfloat16 asked)" : config.training_matmul_dtype, {}};
  lc::train(config, false, [&](const lc::TrainProgress& p) {
    if (p.step > warmup)
      r.steps.push_back(p.times);
  });
  std::filesystem::remove_all(config.out_dir);
  return r;
}

void print(const PathResult& r, bool tuned, int threads) {
  auto med = [&](double lc::StepTimes::*field) {
    std::vector<double> v;
    for (const auto& s : r.steps)
      v.push_back(s.*field);
    return median(v);
  };
  std::vector<double> total;
  for (const auto& s : r.steps)
    total.push_back(s.total());
  // OpenBLAS reads its spin timeout when it loads, so the row names what this process had.
  const char* timeout = std::getenv("OPENBLAS_THREAD_TIMEOUT");
  const std::string blas = timeout ? std::string("2^") + timeout : "default (2^28)";
  std::printf("| %s | %s | %s | %s | %d | %zu | **%.3f** | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
              r.path.c_str(), r.matmul_dtype.c_str(), tuned ? "tuned" : "glibc default",
              blas.c_str(), threads, r.steps.size(), median(total), med(&lc::StepTimes::data),
              med(&lc::StepTimes::forward), med(&lc::StepTimes::loss),
              med(&lc::StepTimes::backward), med(&lc::StepTimes::optimizer));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Training-step benchmark with a per-phase breakdown");
  std::string config_path, dataset, paths = "padded,packed", dtypes;
  long long steps = 40;
  int warmup = 5, threads = 2;
  bool no_tune = false;
  app.add_option("--config", config_path, "Training config YAML")->required();
  app.add_option("--dataset", dataset, "Data set folder (default: the config's)");
  app.add_option("--steps", steps, "Steps per path (default 40)");
  app.add_option("--warmup", warmup, "Steps not counted (default 5)");
  app.add_option("--paths", paths, "Comma-separated: padded, packed (default padded,packed)");
  app.add_option("--matmul-dtypes", dtypes,
                 "Comma-separated training_matmul_dtype values, each run after the other "
                 "(default: the config's)");
  app.add_option("--threads", threads, "libtorch threads (default 2)");
  app.add_flag("--no-tune-allocator", no_tune, "glibc's default malloc behaviour");
  CLI11_PARSE(app, argc, argv);
  try {
    lc::TrainConfig config = lc::TrainConfig::fromYaml(config_path);
    if (!dataset.empty())
      config.dataset = dataset;
    config.steps = steps;
    config.num_threads = threads;
    config.tune_allocator = !no_tune;
    std::printf(
        "| inputs | matmul | allocator | OpenBLAS spin | threads | steps timed | median s/step | "
        "data | forward | loss | backward | optimiser |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::stringstream dtype_list(dtypes.empty() ? config.training_matmul_dtype : dtypes);
    for (std::string dtype; std::getline(dtype_list, dtype, ',');) {
      config.training_matmul_dtype = dtype;
      config.validate();
      std::stringstream list(paths);
      for (std::string path; std::getline(list, path, ',');) {
        if (path != "packed" && path != "padded")
          throw std::invalid_argument("unknown path '" + path + "'");
        print(runPath(config, path, warmup), !no_tune, threads);
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_train: %s\n", e.what());
    return 2;
  }
  return 0;
}
