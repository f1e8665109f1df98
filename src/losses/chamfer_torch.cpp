#include "lidar_completion/losses/chamfer_torch.h"

#include <torch/torch.h>

#include <algorithm>
#include <string>

#include "lidar_completion/core/sampling.h"

namespace lidar_completion {
namespace {

void checkPoints(const at::Tensor& t, const char* what) {
  if (!t.defined())
    throw InvalidInput(std::string(what) + ": tensor is undefined");
  if (t.dim() != 3 || t.size(2) != 3) {
    throw InvalidInput(std::string(what) + ": expected shape [B, N, 3], got " +
                       c10::str(t.sizes()));
  }
  if (t.device().type() != c10::DeviceType::CPU) {
    throw InvalidInput(std::string(what) + ": expected a CPU tensor, got device " +
                       t.device().str());
  }
  if (t.scalar_type() != at::kFloat && t.scalar_type() != at::kDouble) {
    throw InvalidInput(std::string(what) + ": expected dtype float32 or float64, got " +
                       std::string(c10::toString(t.scalar_type())));
  }
}

/// Lengths as a vector, defaulting to `full` for every element; validated against [1, full].
std::vector<std::size_t> lengthsOf(const at::Tensor& lengths, std::int64_t batch, std::int64_t full,
                                   const char* what) {
  std::vector<std::size_t> result(static_cast<std::size_t>(batch), static_cast<std::size_t>(full));
  if (!lengths.defined())
    return result;
  if (lengths.dim() != 1 || lengths.size(0) != batch) {
    throw InvalidInput(std::string(what) + "_lengths: expected shape [" + std::to_string(batch) +
                       "], got " + c10::str(lengths.sizes()));
  }
  const at::Tensor l = lengths.to(at::kLong).contiguous();
  for (std::int64_t b = 0; b < batch; ++b) {
    const std::int64_t v = l[b].item<std::int64_t>();
    if (v < 1 || v > full) {
      throw InvalidInput(std::string(what) + "_lengths[" + std::to_string(b) + "] = " +
                         std::to_string(v) + " is outside [1, " + std::to_string(full) + "]");
    }
    result[static_cast<std::size_t>(b)] = static_cast<std::size_t>(v);
  }
  return result;
}

/// Packs the real rows of a padded [B, N, 3] batch into one contiguous [sum(lengths), 3] array.
template <typename Scalar>
std::vector<Scalar> pack(const at::Tensor& points, const std::vector<std::size_t>& lengths,
                         RaggedBatch<Scalar>& batch) {
  const std::int64_t n = points.size(1);
  const Scalar* data = points.data_ptr<Scalar>();
  std::vector<Scalar> packed;
  batch.offsets.assign(1, 0);
  for (std::size_t b = 0; b < lengths.size(); ++b) {
    const Scalar* element = data + static_cast<std::int64_t>(b) * n * 3;
    packed.insert(packed.end(), element, element + 3 * lengths[b]);
    batch.offsets.push_back(batch.offsets.back() + lengths[b]);
  }
  batch.xyz = packed.data();
  return packed;
}

at::Tensor maskFor(const std::vector<std::size_t>& lengths, std::int64_t full,
                   at::ScalarType dtype) {
  at::Tensor mask =
      torch::zeros({static_cast<std::int64_t>(lengths.size()), full}, torch::dtype(dtype));
  for (std::size_t b = 0; b < lengths.size(); ++b) {
    mask[static_cast<std::int64_t>(b)].narrow(0, 0, static_cast<std::int64_t>(lengths[b])).fill_(1);
  }
  return mask;
}

/// Scatters packed per-point search results back into padded [B, N] tensors.
template <typename Scalar>
void unpack(const std::vector<std::int64_t>& packed_index, const std::vector<std::size_t>& lengths,
            std::int64_t full, at::Tensor& index) {
  index = torch::zeros({static_cast<std::int64_t>(lengths.size()), full}, torch::kLong);
  std::int64_t* out = index.data_ptr<std::int64_t>();
  std::size_t offset = 0;
  for (std::size_t b = 0; b < lengths.size(); ++b) {
    std::copy(packed_index.begin() + static_cast<std::ptrdiff_t>(offset),
              packed_index.begin() + static_cast<std::ptrdiff_t>(offset + lengths[b]),
              out + static_cast<std::int64_t>(b) * full);
    offset += lengths[b];
  }
}

/// Squared distance from each point of `from` [B,N,3] to its partner to[b, index[b,n]], clamped
/// at kMinSquaredDistance and zero on padding. The distances are recomputed from the gathered
/// points in the forward pass, and the backward pass is the analytic gradient of that
/// recomputation: d/dfrom = 2 g (from - partner), d/dto[partner] = -2 g (from - partner), zero
/// where the clamp is active. Written as loops over contiguous memory because the equivalent
/// torch ops (gather with an expanded index, pow, a sum over a dimension of 3) cost ~8x more
/// here (measured: 16x16384 points, 15 ms vs 2 ms forward).
class PartnerSquaredDistance : public torch::autograd::Function<PartnerSquaredDistance> {
 public:
  static at::Tensor forward(torch::autograd::AutogradContext* ctx, const at::Tensor& from,
                            const at::Tensor& to, const at::Tensor& index, const at::Tensor& mask) {
    at::Tensor out = torch::empty({from.size(0), from.size(1)}, from.options());
    if (from.scalar_type() == at::kFloat) {
      run<float>(from, to, index, mask, out);
    } else {
      run<double>(from, to, index, mask, out);
    }
    ctx->save_for_backward({from, to, index, mask, out});
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const at::Tensor& from = saved[0];
    const at::Tensor& to = saved[1];
    const at::Tensor grad = grad_outputs[0].contiguous();
    at::Tensor grad_from = torch::zeros_like(from);
    at::Tensor grad_to = ctx->needs_input_grad(1) ? torch::zeros_like(to) : at::Tensor();
    if (from.scalar_type() == at::kFloat) {
      runBackward<float>(from, to, saved[2], saved[3], saved[4], grad, grad_from, grad_to);
    } else {
      runBackward<double>(from, to, saved[2], saved[3], saved[4], grad, grad_from, grad_to);
    }
    return {grad_from, grad_to, at::Tensor(), at::Tensor()};
  }

