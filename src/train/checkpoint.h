#pragma once
/// Training checkpoints (private to the train layer): network, optimiser state and step in one
/// archive, written atomically (a crash mid-write leaves the previous checkpoint), with the
/// run's weight average when it keeps one.

#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>

#include <filesystem>

#include "weight_average.h"

namespace lidar_completion {

/// Writes path.tmp, then renames it over `path`.
void saveCheckpoint(const std::filesystem::path& path, long long step, torch::nn::Module& net,
                    torch::optim::Optimizer& optimizer, const WeightAverage& average);
/// Restores network, optimiser and weight average from `path` and returns the step it was saved
/// at. Throws (c10::Error) on a missing or corrupt file or one of another network.
long long loadCheckpoint(const std::filesystem::path& path, torch::nn::Module& net,
                         torch::optim::Optimizer& optimizer, WeightAverage& average);

}  // namespace lidar_completion
