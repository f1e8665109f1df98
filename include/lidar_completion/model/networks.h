#pragma once
/// Completion networks in libtorch. A torch header (includes torch.h): for the model and train
/// layers, their tests and benchmarks only (docs/CONTRIBUTING.md); others use model/completer.h.
/// Shapes: points [B, N, 3] float32 in the canonical frame, lengths int64 [B] (optional: real
/// points per element of a padded batch); packed points [P, 3] with lengths [B] summing to P
/// (element b's points are rows offset_b .. offset_b + lengths[b]); coarse [B, M, 3];
/// fine [B, K, 3]; box proportions [B, 2] float32 (width, height over length: BoxProportions),
/// read by box_input networks and ignored by the others.
#include <torch/torch.h>

#include "lidar_completion/model/manifest.h"

namespace lidar_completion {

struct NetworkOutput {
  torch::Tensor
      coarse;          ///< [B, M, 3] (foldingnet: the first folding, [B, K, 3]; seeded: all seeds)
  torch::Tensor fine;  ///< [B, K, 3]
};

struct Encoding {
  torch::Tensor global;          ///< [B, G]
  torch::Tensor point_features;  ///< [P, G], stage-2 features of the packed points
};

/// The real points of a padded batch, packed: [P, 3] in element order.
torch::Tensor packPoints(const torch::Tensor& points, const torch::Tensor& lengths);

/// Per element, the max over its rows of packed features [P, C] (lengths [B], each >= 1,
/// summing to P): [B, C], float, double or bfloat16. The gradient goes to the first row holding
/// each maximum, as max(dim)'s does on a padded batch. Elements and channel blocks run in
/// parallel; torch::segment_reduce("max") gives the same values in 3.8x (float32) to 6.3x
/// (bfloat16) the time, forward and backward (its CPU kernel is serial; docs/BENCHMARKS.md).
torch::Tensor segmentMax(const torch::Tensor& features, const torch::Tensor& lengths);

/// Whether this CPU's bfloat16 matrix products accumulate in float32, as oneDNN's do on AVX-512
/// CPUs. Elsewhere (AVX2 only) libtorch 1.13 falls back to products that accumulate in bfloat16:
/// a long sum stalls, products over 4k-32k rows lose 7-18% and run 12-17x slower than float32
/// (measured in session 24, docs/BENCHMARKS.md). Probed once per process by one such product
/// against float32's; the trainer falls back to float32 products where it is false.
bool bfloat16ProductsAccumulateInFloat();

class CompletionNetImpl : public torch::nn::Module {
 public:
  explicit CompletionNetImpl(const NetworkConfig& config);
  /// Padded input (lengths optional: all points real); packs it and runs forwardPacked.
  NetworkOutput forward(const torch::Tensor& points, const torch::Tensor& lengths = {},
                        const torch::Tensor& box = {});
  /// Ragged input without padding: packed [P, 3], lengths [B] (every length >= 1). `box` [B, 2]
  /// must be given to a box_input network. With NetworkConfig::canonical_side each element is
  /// mirrored (z -> -z) when the sum of its z is positive, and its outputs are mirrored back.
  NetworkOutput forwardPacked(const torch::Tensor& packed, const torch::Tensor& lengths,
                              const torch::Tensor& box = {});
  /// The decoder alone: the completion of an encoding (its global feature already holds the box
  /// term of a box_input network) and the packed input it came from (the seeded network's
  /// observed seeds). forwardPacked = encodePacked, then decodePacked.
  NetworkOutput decodePacked(const Encoding& encoding, const torch::Tensor& packed,
                             const torch::Tensor& lengths);
  /// The PointNet encoder on packed points, max-pooled per element (segment max).
  Encoding encodePacked(const torch::Tensor& packed, const torch::Tensor& lengths);
  /// encodePacked on each element's points and their mirror images (canonical z -> -z) as one
  /// cloud (NetworkConfig::mirror_encoder); point_features [P, G] are the input rows' own.
  Encoding encodeWithMirror(const torch::Tensor& packed, const torch::Tensor& lengths);
  /// The same encoder on a padded batch with masked max-pooling: the reference the packed path
  /// is tested against (it spends its work on padding, so training does not use it).
  torch::Tensor encodePadded(const torch::Tensor& points, const torch::Tensor& lengths);
  const NetworkConfig& config() const { return config_; }
  std::int64_t parameterCount() const;
  /// The dtype of the large matrix products (encoder layers e1b, e2a, e2b; the foldings' layers
  /// after the first) while the module is in training mode: float32 (the default) or bfloat16
  /// (inputs and weights rounded to bfloat16, products by oneDNN, activations between them in
  /// bfloat16). Parameters and their gradients, the first layers on coordinates, the coarse
  /// stage and the seeds stay float32; the folding's offsets leave bfloat16 before they are
  /// added to the seeds. In eval mode every product is float32, so validation, evaluation and
  /// the node see the float32 network.
  void setTrainingMatmulDtype(torch::ScalarType dtype);