 private:
  template <typename Scalar>
  static void run(const at::Tensor& from, const at::Tensor& to, const at::Tensor& index,
                  const at::Tensor& mask, at::Tensor& out) {
    const std::int64_t batch = from.size(0), n = from.size(1), m = to.size(1);
    const Scalar* f = from.data_ptr<Scalar>();
    const Scalar* t = to.data_ptr<Scalar>();
    const std::int64_t* idx = index.data_ptr<std::int64_t>();
    const Scalar* valid = mask.data_ptr<Scalar>();
    Scalar* o = out.data_ptr<Scalar>();
    const auto min_squared = static_cast<Scalar>(kMinSquaredDistance);
    for (std::int64_t b = 0; b < batch; ++b) {
      for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t row = b * n + i;
        const Scalar* p = f + 3 * row;
        const Scalar* q = t + 3 * (b * m + idx[row]);
        const Scalar dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
        o[row] = std::max(dx * dx + dy * dy + dz * dz, min_squared) * valid[row];
      }
    }
  }

  template <typename Scalar>
  static void runBackward(const at::Tensor& from, const at::Tensor& to, const at::Tensor& index,
                          const at::Tensor& mask, const at::Tensor& out, const at::Tensor& grad,
                          at::Tensor& grad_from, at::Tensor& grad_to) {
    const std::int64_t batch = from.size(0), n = from.size(1), m = to.size(1);
    const Scalar* f = from.data_ptr<Scalar>();
    const Scalar* t = to.data_ptr<Scalar>();
    const std::int64_t* idx = index.data_ptr<std::int64_t>();
    const Scalar* valid = mask.data_ptr<Scalar>();
    const Scalar* o = out.data_ptr<Scalar>();
    const Scalar* g = grad.data_ptr<Scalar>();
    Scalar* gf = grad_from.data_ptr<Scalar>();
    Scalar* gt = grad_to.defined() ? grad_to.data_ptr<Scalar>() : nullptr;
    const auto min_squared = static_cast<Scalar>(kMinSquaredDistance);
    for (std::int64_t b = 0; b < batch; ++b) {
      for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t row = b * n + i;
        // The clamp passes no gradient below its bound (as torch's clamp_min does).
        if (valid[row] == 0 || o[row] <= min_squared)
          continue;
        const std::int64_t partner = b * m + idx[row];
        const Scalar scale = 2 * g[row] * valid[row];
        for (int c = 0; c < 3; ++c) {
          const Scalar d = scale * (f[3 * row + c] - t[3 * partner + c]);
          gf[3 * row + c] += d;
          if (gt)
            gt[3 * partner + c] -= d;
        }
      }
    }
  }
};

at::Tensor gatheredSquared(const at::Tensor& from, const at::Tensor& to, const at::Tensor& index,
                           const at::Tensor& mask) {
  return PartnerSquaredDistance::apply(from, to, index, mask);
}

