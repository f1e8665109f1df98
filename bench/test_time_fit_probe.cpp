// Experiment probe (session 24; docs/results/s24/test_time_fit_rule.md): how much would fitting the
// global feature at test time gain? oracle: the global feature fitted to the whole truth (an upper
// bound of what the decoder can represent); partial: fitted to the input and its mirror image only
// (what a test time can do). Session 37 adds the wheels' band (core/metrics.h lowBandTop): the
// precision of the output's band points, with and without the fit, and --min-low-input to keep
// only the views whose input covers that share of the truth's band (the evaluator's dense views).
#include <torch/torch.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <limits>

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

struct FitOptions {
  std::string mode = "partial";  ///< oracle: the whole truth; partial: the input and its mirror
  int steps = 30;
  double lr = 1e-2;
  double anchor = 0.0;          ///< lambda of |g - g0|^2 / |g0|^2
  double reverse_weight = 0.0;  ///< partial: weight of the completion -> target term
};

torch::Tensor meanDistance(const lc::NearestPairs& p, bool reverse) {
  const torch::Tensor sq = reverse ? p.gt_to_pred_squared : p.pred_to_gt_squared;
  return sq.sqrt().mean();
}

/// What the global feature is fitted to: [1, M, 3].
torch::Tensor fitTarget(const FitOptions& o, const torch::Tensor& input,
                        const lc::PointCloud& truth) {
  if (o.mode == "oracle")
    return lc::cloudToTensor(lc::fixedSubset(truth, 4096), true);
  const torch::Tensor flip = torch::tensor({1.0f, 1.0f, -1.0f});  // canonical z is lateral
  return torch::cat({input, input * flip}, 0).unsqueeze(0);
}

