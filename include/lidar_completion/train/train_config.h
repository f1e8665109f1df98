#pragma once
/// A training run's configuration (config/train/*.yaml): every key, its default, its reading
/// and its validation. Apart from libtorch's tensor header (through the loss registry), nothing
/// here needs the training code, so the fuzz target of the training YAML builds it alone.

#include <cstdint>
#include <string>

#include "lidar_completion/losses/registry.h"
#include "lidar_completion/model/manifest.h"

namespace lidar_completion {

struct TrainConfig {
  std::string dataset;  ///< folder made by `lidar_completion dataset`
  /// Train on the views of this many of the training split's source meshes only (their
  /// variants included); 0 = all. The meshes are the first of an order shuffled by
  /// source_mesh_seed, so a smaller subset is part of every larger one: data-scaling runs.
  /// Validation is unchanged. A spliced shape (dataset --aug-splice) counts for its first
  /// parent; its second parent's part stays in whatever the subset.
  int source_meshes = 0;
  std::uint64_t source_mesh_seed = 1;
  std::string out_dir;  ///< model.pt/.yaml, checkpoint.pt, log.csv, histogram.csv, curves.png
  /// Fine-tuning: a fresh run starts from this model's weights (NAME.pt with its manifest, for
  /// example models/online_landau.pt) instead of random ones; its manifest's network must be
  /// `network`. A resumed run takes its checkpoint's weights as always. Adam's state starts
  /// afresh; `steps` counts this run's steps only. Empty: random weights (the default).
  std::string init_model;
  NetworkConfig network = NetworkConfig::online();
  LossSpec loss;  ///< default: landau, mean
  /// pcn: coarse + alpha(step) * fine, PCN's alpha schedule scaled to `steps` (0.01, 0.1, 0.5, 1 at
  /// 0/10/20/50% of training); sum: coarse + fine + partial_weight * one-sided(partial -> fine),
  /// the public code's form.
  std::string composition = "pcn";
  double partial_weight = 1.0;  ///< sum composition only
  double loss_scale = 1.0;      ///< multiplies the total (the public code uses 1e3)
  /// Weight of the repulsion term on the fine output (losses/repulsion.h), added to the total;
  /// 0 = off (the default: every shipped model trained without it).
  double repulsion_weight = 0.0;
  double repulsion_radius = 0.03;  ///< canonical-frame units (car length 1): ~the spacing of
                                   ///< 2,048 points on a car's surface
  /// A second loss of the registry on the fine output against the same ground truth (for
  /// example DCD's density-aware term beside Landau CD), weighted by `aux_weight` and added to
  /// the total; aux_weight 0 = off (the default: every shipped model trained without it).
  LossSpec aux_loss{"dcd", {}, Reduction::mean};
  double aux_weight = 0.0;
  /// Weight of the low band's term on the fine output (losses/low_band.h: the wheels' band,
  /// `low_band` of the canonical height above the truth's lowest point; its precision half, or
  /// both halves with low_band_two_sided), added to the total; 0 = off (the default; the shipped
  /// online_landau.pt used 0.5, two-sided, session 36).
  double low_band_weight = 0.0;
  double low_band = 0.1;
  /// Both halves of CD-L1 in the band (lowBandChamferLoss) instead of its precision half alone.
  bool low_band_two_sided = false;
  /// Weight of the band's miss term (lowBandMissLoss: only the band's points farther than
  /// `low_band_miss_margin` from the truth are pulled, in canonical units), added beside
  /// low_band_weight's term in the same band; 0 = off (the default; session 37's 0.5 was not
  /// shipped: docs/RESULTS.md, "The band's misses alone").
  double low_band_miss_weight = 0.0;
  double low_band_miss_margin = 0.02;
  int batch_size = 16;
  long long steps = 2000;
  double learning_rate = 1e-3;
  double lr_decay = 0.7;           ///< multiply the rate by this ...
  long long lr_decay_every = 500;  ///< ... every this many steps
  double min_learning_rate = 1e-5;
  /// Decoupled weight decay (AdamW's): every weight shrinks by learning_rate x weight_decay
  /// before each Adam step, against fitting the few source shapes too closely. 0: plain Adam.
  double weight_decay = 0.0;
  /// Weight averaging (stochastic weight averaging): from this step on, every `average_every`
  /// steps the parameters are added to a running mean, and validation and the saved model use
  /// the mean; 0 = off (the default: every shipped model trained without it). A finished run
  /// can be continued with it: its checkpoint, `--resume` and `steps` past the checkpoint's.
  long long average_from_step = 0;
  long long average_every = 100;
  /// The constant learning rate from average_from_step on; 0 = the schedule's.
  double average_learning_rate = 0.0;
  bool averagesWeights() const { return average_from_step > 0; }
  /// Box noise: each training view and its ground truth moved together by the error a box fitted
  /// to a cluster makes (core/vehicle_box.h; the similarity from the true box's canonical frame
  /// to the fitted box's), so that the network learns to place the car from its points rather
  /// than from the box. Sigmas in the canonical frame (car length 1); all 0 = off (the default:
  /// exact boxes, as tracklets give). Validation stays on exact boxes.
  double box_noise_along = 0.0;      ///< centre offset along the length (x)
  double box_noise_across = 0.0;     ///< centre offset across it (z)
  double box_noise_log_scale = 0.0;  ///< log of the scale (the fitted length's error)
  double box_noise_yaw_deg = 0.0;    ///< heading about the up axis, degrees
  /// Probability of the heading turned by 180 degrees: a cluster's box does not know front from
  /// back.
  double box_flip_probability = 0.0;
  /// Merged views, what the node's track accumulation completes (docs/RESULTS.md, "What a track
  /// has seen"): with this probability a training input is its view merged with 1 to
  /// merge_views_max - 1 other views of the same mesh or variant (all in its canonical frame),
  /// then cut to max_input_points as any input. 0 = off (the default: single views).
  double merge_views_probability = 0.0;
  int merge_views_max = 3;  ///< views merged at most, in [2, 16]
  bool boxNoise() const {
    return box_noise_along > 0 || box_noise_across > 0 || box_noise_log_scale > 0 ||
           box_noise_yaw_deg > 0 || box_flip_probability > 0;
  }
  /// A box_input network (NetworkConfig::box_input) is told each view's box proportions with
  /// this log-normal error on width and height, each drawn on its own (a sigma: 0.02 is a 2%
  /// error), as a labelled box is a little looser or tighter than the car. 0 = the exact box.
  double box_proportion_noise = 0.0;
  /// The ground truth: "mesh", every triangle of the source mesh (the complete/ folders), or
  /// "visible", its surface that a sensor outside the car could see (visible_complete/;
  /// sim/visible_surface.h). Training and its validation use the same.
  std::string complete_surface = "mesh";
  int gt_points = 4096;  ///< random subset of the complete cloud per sample and step
  /// Ground-truth points the coarse stage is compared with (the first of the gt_points subset);
  /// 0 = as many as the coarse stage has points (PCN's coarse term).
  int coarse_gt_points = 0;
  long long val_every = 250;
  int val_samples = 64;
  long long checkpoint_every = 250;
  std::uint64_t seed = 1;
  int num_threads = 2;
  /// Stop (with a checkpoint) after this step, as an interrupted run would; 0 = run to `steps`.
  long long stop_after = 0;
  /// Inputs packed (all elements' points concatenated, segment max-pool) instead of padded to
  /// the batch's longest; the padded path is kept for the benchmark that compares them.
  bool packed_inputs = true;
  /// glibc keeps freed tensor buffers (tuneAllocatorForTorch); off only for the benchmark.
  bool tune_allocator = true;
  /// float32 | bfloat16: the dtype of the network's large matrix products during training
  /// steps (CompletionNetImpl::setTrainingMatmulDtype). bfloat16 needs a CPU with AVX512-BF16
  /// to be fast (1.7x per step on the project's EPYC, docs/BENCHMARKS.md); parameters, Adam's
  /// state, the loss, validation and the saved model stay float32. On a CPU whose bfloat16
  /// products accumulate in bfloat16 (AVX2 only: bfloat16ProductsAccumulateInFloat) training
  /// warns and uses float32, and the manifest records float32.
  std::string training_matmul_dtype = "float32";

  /// Reads config/train/NAME.yaml (keys as the fields; `network:` and `loss:` as maps). Throws
  /// std::invalid_argument naming a bad key or value.
  static TrainConfig fromYaml(const std::string& path);
  void validate() const;
};

}  // namespace lidar_completion
