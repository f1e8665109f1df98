#include "lidar_completion/model/completer.h"

#include <dlfcn.h>
#include <malloc.h>
#include <torch/script.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "lidar_completion/core/sampling.h"
#include "lidar_completion/core/sha256.h"
#include "lidar_completion/model/network_io.h"
#include "lidar_completion/tensor/cloud_tensor.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

std::string libtorchVersion() {
  return std::to_string(TORCH_VERSION_MAJOR) + "." + std::to_string(TORCH_VERSION_MINOR) + "." +
         std::to_string(TORCH_VERSION_PATCH);
}

/// `cloud` was checked by Completer::complete (finite, not empty).
torch::Tensor toInput(const PointCloud& cloud, int max_points) {
  return cloudToTensor(fixedSubset(cloud, static_cast<std::size_t>(max_points)),
                       /*single_precision=*/true);
}

/// The boxes' proportions as the network's [B, 2] float32 input.
torch::Tensor proportionsTensor(const std::vector<BoxProportions>& boxes) {
  std::vector<float> values;
  for (const BoxProportions& box : boxes) {
    values.push_back(static_cast<float>(box.width));
    values.push_back(static_cast<float>(box.height));
  }
  return torch::tensor(values).view({static_cast<std::int64_t>(boxes.size()), 2});
}

PointCloud fromOutput(const torch::Tensor& fine) {
  TORCH_CHECK(fine.dim() == 3 && fine.size(0) == 1 && fine.size(2) == 3,
              "the network output must be [1, K, 3], got ", fine.sizes());
  return tensorToCloud(fine);
}

class NativeCompleter : public Completer {
 public:
  NativeCompleter(const std::string& path) : net_(nullptr) {
    net_ = loadNetwork(path, manifest_);
    net_->eval();
  }
  PointCloud completeWithNetwork(const PointCloud& input, const BoxProportions& box) override {
    c10::InferenceMode guard;
    return fromOutput(net_->forward(toInput(input, manifest_.network.max_input_points), {},
                                    proportionsTensor({box}))
                          .fine);
  }
  /// All inputs packed into one forwardPacked call: [P, 3] with lengths [B].
  std::vector<PointCloud> completeBatchWithNetwork(
      const std::vector<PointCloud>& inputs, const std::vector<BoxProportions>& boxes) override {
    c10::InferenceMode guard;
    std::vector<torch::Tensor> parts;
    std::vector<std::int64_t> lengths;
    for (const PointCloud& input : inputs) {
      parts.push_back(toInput(input, manifest_.network.max_input_points)[0]);
      lengths.push_back(parts.back().size(0));
    }
    const torch::Tensor fine =
        net_->forwardPacked(torch::cat(parts), torch::tensor(lengths), proportionsTensor(boxes))
            .fine;
    std::vector<PointCloud> out;
    for (std::int64_t b = 0; b < fine.size(0); ++b)
      out.push_back(fromOutput(fine.narrow(0, b, 1)));
    return out;
  }

 private:
  CompletionNet net_;
};

class TorchScriptCompleter : public Completer {
 public:
  explicit TorchScriptCompleter(const std::string& path) {
    manifest_ = readCheckedManifest(path);
    if (manifest_.network.architecture != "torchscript") {
      throw ModelError(path +
                       ": a .ts file needs architecture 'torchscript' in its manifest, found '" +
                       manifest_.network.architecture + "'");
    }
    try {
      module_ = torch::jit::load(path);
    } catch (const std::exception& e) {
      throw ModelError(path + ": not a TorchScript module this libtorch (" + libtorchVersion() +
                       ") can load: " + e.what());
    }
    module_.eval();
  }
  PointCloud completeWithNetwork(const PointCloud& input, const BoxProportions&) override {
    c10::InferenceMode guard;  // points only: the manifest check refuses box_input here
    const torch::jit::IValue out =
        module_.forward({toInput(input, manifest_.network.max_input_points)});
    // forward may return the completion, or a tuple/list whose last entry is the finest stage.
    if (out.isTensor())
      return fromOutput(out.toTensor());
    if (out.isTuple())
      return fromOutput(out.toTuple()->elements().back().toTensor());
    if (out.isTensorList())
      return fromOutput(out.toTensorVector().back());
    throw ModelError("TorchScript forward returned neither a tensor nor a tuple of tensors");
  }

 private:
  torch::jit::Module module_;
};

}  // namespace

void CompleterConfig::validate() const {
  if (model_path.empty())
    throw std::invalid_argument("completer: model_path is empty");
  if (num_threads < 1)
    throw std::invalid_argument("completer: num_threads must be >= 1");
  surface_projection.validate();
}

BoxProportions Completer::checkedProportions(const PointCloud& canonical_input,
                                             const std::optional<BoxProportions>& box) const {
  requireFiniteNonEmpty(view(canonical_input), "completion input");
  BoxProportions proportions;  // read by box_input networks only
  if (manifest_.network.box_input)
    proportions = box ? *box : BoxProportions::ofCanonicalPoints(canonical_input);
  if (manifest_.network.box_input && !proportions.usable()) {
    throw InvalidInput("completion: the box proportions must be finite and > 0, got width " +
                       std::to_string(proportions.width) + ", height " +
                       std::to_string(proportions.height));
  }
  return proportions;
}

PointCloud Completer::projected(PointCloud network_points,
                                const PointCloud& canonical_input) const {
  if (!surface_projection_.enabled())
    return network_points;
  return projectOntoMeasuredSurface(network_points, canonical_input, surface_projection_);
}