/// The completion [1, K, 3] after fitting the global feature of `enc` to `target` by Adam; the
/// weights and the per-point features stay fixed.
torch::Tensor fitGlobalFeature(lc::CompletionNet& net, const lc::Encoding& enc,
                               const torch::Tensor& input, const torch::Tensor& lengths,
                               const torch::Tensor& target, const FitOptions& o) {
  const torch::Tensor g0 = enc.global;  // detached by the caller
  torch::Tensor g = g0.clone().requires_grad_(true);
  torch::optim::Adam adam({g}, torch::optim::AdamOptions(o.lr));
  lc::ChamferOptions chamfer;
  chamfer.both_directions = o.mode == "oracle" || o.reverse_weight > 0;
  const double reverse_weight = o.mode == "oracle" ? 1.0 : o.reverse_weight;
  for (int s = 0; s < o.steps; ++s) {
    const torch::Tensor fine = net->decodePacked({g, enc.point_features}, input, lengths).fine;
    const lc::NearestPairs pairs = lc::nearestPairs(target, fine, chamfer);
    torch::Tensor loss = meanDistance(pairs, false);
    if (chamfer.both_directions)
      loss = loss + reverse_weight * meanDistance(pairs, true);
    if (o.anchor > 0)
      loss = loss + o.anchor * (g - g0).pow(2).sum() / g0.pow(2).sum();
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  torch::NoGradGuard no_grad;
  return net->decodePacked({g.detach(), enc.point_features}, input, lengths).fine;
}

struct Scores {
  lc::ChamferMetrics raw, projected;
  double low_precision = 0;  ///< of the projected output's points in the truth's band
};

Scores score(const torch::Tensor& fine, const lc::PointCloud& partial,
             const lc::PointCloud& truth) {
  lc::SurfaceProjectionConfig projection;  // the node's default radius, 0.05
  const lc::PointCloud cloud = lc::tensorToCloud(fine);
  const lc::PointCloud projected = lc::projectOntoMeasuredSurface(cloud, partial, projection);
  return {lc::chamferMetrics(cloud, truth), lc::chamferMetrics(projected, truth),
          lc::lowBandPrecision(projected, truth)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"test-time fit of the global feature: a probe"};
  std::string model, data, split = "val", csv;
  int limit = 64, stride = 1;
  double min_low_input = 0;
  FitOptions o;
  app.add_option("--model", model)->required();
  app.add_option("--data", data)->required();
  app.add_option("--split", split);
  app.add_option("--mode", o.mode)->check(CLI::IsMember({"oracle", "partial"}));
  app.add_option("--limit", limit)->check(CLI::PositiveNumber);
  app.add_option("--stride", stride)->check(CLI::PositiveNumber);
  app.add_option("--steps", o.steps)->check(CLI::NonNegativeNumber);
  app.add_option("--lr", o.lr)->check(CLI::PositiveNumber);
  app.add_option("--lambda", o.anchor)->check(CLI::NonNegativeNumber);
  app.add_option("--reverse-weight", o.reverse_weight)->check(CLI::NonNegativeNumber);
  app.add_option("--csv", csv);
  app.add_option("--min-low-input", min_low_input)->check(CLI::Range(0.0, 1.0));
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
  if (!csv.empty() && !out) {
    std::fprintf(stderr, "cannot write %s\n", csv.c_str());
    return 1;
  }
  if (out)
    std::fprintf(out,
                 "i,mesh,points,base_cd,base_proj_cd,fit_cd,fit_proj_cd,base_f1,fit_f1,"
                 "low_recall_input,base_precision,fit_precision,base_low_precision,"
                 "fit_low_precision\n");
  double sum_base = 0, sum_fit = 0, sum_base_p = 0, sum_fit_p = 0;
  int n = 0;
  for (std::size_t i = 0; i < reader.samples().size() && n < limit; i += stride, ++n) {
    const lc::PointCloud partial = reader.partial(i), truth = reader.complete(i);
    const double low_input = lc::coverage(partial, lc::pointsBelow(truth, lc::lowBandTop(truth)));
    if (low_input < min_low_input) {
      --n;  // not counted against the limit
      continue;
    }
    const torch::Tensor input =
        lc::cloudToTensor(lc::fixedSubset(partial, 2048), true).squeeze(0);  // [N, 3]
    const torch::Tensor lengths = torch::tensor({input.size(0)}, torch::kLong);
    // The network's own encoding (encodeAndDecode's): a mirror encoder reads the mirror image too.
    lc::Encoding enc = manifest.network.mirror_encoder ? net->encodeWithMirror(input, lengths)
                                                       : net->encodePacked(input, lengths);
    enc = {enc.global.detach(), enc.point_features.detach()};
    const Scores base = score(net->decodePacked(enc, input, lengths).fine.detach(), partial, truth);
    const Scores fit = score(
        fitGlobalFeature(net, enc, input, lengths, fitTarget(o, input, truth), o), partial, truth);
    sum_base += base.raw.cd_l1;
    sum_fit += fit.raw.cd_l1;
    sum_base_p += base.projected.cd_l1;
    sum_fit_p += fit.projected.cd_l1;
    if (out)
      std::fprintf(out, "%zu,%s,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", i,
                   reader.samples()[i].mesh_id.c_str(), partial.size(), base.raw.cd_l1 * 1e3,
                   base.projected.cd_l1 * 1e3, fit.raw.cd_l1 * 1e3, fit.projected.cd_l1 * 1e3,
                   base.projected.f_score, fit.projected.f_score, low_input,
                   base.projected.precision, fit.projected.precision, base.low_precision,
                   fit.low_precision);
  }
  if (out)
    std::fclose(out);
  if (n == 0) {
    std::fprintf(stderr, "no views in %s (split %s)\n", data.c_str(), split.c_str());
    return 1;
  }
  std::printf("n %d base %.3f fit %.3f | projected base %.3f fit %.3f\n", n, sum_base / n * 1e3,
              sum_fit / n * 1e3, sum_base_p / n * 1e3, sum_fit_p / n * 1e3);
  return 0;
}
