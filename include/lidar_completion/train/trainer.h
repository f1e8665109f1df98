#pragma once
/// Training a completion network with any loss of the registry (the paper's Alg. 2): sample a
/// batch, compute nearest-neighbour distances, the (weighted) Chamfer loss per stage, step Adam.

#include <functional>
#include <string>

#include "lidar_completion/losses/registry.h"
#include "lidar_completion/model/manifest.h"
#include "lidar_completion/train/distributed.h"

namespace lidar_completion {

struct TrainConfig {
  std::string dataset;  ///< folder made by `lidar_completion dataset`
  std::string out_dir;  ///< model.pt/.yaml, checkpoint.pt, log.csv, histogram.csv, curves.png
  NetworkConfig network = NetworkConfig::online();
  LossSpec loss;  ///< default: landau, mean
  /// pcn: coarse + alpha(step) * fine, PCN's alpha schedule scaled to `steps` (0.01, 0.1, 0.5, 1 at
  /// 0/10/20/50% of training); sum: coarse + fine + partial_weight * one-sided(partial -> fine),
  /// the public code's form.
  std::string composition = "pcn";
  double partial_weight = 1.0;  ///< sum composition only
  double loss_scale = 1.0;      ///< multiplies the total (the public code uses 1e3)
  int batch_size = 16;
  long long steps = 2000;
  double learning_rate = 1e-3;
  double lr_decay = 0.7;           ///< multiply the rate by this ...
  long long lr_decay_every = 500;  ///< ... every this many steps
  double min_learning_rate = 1e-5;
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

  /// Reads config/train/NAME.yaml (keys as the fields; `network:` and `loss:` as maps). Throws
  /// std::invalid_argument naming a bad key or value.
  static TrainConfig fromYaml(const std::string& path);
  void validate() const;
};

/// Wall seconds of one training step by phase.
struct StepTimes {
  double data = 0;       ///< batch sampling and tensors
  double forward = 0;    ///< the network
  double loss = 0;       ///< nearest neighbours and the weighted Chamfer terms
  double backward = 0;   ///< autograd
  double optimizer = 0;  ///< Adam
  double allreduce = 0;  ///< averaging gradients over the ranks (0 on one process)
  double total() const { return data + forward + loss + backward + allreduce + optimizer; }
};

struct TrainProgress {
  long long step = 0, steps = 0;
  double loss = 0, coarse = 0, fine = 0, partial = 0, learning_rate = 0;
  double seconds_per_step = 0;
  StepTimes times;        ///< of the last step
  double val_cd_l1 = -1;  ///< last validation CD-L1 (raw), -1 before the first
};

struct TrainResult {
  long long steps = 0;
  double final_loss = 0, best_val_cd_l1 = -1, seconds = 0, seconds_per_step = 0;
  std::string model_path;
};

/// Runs (or, with `resume`, continues from out_dir/checkpoint.pt) the training. Throws
/// std::runtime_error with the step and the reason when the loss becomes NaN or Inf.
/// With `distributed.world_size` > 1 this process is one rank of a data-parallel run
/// (distributed.h): it trains on its shard of every global batch of `batch_size` (which the
/// world size must divide), batches still depend only on (seed, step); rank 0 alone validates
/// and writes the log, checkpoints, model and manifest; every rank resumes from the same
/// checkpoint (out_dir on a shared file system, or a copy at the same path).
TrainResult train(const TrainConfig& config, bool resume,
                  const std::function<void(const TrainProgress&)>& progress = {},
                  const DistributedConfig& distributed = {});

}  // namespace lidar_completion
