#include "networks.h"

namespace lidar_completion {

CompletionNetImpl::CompletionNetImpl(const NetworkConfig& config) : config_(config) {
  config_.validate();
  if (config_.architecture == "torchscript") throw ModelError("a TorchScript model has no native network");
  const auto& c = config_;
  e1a = register_module("e1a", torch::nn::Linear(3, c.encoder1_hidden));
  e1b = register_module("e1b", torch::nn::Linear(c.encoder1_hidden, c.encoder1_out));
  e2a = register_module("e2a", torch::nn::Linear(2 * c.encoder1_out, c.encoder2_hidden));
  e2b = register_module("e2b", torch::nn::Linear(c.encoder2_hidden, c.global_features));
  const bool folding_only = c.architecture == "foldingnet";
  if (!folding_only) {
    c1 = register_module("c1", torch::nn::Linear(c.global_features, c.coarse_hidden));
    c2 = register_module("c2", torch::nn::Linear(c.coarse_hidden, c.coarse_hidden));
    c3 = register_module("c3", torch::nn::Linear(c.coarse_hidden, 3 * c.coarse_points));
  }
  f1_grid = register_module("f1_grid", torch::nn::Linear(2, c.fold_hidden));
  if (!folding_only) f1_point = register_module("f1_point", torch::nn::Linear(torch::nn::LinearOptions(3, c.fold_hidden).bias(false)));
  f1_global = register_module("f1_global", torch::nn::Linear(torch::nn::LinearOptions(c.global_features, c.fold_hidden).bias(false)));
  f2 = register_module("f2", torch::nn::Linear(c.fold_hidden, c.fold_hidden));
  f3 = register_module("f3", torch::nn::Linear(c.fold_hidden, 3));
  if (folding_only) {
    g1_point = register_module("g1_point", torch::nn::Linear(3, c.fold_hidden));
    g1_global = register_module("g1_global", torch::nn::Linear(torch::nn::LinearOptions(c.global_features, c.fold_hidden).bias(false)));
    g2 = register_module("g2", torch::nn::Linear(c.fold_hidden, c.fold_hidden));
    g3 = register_module("g3", torch::nn::Linear(c.fold_hidden, 3));
  }
  const auto side = torch::linspace(-c.grid_scale, c.grid_scale, c.grid_size);
  const auto mesh = torch::meshgrid({side, side}, "ij");
  grid_ = register_buffer("grid", torch::stack({mesh[0].reshape(-1), mesh[1].reshape(-1)}, 1));
}

std::int64_t CompletionNetImpl::parameterCount() const {
  std::int64_t n = 0;
  for (const auto& p : parameters()) n += p.numel();
  return n;
}

torch::Tensor CompletionNetImpl::encode(const torch::Tensor& points, const torch::Tensor& lengths) {
  // Points as rows of large matrix products: [B*N, C] x [C, D].
  torch::Tensor mask;  // [B, N, 1] true on real points; undefined when every point is real
  if (lengths.defined()) {
    mask = (torch::arange(points.size(1), lengths.options()).unsqueeze(0) < lengths.unsqueeze(1)).unsqueeze(-1);
  }
  auto maxPool = [&](const torch::Tensor& f) {
    return std::get<0>((mask.defined() ? f.masked_fill(~mask, -std::numeric_limits<float>::infinity()) : f).max(1));
  };
  const torch::Tensor f1 = e1b(torch::relu(e1a(points)));             // [B, N, C1]
  const torch::Tensor g1 = maxPool(f1);                               // [B, C1]
  const torch::Tensor f2 = e2b(torch::relu(e2a(torch::cat({f1, g1.unsqueeze(1).expand_as(f1)}, -1))));
  return maxPool(f2);                                                 // [B, G]
}

torch::Tensor CompletionNetImpl::foldTail(const torch::Tensor& hidden, torch::nn::Linear& second, torch::nn::Linear& third) {
  return third(torch::relu(second(torch::relu(hidden))));
}

NetworkOutput CompletionNetImpl::forward(const torch::Tensor& points, const torch::Tensor& lengths) {
  TORCH_CHECK(points.dim() == 3 && points.size(2) == 3, "points must be [B, N, 3], got ", points.sizes());
  TORCH_CHECK(points.size(1) >= 1, "points: need at least one point");
  const auto& c = config_;
  const std::int64_t batch = points.size(0), s2 = grid_.size(0);
  const torch::Tensor global = encode(points, lengths);                // [B, G]
  const torch::Tensor grid_part = f1_grid(grid_);                      // [S2, H], input-independent
  const torch::Tensor global_part = f1_global(global);                 // [B, H], once per object
  NetworkOutput out;
  if (c.architecture == "foldingnet") {
    const torch::Tensor h1 = grid_part.unsqueeze(0) + global_part.unsqueeze(1);      // [B, S2, H]
    out.coarse = foldTail(h1, f2, f3);                                                // [B, S2, 3]
    const torch::Tensor h2 = g1_point(out.coarse) + g1_global(global).unsqueeze(1);
    out.fine = foldTail(h2, g2, g3);
    return out;
  }
  out.coarse = c3(torch::relu(c2(torch::relu(c1(global))))).view({batch, c.coarse_points, 3});
  const torch::Tensor point_part = f1_point(out.coarse);                             // [B, M, H]
  const torch::Tensor hidden = point_part.unsqueeze(2) + grid_part.view({1, 1, s2, -1}) +
                               global_part.view({batch, 1, 1, -1});                  // [B, M, S2, H]
  const torch::Tensor offsets = foldTail(hidden, f2, f3);                             // [B, M, S2, 3]
  out.fine = (offsets + out.coarse.unsqueeze(2)).reshape({batch, c.coarse_points * s2, 3});
  return out;
}

}  // namespace lidar_completion