PointCloud Completer::complete(const PointCloud& canonical_input,
                               const std::optional<BoxProportions>& box) {
  const BoxProportions proportions = checkedProportions(canonical_input, box);
  return projected(completeWithNetwork(canonical_input, proportions), canonical_input);
}

std::vector<PointCloud> Completer::completeBatch(
    const std::vector<PointCloud>& canonical_inputs,
    const std::vector<std::optional<BoxProportions>>& boxes) {
  if (!boxes.empty() && boxes.size() != canonical_inputs.size()) {
    throw std::invalid_argument("completeBatch: " + std::to_string(boxes.size()) + " boxes for " +
                                std::to_string(canonical_inputs.size()) + " inputs");
  }
  std::vector<BoxProportions> proportions;
  for (std::size_t i = 0; i < canonical_inputs.size(); ++i)
    proportions.push_back(
        checkedProportions(canonical_inputs[i], boxes.empty() ? std::nullopt : boxes[i]));
  if (canonical_inputs.empty())
    return {};
  std::vector<PointCloud> out = completeBatchWithNetwork(canonical_inputs, proportions);
  if (out.size() != canonical_inputs.size())
    throw ModelError("the network completed " + std::to_string(out.size()) + " of " +
                     std::to_string(canonical_inputs.size()) + " objects");
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = projected(std::move(out[i]), canonical_inputs[i]);
  return out;
}

std::vector<PointCloud> Completer::completeBatchWithNetwork(
    const std::vector<PointCloud>& canonical_inputs, const std::vector<BoxProportions>& boxes) {
  std::vector<PointCloud> out;
  for (std::size_t i = 0; i < canonical_inputs.size(); ++i)
    out.push_back(completeWithNetwork(canonical_inputs[i], boxes[i]));
  return out;
}

void Completer::setSurfaceProjection(const SurfaceProjectionConfig& config) {
  config.validate();
  surface_projection_ = config;
}

void tuneAllocatorForTorch() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Keep freed activation buffers in the heap instead of returning them to the OS each call.
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 256 << 20);
  });
}

int setComputeThreads(int threads) {
  if (threads < 1)
    throw std::invalid_argument("setComputeThreads: threads must be >= 1, got " +
                                std::to_string(threads));
  at::set_num_threads(threads);
  // OpenBLAS is a dependency of libtorch, loaded with it (RTLD_NOLOAD: never loaded here); a
  // nodelet's libraries are not in the global scope, so it is looked up by name.
  for (const char* library : {"libopenblas.so.0", "libblas.so.3"}) {
    void* handle = dlopen(library, RTLD_LAZY | RTLD_NOLOAD);
    if (!handle)
      continue;
    auto set = reinterpret_cast<void (*)(int)>(dlsym(handle, "openblas_set_num_threads"));
    auto get = reinterpret_cast<int (*)()>(dlsym(handle, "openblas_get_num_threads"));
    int now = 0;
    if (set && get) {
      set(threads);
      now = get();
    }
    dlclose(handle);  // drops only the reference this dlopen took
    if (now > 0)
      return now;
  }
  return 0;
}

ModelManifest readCheckedManifest(const std::string& model_path) {
  if (!fs::exists(model_path))
    throw ModelError(model_path + ": no such model file");
  const std::string manifest_path = manifestPathFor(model_path);
  ModelManifest m = ModelManifest::load(manifest_path);
  const fs::path weights = fs::path(manifest_path).parent_path() / m.weights_file;
  if (fs::weakly_canonical(weights) != fs::weakly_canonical(model_path)) {
    throw ModelError(manifest_path + ": weights_file '" + m.weights_file + "' is not " +
                     model_path);
  }
  const std::string sum = sha256OfFile(model_path);
  if (m.weights_sha256 != sum) {
    throw ModelError(model_path + ": checksum mismatch (manifest " + m.weights_sha256 + ", file " +
                     sum + "): the file is corrupt or not the one the manifest describes");
  }
  return m;
}

void saveNetwork(CompletionNet& net, ModelManifest manifest, const std::string& model_path) {
  torch::serialize::OutputArchive archive;
  net->save(archive);
  archive.save_to(model_path);
  manifest.network = net->config();
  manifest.weights_file = fs::path(model_path).filename().string();
  manifest.weights_sha256 = sha256OfFile(model_path);
  manifest.libtorch_version = libtorchVersion();
  manifest.save(manifestPathFor(model_path));
}

CompletionNet loadNetwork(const std::string& model_path, ModelManifest& manifest) {
  manifest = readCheckedManifest(model_path);
  if (manifest.network.architecture == "torchscript") {
    throw ModelError(model_path + ": a TorchScript model; load it through Completer (a .ts file)");
  }
  CompletionNet net(manifest.network);
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(model_path);
    net->load(archive);
  } catch (const std::exception& e) {
    throw ModelError(model_path + ": the weights do not fit the '" + manifest.network.architecture +
                     "' network of its manifest: " + e.what());
  }
  return net;
}

std::unique_ptr<Completer> Completer::load(const CompleterConfig& config) {
  config.validate();
  if (config.tune_allocator)
    tuneAllocatorForTorch();
  setComputeThreads(config.num_threads);
  try {
    std::unique_ptr<Completer> completer;
    if (fs::path(config.model_path).extension() == ".ts")
      completer = std::make_unique<TorchScriptCompleter>(config.model_path);
    else
      completer = std::make_unique<NativeCompleter>(config.model_path);
    completer->setSurfaceProjection(config.surface_projection);
    return completer;
  } catch (const ModelError&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelError(config.model_path + ": cannot load the model: " + e.what());
  }
}

}  // namespace lidar_completion
