#include "lidar_completion/model/networks.h"

#include <limits>

#include "lidar_completion/core/sampling.h"

namespace lidar_completion {
namespace {

torch::nn::Linear linear(int in, int out, bool bias = true) {
  return torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(bias));
}

/// Points [..., 3] mirrored across the car's length-up plane: canonical z (lateral) -> -z.
torch::Tensor mirrored(const torch::Tensor& points) {
  return points * torch::tensor({1.0f, 1.0f, -1.0f}, points.options());
}

/// The element of each packed row: int64 [P] for lengths [B] (element b repeated lengths[b] times).
torch::Tensor rowElements(const torch::Tensor& lengths) {
  return torch::repeat_interleave(torch::arange(lengths.size(0), lengths.options()), lengths);
}

/// points [N0, ..., 3] with z multiplied by sign [N0] (+1 or -1 per leading row), broadcast over
/// the dimensions between.
torch::Tensor withZScaled(const torch::Tensor& points, const torch::Tensor& sign) {
  torch::Tensor s = sign.to(points.scalar_type());
  while (s.dim() < points.dim() - 1)
    s = s.unsqueeze(-1);
  const torch::Tensor one = torch::ones_like(s);
  return points * torch::stack({one, one, s}, -1);
}

/// Per element, `count` rows of the packed points chosen by farthest point sampling (all rows,
/// repeated cyclically, when the element has fewer): int64 [B * count] indices into packed.
torch::Tensor farthestSeedRows(const torch::Tensor& packed, const torch::Tensor& lengths,
                               int count) {
  const torch::Tensor points = packed.detach().to(torch::kFloat).contiguous();
  const torch::Tensor n = lengths.to(torch::kLong).contiguous();
  const std::int64_t batch = n.size(0);
  torch::Tensor rows = torch::empty({batch * count}, torch::kLong);
  std::int64_t* out = rows.data_ptr<std::int64_t>();
  const std::int64_t* len = n.data_ptr<std::int64_t>();
  std::int64_t offset = 0;
  for (std::int64_t b = 0; b < batch; ++b) {
    const CloudView<float> cloud{points.data_ptr<float>() + 3 * offset,
                                 static_cast<std::size_t>(len[b])};
    const std::size_t take = std::min<std::size_t>(cloud.size, static_cast<std::size_t>(count));
    const std::vector<std::int64_t> chosen = farthestPointSample(cloud, take, 0);
    for (int s = 0; s < count; ++s)
      out[b * count + s] = offset + chosen[static_cast<std::size_t>(s) % take];
    offset += len[b];
  }
  return rows;
}

/// The row count a bfloat16 product is padded to. oneDNN JIT-compiles a kernel per matrix
/// shape, and packed encoder inputs change their row count every step: padded up to a multiple
/// of max(256, 2^floor(log2 rows) / 8), at most 12.5% more rows, the shapes recur (8 per
/// octave) and its kernel cache hits. (docs/BENCHMARKS.md)
std::int64_t recurringRowCount(std::int64_t rows) {
  const int octave = 63 - __builtin_clzll(static_cast<std::uint64_t>(rows));  // 2^octave <= rows
  const std::int64_t granule =
      std::max<std::int64_t>(256, std::int64_t{1} << std::max(0, octave - 3));
  return (rows + granule - 1) / granule * granule;
}

// box_input: the proportions are centred on a typical car's and scaled to about unit spread
// (the meshes' widths and heights over length lie in 0.23-0.48) before the first layer.
constexpr int kBoxHidden = 64;
constexpr double kBoxCentre = 0.38, kBoxSpread = 0.05;

}  // namespace

torch::Tensor packPoints(const torch::Tensor& points, const torch::Tensor& lengths) {
  if (!lengths.defined())
    return points.reshape({-1, 3});
  const torch::Tensor mask =
      torch::arange(points.size(1), lengths.options()).unsqueeze(0) < lengths.unsqueeze(1);
  return points.index({mask});  // [P, 3], element by element, in point order
}

