#pragma once
// Private to the train layer (includes torch and c10d): the c10d process group of a data-parallel
// run and the collectives the trainer needs.
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "lidar_completion/train/distributed.h"

namespace c10d {
class Store;
class ProcessGroupGloo;
}  // namespace c10d

namespace lidar_completion {

class DataParallel {
 public:
  /// Rendezvous through a TCPStore served by rank 0 (every rank announces itself; a rank missing
  /// after timeout_s is named), the config digests compared (a rank whose digest differs from
  /// rank 0's is refused), then the Gloo process group. Throws std::runtime_error with the reason.
  explicit DataParallel(const DistributedConfig& config);
  ~DataParallel();

  int rank() const { return config_.rank; }
  int worldSize() const { return config_.world_size; }
  /// Rank 0's parameters to every rank (a fresh start must begin from identical weights).
  void broadcastParameters(const std::vector<torch::Tensor>& parameters);
  /// Rank 0's value of `value` to every rank (the step a run resumes from, say).
  long long broadcastValue(long long value);
  /// Averages the gradients over the ranks (flattened into one bucket, or one all-reduce per
  /// parameter) and, in the same all-reduce, the scalars (losses for the log).
  void averageGradients(const std::vector<torch::Tensor>& parameters, std::vector<double>& scalars,
                        long long step);
  /// Records that this rank reached `step` (read back by describeFailure).
  void heartbeat(long long step);
  /// A message for a failed collective at `step`: which rank stopped first (the lowest step
  /// recorded), or that rank 0's store is unreachable.
  std::string describeFailure(long long step, const std::string& what) const;

 private:
  DistributedConfig config_;
  c10::intrusive_ptr<c10d::Store> store_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group_;
};

}  // namespace lidar_completion
