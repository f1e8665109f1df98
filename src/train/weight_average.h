#pragma once
/// Stochastic weight averaging (Izmailov et al., UAI 2018), private to the train layer: the
/// running mean of a network's parameters over snapshots taken during training. The mean of
/// weights near one minimum lies in a flatter part of it than any one of them; TrainConfig's
/// average_* keys decide when snapshots are taken and the saved model is their mean.

#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <vector>

namespace lidar_completion {

class WeightAverage {
 public:
  /// Adds one snapshot: mean += (parameter - mean) / count, in float64 so that forty snapshots
  /// lose nothing to rounding.
  void add(const std::vector<torch::Tensor>& parameters);
  long long count() const { return count_; }
  /// Exchanges the mean with the parameters' values in place (twice: back as they were). Throws
  /// std::logic_error before the first snapshot.
  void swapInto(const std::vector<torch::Tensor>& parameters);
  /// Into / from a checkpoint's archive, as a "weight_average" archive; a checkpoint without them
  /// (saved before any snapshot, or by an earlier version) reads back as no snapshots.
  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

 private:
  std::vector<torch::Tensor> mean_;  // float64, one per parameter
  long long count_ = 0;
};

}  // namespace lidar_completion