CompletionNetImpl::CompletionNetImpl(const NetworkConfig& config) : config_(config) {
  config_.validate();
  if (config_.architecture == "torchscript")
    throw ModelError("a TorchScript model has no native network");
  const auto& c = config_;
  e1a = register_module("e1a", linear(3, c.encoder1_hidden));
  e1b = register_module("e1b", linear(c.encoder1_hidden, c.encoder1_out));
  e2a = register_module("e2a", linear(2 * c.encoder1_out, c.encoder2_hidden));
  e2b = register_module("e2b", linear(c.encoder2_hidden, c.global_features));
  const bool folding_only = c.architecture == "foldingnet";
  if (!folding_only) {
    c1 = register_module("c1", linear(c.global_features, c.coarse_hidden));
    c2 = register_module("c2", linear(c.coarse_hidden, c.coarse_hidden));
    c3 = register_module("c3", linear(c.coarse_hidden, 3 * c.coarse_points));
  }
  f1_grid = register_module("f1_grid", linear(2, c.fold_hidden));
  if (!folding_only)
    f1_point = register_module("f1_point", linear(3, c.fold_hidden, false));
  f1_global = register_module("f1_global", linear(c.global_features, c.fold_hidden, false));
  f2 = register_module("f2", linear(c.fold_hidden, c.fold_hidden));
  f3 = register_module("f3", linear(c.fold_hidden, 3));
  if (folding_only) {
    g1_point = register_module("g1_point", linear(3, c.fold_hidden));
    g1_global = register_module("g1_global", linear(c.global_features, c.fold_hidden, false));
    g2 = register_module("g2", linear(c.fold_hidden, c.fold_hidden));
    g3 = register_module("g3", linear(c.fold_hidden, 3));
  }
  if (c.architecture == "seeded") {
    f1_local = register_module("f1_local", linear(c.global_features, c.fold_hidden, false));
    seed_kind_ = register_parameter("seed_kind", torch::zeros({3, c.fold_hidden}));
  }
  if (c.architecture == "seeded" && c.refine_neighbors > 0) {
    r1 = register_module("r1", linear(3, c.refine_hidden / 2));
    r2 = register_module("r2", linear(c.refine_hidden / 2, c.refine_hidden));
    r3_local = register_module("r3_local", linear(c.refine_hidden, c.refine_hidden));
    r3_global = register_module("r3_global", linear(c.global_features, c.refine_hidden, false));
    r4 = register_module("r4", linear(c.refine_hidden, 3));
    // Start as the identity: the refinement learns offsets from zero.
    torch::NoGradGuard no_grad;
    r4->weight.zero_();
    r4->bias.zero_();
  }
  if (c.box_input) {
    b1 = register_module("b1", linear(2, kBoxHidden));
    b2 = register_module("b2", linear(kBoxHidden, c.global_features));
    // Start as the network without the box: the term grows from zero.
    torch::NoGradGuard no_grad;
    b2->weight.zero_();
    b2->bias.zero_();
  }
  const auto side = torch::linspace(-c.grid_scale, c.grid_scale, c.grid_size);
  const auto mesh = torch::meshgrid({side, side}, "ij");
  grid_ = register_buffer("grid", torch::stack({mesh[0].reshape(-1), mesh[1].reshape(-1)}, 1));
}

std::int64_t CompletionNetImpl::parameterCount() const {
  std::int64_t n = 0;
  for (const auto& p : parameters())
    n += p.numel();
  return n;
}

Encoding CompletionNetImpl::encodePacked(const torch::Tensor& packed,
                                         const torch::Tensor& lengths) {
  // Every real point is a row of a large matrix product [P, C] x [C, D]; no padding.
  const torch::Tensor segment = rowElements(lengths);
  const torch::Tensor f1 = project(e1b, torch::relu(e1a(packed)));  // [P, C1]
  const torch::Tensor g1 = segmentMax(f1, lengths);                 // [B, C1]
  const torch::Tensor f2 =
      project(e2b, torch::relu(project(e2a, torch::cat({f1, g1.index_select(0, segment)}, -1))));
  return {segmentMax(f2, lengths).to(torch::kFloat), f2};  // [B, G], [P, G]
}

