// bfloat16 against float32 matrix products on this CPU (not a test; docs/BENCHMARKS.md,
// "bfloat16 products on an AVX2 CPU"): the relative error against float64 and the time of one
// [128, K] x [K, 128] product, both operands row-major (the layout of a weight gradient), for
// reduction lengths K, one thread. Prints whether the trainer would use bfloat16 here.
#include <torch/torch.h>

#include <chrono>
#include <cstdio>

#include "lidar_completion/model/networks.h"

namespace {

double relativeError(const torch::Tensor& product, const torch::Tensor& exact) {
  return ((product.to(torch::kDouble) - exact).norm() / exact.norm()).item<double>();
}

template <typename F>
double milliseconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main() {
  at::set_num_threads(1);
  torch::manual_seed(1);
  std::printf("bfloat16ProductsAccumulateInFloat: %s\n",
              lidar_completion::bfloat16ProductsAccumulateInFloat() ? "yes" : "no");
  std::printf("%8s %14s %14s %10s %10s %8s\n", "K", "bf16 error", "f32 error", "bf16 ms", "f32 ms",
              "ratio");
  for (const std::int64_t k : {256, 4096, 32768}) {
    const torch::Tensor a = torch::randn({128, k}), b = torch::randn({k, 128});
    const torch::Tensor exact = torch::mm(a.to(torch::kDouble), b.to(torch::kDouble));
    const torch::Tensor a16 = a.to(torch::kBFloat16), b16 = b.to(torch::kBFloat16);
    torch::Tensor low, full;
    double t16 = 1e30, t32 = 1e30;
    for (int repeat = 0; repeat < 5; ++repeat) {  // best of 5
      t16 = std::min(t16, milliseconds([&] { low = torch::mm(a16, b16); }));
      t32 = std::min(t32, milliseconds([&] { full = torch::mm(a, b); }));
    }
    std::printf("%8lld %14.5f %14.5f %10.2f %10.2f %8.1f\n", static_cast<long long>(k),
                relativeError(low, exact), relativeError(full, exact), t16, t32, t16 / t32);
  }
  return 0;
}
