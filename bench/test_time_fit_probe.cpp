// Experiment probe (session 24; docs/results/s24/test_time_fit_rule.md): how much would fitting the
// global feature at test time gain? oracle: the global feature fitted to the whole truth (an upper
// bound of what the decoder can represent); partial: fitted to the input and its mirror image only
// (what a test time can do).
#include <torch/torch.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/sampling.h"
#include "lidar_completion/core/surface_projection.h"
#include "lidar_completion/losses/chamfer_torch.h"
#include "lidar_completion/model/network_io.h"
#include "lidar_completion/model/networks.h"
#include "lidar_completion/sim/dataset.h"
#include "lidar_completion/tensor/cloud_tensor.h"

namespace lc = lidar_completion;

namespace {

torch::Tensor meanDistance(const lc::NearestPairs& p, bool reverse) {
  const torch::Tensor sq = reverse ? p.gt_to_pred_squared : p.pred_to_gt_squared;
  return sq.sqrt().mean();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"test-time fitting probe"};
  std::string model, data, split = "val", mode = "partial", csv;
  int limit = 64, steps = 30, stride = 1;
  double lr = 1e-2, lambda = 0.0, reverse_weight = 0.0;
  app.add_option("--model", model)->required();
  app.add_option("--data", data)->required();
  app.add_option("--split", split);
  app.add_option("--mode", mode);
  app.add_option("--limit", limit);
  app.add_option("--stride", stride);
  app.add_option("--steps", steps);
  app.add_option("--lr", lr);
  app.add_option("--lambda", lambda);
  app.add_option("--reverse-weight", reverse_weight);
  app.add_option("--csv", csv);
  CLI11_PARSE(app, argc, argv);
  torch::manual_seed(1);
  at::set_num_threads(1);
  lc::ModelManifest manifest;
  lc::CompletionNet net = lc::loadNetwork(model, manifest);
  net->eval();
  for (auto& p : net->parameters())
    p.requires_grad_(false);
  const auto reader = lc::DatasetReader::open(data, split, lc::CompleteSurface::kVisible);
  std::FILE* out = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (out)
    std::fprintf(out, "i,mesh,points,base_cd,base_proj_cd,fit_cd,fit_proj_cd,base_f1,fit_f1\n");
  lc::SurfaceProjectionConfig projection;
  projection.radius = 0.05;
  double sum_base = 0, sum_fit = 0, sum_base_p = 0, sum_fit_p = 0;
  int n = 0;
  for (std::size_t i = 0; i < reader.samples().size() && n < limit; i += stride) {
    const lc::PointCloud partial = reader.partial(i), truth = reader.complete(i);
    const torch::Tensor input =
        lc::cloudToTensor(lc::fixedSubset(partial, 2048), true).squeeze(0);  // [N, 3]
    const torch::Tensor lengths = torch::tensor({input.size(0)}, torch::kLong);
    lc::Encoding enc = net->encodePacked(input, lengths);
    enc.global = enc.global.detach();
    enc.point_features = enc.point_features.detach();
    const torch::Tensor g0 = enc.global.clone();
    const torch::Tensor base = net->decodePacked(enc, input, lengths).fine.detach();
    torch::Tensor target;
    if (mode == "oracle") {
      target = lc::cloudToTensor(lc::fixedSubset(truth, 4096), true);  // [1, M, 3]
    } else {
      const torch::Tensor flip = torch::tensor({1.0f, 1.0f, -1.0f});
      target = torch::cat({input, input * flip}, 0).unsqueeze(0);
    }
    torch::Tensor g = g0.clone().requires_grad_(true);
    torch::optim::Adam opt({g}, torch::optim::AdamOptions(lr));
    for (int s = 0; s < steps; ++s) {
      lc::Encoding e{g, enc.point_features};
      const torch::Tensor fine = net->decodePacked(e, input, lengths).fine;
      lc::ChamferOptions options;
      options.both_directions = mode == "oracle" || reverse_weight > 0;
      const lc::NearestPairs pairs = lc::nearestPairs(target, fine, options);
      torch::Tensor loss = meanDistance(pairs, false);
      if (mode == "oracle")
        loss = loss + meanDistance(pairs, true);
      else if (reverse_weight > 0)
        loss = loss + reverse_weight * meanDistance(pairs, true);
      if (lambda > 0)
        loss = loss + lambda * (g - g0).pow(2).sum() / g0.pow(2).sum();
      opt.zero_grad();
      loss.backward();
      opt.step();
    }
    torch::Tensor fitted;
    {
      torch::NoGradGuard no_grad;
      lc::Encoding e{g.detach(), enc.point_features};
      fitted = net->decodePacked(e, input, lengths).fine;
    }
    const lc::PointCloud base_cloud = lc::tensorToCloud(base),
                         fit_cloud = lc::tensorToCloud(fitted);
    const auto mb = lc::chamferMetrics(base_cloud, truth),
               mf = lc::chamferMetrics(fit_cloud, truth);
    const auto mbp =
        lc::chamferMetrics(lc::projectOntoMeasuredSurface(base_cloud, partial, projection), truth);
    const auto mfp =
        lc::chamferMetrics(lc::projectOntoMeasuredSurface(fit_cloud, partial, projection), truth);
    sum_base += mb.cd_l1;
    sum_fit += mf.cd_l1;
    sum_base_p += mbp.cd_l1;
    sum_fit_p += mfp.cd_l1;
    ++n;
    if (out)
      std::fprintf(out, "%zu,%s,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", i,
                   reader.samples()[i].mesh_id.c_str(), partial.size(), mb.cd_l1 * 1e3,
                   mbp.cd_l1 * 1e3, mf.cd_l1 * 1e3, mfp.cd_l1 * 1e3, mbp.f_score, mfp.f_score);
  }
  if (out)
    std::fclose(out);
  std::printf("n %d base %.3f fit %.3f | projected base %.3f fit %.3f\n", n, sum_base / n * 1e3,
              sum_fit / n * 1e3, sum_base_p / n * 1e3, sum_fit_p / n * 1e3);
  return 0;
}