template <typename Scalar>
void search(const at::Tensor& pred, const at::Tensor& gt, const std::vector<std::size_t>& pl,
            const std::vector<std::size_t>& gl, const ChamferOptions& options, at::Tensor& p2g,
            at::Tensor& g2p) {
  RaggedBatch<Scalar> xb, yb;
  const std::vector<Scalar> xs = pack<Scalar>(pred, pl, xb);
  const std::vector<Scalar> ys = pack<Scalar>(gt, gl, yb);
  requireFiniteNonEmpty<Scalar>({xs.data(), xs.size() / 3}, "prediction");
  requireFiniteNonEmpty<Scalar>({ys.data(), ys.size() / 3}, "ground truth");
  std::vector<std::int64_t> xi(xb.totalPoints()), yi(yb.totalPoints());
  std::vector<Scalar> xd(xb.totalPoints()), yd(yb.totalPoints());
  if (options.both_directions) {
    bidirectionalNearestNeighbors<Scalar>(xb, yb, {xi.data(), xd.data(), yi.data(), yd.data()},
                                          options.nearest_neighbor);
  } else {
    for (std::size_t b = 0; b < xb.batchSize(); ++b) {
      nearestNeighbors<Scalar>(xb.element(b), yb.element(b), xi.data() + xb.offsets[b],
                               xd.data() + xb.offsets[b], options.nearest_neighbor);
    }
  }
  unpack<Scalar>(xi, pl, pred.size(1), p2g);
  if (options.both_directions)
    unpack<Scalar>(yi, gl, gt.size(1), g2p);
}

}  // namespace

NearestPairs nearestPairs(const at::Tensor& pred_in, const at::Tensor& gt_in,
                          const ChamferOptions& options) {
  checkPoints(pred_in, "pred");
  checkPoints(gt_in, "gt");
  if (pred_in.size(0) != gt_in.size(0)) {
    throw InvalidInput("batch sizes differ: pred has " + std::to_string(pred_in.size(0)) +
                       ", gt has " + std::to_string(gt_in.size(0)));
  }
  if (pred_in.scalar_type() != gt_in.scalar_type()) {
    throw InvalidInput("pred and gt must have the same dtype");
  }
  if (pred_in.size(0) == 0)
    throw InvalidInput("empty batch (B = 0)");
  if (pred_in.size(1) == 0 || gt_in.size(1) == 0) {
    throw InvalidInput(std::string(pred_in.size(1) == 0 ? "pred" : "gt") + " has no points");
  }
  const at::Tensor pred = pred_in.contiguous();
  const at::Tensor gt = gt_in.contiguous();
  const std::int64_t batch = pred.size(0);
  const auto pl = lengthsOf(options.pred_lengths, batch, pred.size(1), "pred");
  const auto gl = lengthsOf(options.gt_lengths, batch, gt.size(1), "gt");

  NearestPairs pairs;
  {
    at::NoGradGuard no_grad;
    const at::Tensor pd = pred.detach(), gd = gt.detach();
    if (pred.scalar_type() == at::kFloat) {
      search<float>(pd, gd, pl, gl, options, pairs.pred_to_gt_index, pairs.gt_to_pred_index);
    } else {
      search<double>(pd, gd, pl, gl, options, pairs.pred_to_gt_index, pairs.gt_to_pred_index);
    }
    pairs.pred_mask = maskFor(pl, pred.size(1), pred.scalar_type());
    pairs.gt_mask = maskFor(gl, gt.size(1), gt.scalar_type());
    pairs.pred_counts = pairs.pred_mask.sum(1);
    pairs.gt_counts = pairs.gt_mask.sum(1);
  }
  pairs.pred_to_gt_squared = gatheredSquared(pred, gt, pairs.pred_to_gt_index, pairs.pred_mask);
  if (options.both_directions) {
    pairs.gt_to_pred_squared = gatheredSquared(gt, pred, pairs.gt_to_pred_index, pairs.gt_mask);
  }
  return pairs;
}

at::Tensor farthestPointSubset(const at::Tensor& points, std::int64_t count) {
  checkPoints(points, "points");
  if (count < 1 || count > points.size(1)) {
    throw InvalidInput("farthest point subset: asked for " + std::to_string(count) + " of " +
                       std::to_string(points.size(1)) + " points");
  }
  at::Tensor index = torch::empty({points.size(0), count}, torch::kLong);
  {
    const at::Tensor p = points.detach().to(torch::kDouble).contiguous();
    for (std::int64_t b = 0; b < points.size(0); ++b) {
      const auto chosen = farthestPointSample<double>(
          {p[b].data_ptr<double>(), static_cast<std::size_t>(points.size(1))},
          static_cast<std::size_t>(count));
      std::copy(chosen.begin(), chosen.end(), index[b].data_ptr<std::int64_t>());
    }
  }
  return points.gather(1, index.unsqueeze(-1).expand({-1, -1, 3}));
}

}  // namespace lidar_completion