 private:
  /// forwardPacked without NetworkConfig::canonical_side's flips: encoder, box term, decoder.
  NetworkOutput encodeAndDecode(const torch::Tensor& packed, const torch::Tensor& lengths,
                                const torch::Tensor& box);
  /// One folding MLP: hidden = relu(part_a + part_b + ...) computed by the caller, then
  /// relu(F2) and F3.
  torch::Tensor foldTail(const torch::Tensor& hidden, torch::nn::Linear& f2, torch::nn::Linear& f3);
  NetworkOutput decodeFolding(const Encoding& encoding);
  /// Seeds [B, M, 3] and their per-seed hidden part [B, M, H] (undefined for online/pcn).
  std::pair<torch::Tensor, torch::Tensor> seeds(const Encoding& encoding,
                                                const torch::Tensor& packed,
                                                const torch::Tensor& lengths);

  torch::ScalarType matmulDtype() const;
  /// layer(x) in matmulDtype(): the result stays in it (bfloat16 activations between layers).
  torch::Tensor project(torch::nn::Linear& layer, const torch::Tensor& x) const;
  torch::Tensor lowered(const torch::Tensor& x) const;  ///< x in matmulDtype()
  NetworkConfig config_;
  torch::ScalarType training_matmul_dtype_ = torch::kFloat;
  torch::nn::Linear e1a{nullptr}, e1b{nullptr}, e2a{nullptr}, e2b{nullptr};
  torch::nn::Linear c1{nullptr}, c2{nullptr}, c3{nullptr};
  // Folding 1: its first layer is split by input part (grid, coarse point, global feature), so
  // the global-feature product is computed once per object, not per output point.
  torch::nn::Linear f1_grid{nullptr}, f1_point{nullptr}, f1_global{nullptr}, f2{nullptr},
      f3{nullptr};
  // Folding 2 (foldingnet only).
  torch::nn::Linear g1_point{nullptr}, g1_global{nullptr}, g2{nullptr}, g3{nullptr};
  // Seeded: the encoder feature of an input seed into the folding's hidden layer, and one
  // learned vector per seed kind (predicted, observed, mirrored).
  torch::nn::Linear f1_local{nullptr};
  // Seeded with refine_neighbors > 0: relative neighbour positions -> feature (r1, r2), then
  // with the global feature -> offset (r3_local, r3_global, r4).
  torch::nn::Linear r1{nullptr}, r2{nullptr}, r3_local{nullptr}, r3_global{nullptr}, r4{nullptr};
  torch::Tensor refine(const torch::Tensor& fine, const Encoding& encoding,
                       const torch::Tensor& packed, const torch::Tensor& lengths);
  // box_input: the box's proportions -> a term of the global feature (b1, b2).
  torch::nn::Linear b1{nullptr}, b2{nullptr};
  torch::Tensor boxFeature(const torch::Tensor& box);
  torch::Tensor seed_kind_;  // [3, H], a parameter
  torch::Tensor grid_;       // [S^2, 2], a buffer
};
TORCH_MODULE(CompletionNet);

}  // namespace lidar_completion
