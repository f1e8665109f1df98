#pragma once
/// Training a completion network with any loss of the registry (the paper's Alg. 2): sample a
/// batch, compute nearest-neighbour distances, the (weighted) Chamfer loss per stage, step Adam.

#include <functional>
#include <string>

#include "lidar_completion/train/distributed.h"
#include "lidar_completion/train/train_config.h"

namespace lidar_completion {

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

/// Why a model of network `model` cannot initialise a run configured with `wanted` (init_model):
/// "the model has 'LINE', the config 'LINE'" for the first manifest line where they differ;
/// empty when they are the same network.
std::string initNetworkMismatch(const NetworkConfig& wanted, const NetworkConfig& model);

}  // namespace lidar_completion