Encoding CompletionNetImpl::encodeWithMirror(const torch::Tensor& packed,
                                             const torch::Tensor& lengths) {
  // Element b's rows, then their mirror images: each element stays one contiguous segment.
  const std::int64_t rows = packed.size(0);
  const torch::Tensor offsets = lengths.cumsum(0) - lengths;  // [B]
  const torch::Tensor element = rowElements(lengths);
  const torch::Tensor own_rows = torch::arange(rows, lengths.options()) +
                                 offsets.index_select(0, element);  // in the doubled packing
  const torch::Tensor mirror_rows = own_rows + lengths.index_select(0, element);
  torch::Tensor doubled = torch::empty({2 * rows, 3}, packed.options());
  doubled.index_copy_(0, own_rows, packed.detach());
  doubled.index_copy_(0, mirror_rows, mirrored(packed.detach()));
  Encoding encoding = encodePacked(doubled, lengths * 2);
  encoding.point_features = encoding.point_features.index_select(0, own_rows);
  return encoding;
}

torch::Tensor CompletionNetImpl::encodePadded(const torch::Tensor& points,
                                              const torch::Tensor& lengths) {
  torch::Tensor mask;  // [B, N, 1] true on real points; undefined when every point is real
  if (lengths.defined()) {
    mask = (torch::arange(points.size(1), lengths.options()).unsqueeze(0) < lengths.unsqueeze(1))
               .unsqueeze(-1);
  }
  auto maxPool = [&](const torch::Tensor& f) {
    return std::get<0>(
        (mask.defined() ? f.masked_fill(~mask, -std::numeric_limits<float>::infinity()) : f)
            .max(1));
  };
  const torch::Tensor f1 = e1b(torch::relu(e1a(points)));  // [B, N, C1]
  const torch::Tensor g1 = maxPool(f1);                    // [B, C1]
  const torch::Tensor f2 =
      e2b(torch::relu(e2a(torch::cat({f1, g1.unsqueeze(1).expand_as(f1)}, -1))));
  return maxPool(f2);  // [B, G]
}

torch::Tensor CompletionNetImpl::foldTail(const torch::Tensor& hidden, torch::nn::Linear& second,
                                          torch::nn::Linear& third) {
  return project(third, torch::relu(project(second, torch::relu(hidden)))).to(torch::kFloat);
}

bool bfloat16ProductsAccumulateInFloat() {
  static const bool accumulates_in_float = [] {
    torch::NoGradGuard no_grad;
    // Fixed values in [0, 1), no random draw; large enough for libtorch to route the product
    // as the network's (oneDNN where it can). Rounding the inputs alone costs ~0.3%; a
    // bfloat16 running sum stalls and loses most of it (a sum of ones in blocks would not).
    const torch::Tensor a =
        (torch::arange(64 * 8192, torch::kLong) * 7919 % 1000).to(torch::kFloat).view({64, 8192}) /
        1000.0;
    // Both operands row-major ([64, K] x [K, 64]): the layout whose fallback sums in bfloat16
    // (with the second operand transposed the fallback sums in float32).
    const torch::Tensor b = a.t().contiguous();
    const torch::Tensor exact = torch::mm(a, b);
    const torch::Tensor low = torch::mm(a.to(torch::kBFloat16), b.to(torch::kBFloat16));
    return ((low.to(torch::kFloat) - exact).norm() / exact.norm()).item<double>() < 0.01;
  }();
  return accumulates_in_float;
}

void CompletionNetImpl::setTrainingMatmulDtype(torch::ScalarType dtype) {
  TORCH_CHECK(dtype == torch::kFloat || dtype == torch::kBFloat16,
              "training matmul dtype must be float32 or bfloat16");
  training_matmul_dtype_ = dtype;
}

torch::ScalarType CompletionNetImpl::matmulDtype() const {
  return is_training() ? training_matmul_dtype_ : torch::kFloat;
}

torch::Tensor CompletionNetImpl::lowered(const torch::Tensor& x) const {
  return x.to(matmulDtype());
}

torch::Tensor CompletionNetImpl::project(torch::nn::Linear& layer, const torch::Tensor& x) const {
  const torch::ScalarType dtype = matmulDtype();
  if (dtype == torch::kFloat)
    return layer(x);
  const std::int64_t rows = std::max<std::int64_t>(1, x.numel() / x.size(-1));
  const std::int64_t padded = recurringRowCount(rows);
  torch::Tensor flat = x.reshape({rows, x.size(-1)}).to(dtype);
  if (padded != rows)
    flat = torch::constant_pad_nd(flat, {0, 0, 0, padded - rows});
  const torch::Tensor bias = layer->bias.defined() ? layer->bias.to(dtype) : torch::Tensor();
  std::vector<std::int64_t> shape = x.sizes().vec();
  shape.back() = layer->weight.size(0);
  return torch::linear(flat, layer->weight.to(dtype), bias).narrow(0, 0, rows).view(shape);
}

