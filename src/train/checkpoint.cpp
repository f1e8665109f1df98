#include "checkpoint.h"

#include <torch/serialize.h>
#include <torch/torch.h>

namespace lidar_completion {

void saveCheckpoint(const std::filesystem::path& path, long long step, torch::nn::Module& net,
                    torch::optim::Optimizer& optimizer, const WeightAverage& average) {
  torch::serialize::OutputArchive archive, model_archive, optimizer_archive;
  net.save(model_archive);
  optimizer.save(optimizer_archive);
  archive.write("model", model_archive);
  archive.write("optimizer", optimizer_archive);
  archive.write("step", torch::tensor(static_cast<std::int64_t>(step)));
  average.save(archive);
  const std::filesystem::path tmp = path.string() + ".tmp";
  archive.save_to(tmp.string());
  std::filesystem::rename(tmp, path);  // never a half-written checkpoint
}

long long loadCheckpoint(const std::filesystem::path& path, torch::nn::Module& net,
                         torch::optim::Optimizer& optimizer, WeightAverage& average) {
  torch::serialize::InputArchive archive;
  archive.load_from(path.string());
  torch::serialize::InputArchive model_archive, optimizer_archive;
  archive.read("model", model_archive);
  archive.read("optimizer", optimizer_archive);
  net.load(model_archive);
  optimizer.load(optimizer_archive);
  torch::Tensor step;
  archive.read("step", step);
  average.load(archive);
  return step.item<std::int64_t>();
}

}  // namespace lidar_completion
