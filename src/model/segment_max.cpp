#include <ATen/Dispatch.h>
#include <ATen/Parallel.h>

#include <type_traits>

#include "lidar_completion/model/networks.h"

namespace lidar_completion {
namespace {

constexpr std::int64_t kChannelBlock = 64;  // channels per task: rows stay contiguous reads

/// Max of rows [begin, end) of features [P, C] over channels [c0, c1) (at most kChannelBlock),
/// with the first row that holds it (NaN wins, as in torch.max). Branch-free selects on a
/// block of float (double for double), so the inner loop vectorises.
template <typename Scalar>
void maxOfRows(const Scalar* features, std::int64_t channels, std::int64_t begin, std::int64_t end,
               std::int64_t c0, std::int64_t c1, Scalar* out, std::int64_t* row_of_max) {
  using Value = std::conditional_t<std::is_same_v<Scalar, double>, double, float>;
  const std::int64_t width = c1 - c0;
  Value best[kChannelBlock];
  std::int64_t row[kChannelBlock];
  for (std::int64_t c = 0; c < width; ++c) {
    best[c] = static_cast<Value>(features[begin * channels + c0 + c]);
    row[c] = begin;
  }
  for (std::int64_t r = begin + 1; r < end; ++r) {
    const Scalar* values = features + r * channels + c0;
    for (std::int64_t c = 0; c < width; ++c) {
      const Value v = static_cast<Value>(values[c]);
      const bool take = !(v <= best[c]) && best[c] == best[c];  // greater, or the first NaN
      best[c] = take ? v : best[c];
      row[c] = take ? r : row[c];
    }
  }
  for (std::int64_t c = 0; c < width; ++c) {
    out[c0 + c] = features[row[c] * channels + c0 + c];  // the stored value, exactly
    row_of_max[c0 + c] = row[c];
  }
}

/// Forward: the max and its row per (element, channel), elements and channel blocks in
/// parallel; backward: the gradient to that row, as max(dim)'s backward does on a padded batch.
class SegmentMax : public torch::autograd::Function<SegmentMax> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& input,
                               const torch::Tensor& lengths) {
    const torch::Tensor features = input.contiguous();
    const torch::Tensor n = lengths.to(torch::kLong).contiguous();
    const std::int64_t batch = n.size(0), channels = features.size(1);
    std::vector<std::int64_t> offsets(static_cast<std::size_t>(batch) + 1, 0);
    for (std::int64_t b = 0; b < batch; ++b)
      offsets[b + 1] = offsets[b] + n.data_ptr<std::int64_t>()[b];
    torch::Tensor out = torch::empty({batch, channels}, features.options());
    torch::Tensor rows = torch::empty({batch, channels}, torch::kLong);
    const std::int64_t blocks = (channels + kChannelBlock - 1) / kChannelBlock;
    AT_DISPATCH_FLOATING_TYPES_AND(at::kBFloat16, features.scalar_type(), "segmentMax", [&] {
      const scalar_t* f = features.data_ptr<scalar_t>();
      scalar_t* o = out.data_ptr<scalar_t>();
      std::int64_t* r = rows.data_ptr<std::int64_t>();
      at::parallel_for(0, batch * blocks, 1, [&](std::int64_t first, std::int64_t last) {
        for (std::int64_t task = first; task < last; ++task) {
          const std::int64_t b = task / blocks, c0 = (task % blocks) * kChannelBlock;
          maxOfRows(f, channels, offsets[b], offsets[b + 1], c0,
                    std::min(channels, c0 + kChannelBlock), o + b * channels, r + b * channels);
        }
      });
    });
    ctx->save_for_backward({rows});
    ctx->saved_data["points"] = features.size(0);
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad_outputs) {
    const torch::Tensor rows = ctx->get_saved_variables()[0];
    const torch::Tensor grad = grad_outputs[0].contiguous();
    torch::Tensor grad_input =
        torch::zeros({ctx->saved_data["points"].toInt(), grad.size(1)}, grad.options());
    grad_input.scatter_(0, rows, grad);  // grad_input[rows[b, c], c] = grad[b, c]
    return {grad_input, torch::Tensor()};
  }
};

}  // namespace

torch::Tensor segmentMax(const torch::Tensor& features, const torch::Tensor& lengths) {
  TORCH_CHECK(features.dim() == 2, "segmentMax: features must be [P, C], got ", features.sizes());
  TORCH_CHECK(lengths.dim() == 1 && lengths.size(0) >= 1, "segmentMax: lengths must be [B]");
  TORCH_CHECK(lengths.min().item<std::int64_t>() >= 1, "segmentMax: every length must be >= 1");
  TORCH_CHECK(lengths.sum().item<std::int64_t>() == features.size(0),
              "segmentMax: lengths must sum to the rows of features");
  return SegmentMax::apply(features, lengths);
}

}  // namespace lidar_completion