NetworkOutput CompletionNetImpl::forward(const torch::Tensor& points, const torch::Tensor& lengths,
                                         const torch::Tensor& box) {
  TORCH_CHECK(points.dim() == 3 && points.size(2) == 3, "points must be [B, N, 3], got ",
              points.sizes());
  TORCH_CHECK(points.size(1) >= 1, "points: need at least one point");
  const torch::Tensor n = lengths.defined()
                              ? lengths.to(torch::kLong)
                              : torch::full({points.size(0)}, points.size(1), torch::kLong);
  return forwardPacked(packPoints(points, lengths.defined() ? n : torch::Tensor()), n, box);
}

torch::Tensor CompletionNetImpl::boxFeature(const torch::Tensor& box) {
  return b2(torch::relu(b1((box.to(torch::kFloat) - kBoxCentre) / kBoxSpread)));  // [B, G]
}

NetworkOutput CompletionNetImpl::forwardPacked(const torch::Tensor& packed,
                                               const torch::Tensor& lengths,
                                               const torch::Tensor& box) {
  TORCH_CHECK(packed.dim() == 2 && packed.size(1) == 3, "packed points must be [P, 3], got ",
              packed.sizes());
  TORCH_CHECK(lengths.dim() == 1 && lengths.size(0) >= 1, "lengths must be [B] with B >= 1");
  TORCH_CHECK(lengths.min().item<std::int64_t>() >= 1, "every element needs at least one point");
  TORCH_CHECK(lengths.sum().item<std::int64_t>() == packed.size(0),
              "lengths must sum to the packed rows");
  if (!config_.canonical_side)
    return encodeAndDecode(packed, lengths, box);
  // Each element mirrored, where needed, so that its points lie mostly at z < 0; its completion
  // mirrored back. The flips are constants of the input (no gradient through them).
  const torch::Tensor segment = rowElements(lengths);
  const torch::Tensor z_sum =
      torch::zeros({lengths.size(0)}, packed.options()).index_add(0, segment, packed.select(1, 2));
  const torch::Tensor flips =
      torch::where(z_sum > 0, -1.0, 1.0).to(packed.scalar_type()).detach();  // [B]
  NetworkOutput out =
      encodeAndDecode(withZScaled(packed, flips.index_select(0, segment)), lengths, box);
  out.coarse = withZScaled(out.coarse, flips);
  out.fine = withZScaled(out.fine, flips);
  return out;
}

NetworkOutput CompletionNetImpl::encodeAndDecode(const torch::Tensor& packed,
                                                 const torch::Tensor& lengths,
                                                 const torch::Tensor& box) {
  Encoding encoding =
      config_.mirror_encoder ? encodeWithMirror(packed, lengths) : encodePacked(packed, lengths);
  if (config_.box_input) {
    TORCH_CHECK(
        box.defined() && box.dim() == 2 && box.size(0) == lengths.size(0) && box.size(1) == 2,
        "a box_input network needs the box proportions [B, 2] (width, height over "
        "length) for B = ",
        lengths.size(0));
    encoding.global = encoding.global + boxFeature(box);
  }
  return decodePacked(encoding, packed, lengths);
}

NetworkOutput CompletionNetImpl::decodePacked(const Encoding& encoding, const torch::Tensor& packed,
                                              const torch::Tensor& lengths) {
  if (config_.architecture == "foldingnet")
    return decodeFolding(encoding);
  const std::int64_t batch = lengths.size(0), s2 = grid_.size(0);
  const auto [seed_points, seed_part] = seeds(encoding, packed, lengths);  // [B, M, 3], [B, M, H]
  const torch::Tensor grid_part = f1_grid(grid_);                // [S2, H], input-independent
  const torch::Tensor global_part = f1_global(encoding.global);  // [B, H], once per object
  torch::Tensor per_seed = f1_point(seed_points) + global_part.unsqueeze(1);  // [B, M, H]
  if (seed_part.defined())
    per_seed = per_seed + seed_part;
  const std::int64_t m = seed_points.size(1);
  const torch::Tensor hidden =
      lowered(per_seed).unsqueeze(2) + lowered(grid_part).view({1, 1, s2, -1});  // [B, M, S2, H]
  const torch::Tensor offsets = foldTail(hidden, f2, f3);                        // [B, M, S2, 3]
  NetworkOutput out;
  out.coarse = seed_points;
  out.fine = (offsets + seed_points.unsqueeze(2)).reshape({batch, m * s2, 3});
  if (!r1.is_empty())
    out.fine = refine(out.fine, encoding, packed, lengths);
  return out;
}

