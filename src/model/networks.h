#pragma once
// Completion networks in libtorch (private to the model and train layers: includes torch.h).
// Shapes: points [B, N, 3] float32 in the canonical frame, lengths int64 [B] (optional: real
// points per element of a padded batch); coarse [B, M, 3]; fine [B, K, 3].
#include <torch/torch.h>

#include "lidar_completion/model/manifest.h"

namespace lidar_completion {

struct NetworkOutput {
  torch::Tensor coarse;  ///< [B, M, 3] (foldingnet: the first folding, [B, K, 3])
  torch::Tensor fine;    ///< [B, K, 3]
};

class CompletionNetImpl : public torch::nn::Module {
 public:
  explicit CompletionNetImpl(const NetworkConfig& config);
  NetworkOutput forward(const torch::Tensor& points, const torch::Tensor& lengths = {});
  const NetworkConfig& config() const { return config_; }
  std::int64_t parameterCount() const;

 private:
  torch::Tensor encode(const torch::Tensor& points, const torch::Tensor& lengths);
  /// One folding MLP: hidden = relu(part_a + part_b + ...) computed by the caller, then
  /// relu(F2) and F3.
  torch::Tensor foldTail(const torch::Tensor& hidden, torch::nn::Linear& f2, torch::nn::Linear& f3);

  NetworkConfig config_;
  torch::nn::Linear e1a{nullptr}, e1b{nullptr}, e2a{nullptr}, e2b{nullptr};
  torch::nn::Linear c1{nullptr}, c2{nullptr}, c3{nullptr};
  // Folding 1: its first layer is split by input part (grid, coarse point, global feature), so
  // the global-feature product is computed once per object, not per output point.
  torch::nn::Linear f1_grid{nullptr}, f1_point{nullptr}, f1_global{nullptr}, f2{nullptr}, f3{nullptr};
  // Folding 2 (foldingnet only).
  torch::nn::Linear g1_point{nullptr}, g1_global{nullptr}, g2{nullptr}, g3{nullptr};
  torch::Tensor grid_;  // [S^2, 2], a buffer
};
TORCH_MODULE(CompletionNet);

}  // namespace lidar_completion
