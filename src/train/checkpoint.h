#pragma once
/// Training checkpoints (private to the train layer): network, optimiser state and step in one
/// archive, written atomically (a crash mid-write leaves the previous checkpoint).

#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>

#include <filesystem>

namespace lidar_completion {

/// Writes path.tmp, then renames it over `path`.
void saveCheckpoint(const std::filesystem::path& path, long long step, torch::nn::Module& net,
                    torch::optim::Optimizer& optimizer);
/// Restores network and optimiser from `path` and returns the step it was saved at. Throws
/// (c10::Error) on a missing or corrupt file or one of another network.
long long loadCheckpoint(const std::filesystem::path& path, torch::nn::Module& net,
                         torch::optim::Optimizer& optimizer);

}  // namespace lidar_completion
