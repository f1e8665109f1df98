#pragma once
/// Saving and loading native networks with their manifests. A torch header (includes torch.h):
/// for the model and train layers, their tests and benchmarks only (docs/CONTRIBUTING.md).
#include "lidar_completion/model/networks.h"

namespace lidar_completion {

/// Writes the weights to `model_path` (NAME.pt), then the manifest (NAME.yaml) with the weights'
/// sha256, the network config and the libtorch version filled in.
void saveNetwork(CompletionNet& net, ModelManifest manifest, const std::string& model_path);

/// Reads and checks the manifest, verifies the checksum, builds the network it names and loads the
/// weights. Throws ModelError with the reason.
CompletionNet loadNetwork(const std::string& model_path, ModelManifest& manifest);

/// The checks shared by every model kind: manifest present and readable, weights file present,
/// checksum equal.
ModelManifest readCheckedManifest(const std::string& model_path);

}  // namespace lidar_completion