torch::Tensor CompletionNetImpl::refine(const torch::Tensor& fine, const Encoding& encoding,
                                        const torch::Tensor& packed, const torch::Tensor& lengths) {
  // Per element: the k nearest input points of every output point (no gradient through the
  // choice), fewer real points than k repeated; then their positions relative to the point.
  const std::int64_t batch = fine.size(0), k_max = config_.refine_neighbors;
  const torch::Tensor n = lengths.to(torch::kLong).contiguous();
  std::vector<torch::Tensor> rows;
  std::int64_t offset = 0;
  {
    torch::NoGradGuard no_grad;
    for (std::int64_t b = 0; b < batch; ++b) {
      const std::int64_t nb = n[b].item<std::int64_t>();
      const torch::Tensor input = packed.narrow(0, offset, nb);
      const std::int64_t k = std::min(k_max, nb);
      torch::Tensor idx =
          std::get<1>(torch::cdist(fine[b].detach(), input).topk(k, 1, false));  // [K, k]
      if (k < k_max)
        idx = idx.repeat({1, (k_max + k - 1) / k}).narrow(1, 0, k_max);
      rows.push_back(idx + offset);
      offset += nb;
    }
  }
  const torch::Tensor idx = torch::stack(rows, 0);  // [B, K, k]
  const torch::Tensor neighbours =
      packed.index_select(0, idx.reshape(-1)).view({batch, fine.size(1), k_max, 3});
  const torch::Tensor rel = neighbours - fine.unsqueeze(2);                  // [B, K, k, 3]
  const torch::Tensor local = std::get<0>(r2(torch::relu(r1(rel))).max(2));  // [B, K, R]
  const torch::Tensor hidden =
      torch::relu(r3_local(torch::relu(local)) + r3_global(encoding.global).unsqueeze(1));
  return fine + r4(hidden);
}

std::pair<torch::Tensor, torch::Tensor> CompletionNetImpl::seeds(const Encoding& encoding,
                                                                 const torch::Tensor& packed,
                                                                 const torch::Tensor& lengths) {
  const auto& c = config_;
  const std::int64_t batch = lengths.size(0);
  const torch::Tensor predicted =
      c3(torch::relu(c2(torch::relu(c1(encoding.global))))).view({batch, c.coarse_points, 3});
  if (c.architecture != "seeded")
    return {predicted, torch::Tensor()};
  // Observed seeds: farthest-point sampled input points with their encoder features.
  const torch::Tensor rows = farthestSeedRows(packed, lengths, c.input_seeds);
  const torch::Tensor observed =
      packed.index_select(0, rows).view({batch, c.input_seeds, 3}).detach();
  const torch::Tensor local =
      f1_local(encoding.point_features.index_select(0, rows).to(torch::kFloat))
          .view({batch, c.input_seeds, -1});
  std::vector<torch::Tensor> points{predicted, observed};
  std::vector<torch::Tensor> parts{seed_kind_[0].expand({batch, c.coarse_points, -1}),
                                   local + seed_kind_[1]};
  if (c.mirror_seeds) {
    points.push_back(mirrored(observed));
    parts.push_back(local + seed_kind_[2]);
  }
  return {torch::cat(points, 1), torch::cat(parts, 1)};
}

NetworkOutput CompletionNetImpl::decodeFolding(const Encoding& encoding) {
  const torch::Tensor grid_part = f1_grid(grid_);                // [S2, H]
  const torch::Tensor global_part = f1_global(encoding.global);  // [B, H]
  NetworkOutput out;
  const torch::Tensor h1 =
      lowered(grid_part).unsqueeze(0) + lowered(global_part).unsqueeze(1);  // [B, S2, H]
  out.coarse = foldTail(h1, f2, f3);                                        // [B, S2, 3]
  const torch::Tensor h2 =
      lowered(g1_point(out.coarse)) + lowered(g1_global(encoding.global)).unsqueeze(1);
  out.fine = foldTail(h2, g2, g3);
  return out;
}

}  // namespace lidar_completion
