#pragma once
// Saving and loading native networks with their manifests (private: includes torch.h).
#include "networks.h"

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
