#include "lidar_completion/model/manifest.h"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace lidar_completion {

int NetworkConfig::seedCount() const {
  if (architecture != "seeded")
    return coarse_points;
  return coarse_points + input_seeds * (mirror_seeds ? 2 : 1);
}

int NetworkConfig::outputPoints() const {
  if (architecture == "foldingnet")
    return grid_size * grid_size;
  return seedCount() * grid_size * grid_size;
}

void NetworkConfig::validate() const {
  auto positive = [](int v, const char* name) {
    if (v < 1)
      throw std::invalid_argument(std::string("network.") + name + " must be >= 1, got " +
                                  std::to_string(v));
  };
  if (architecture != "online" && architecture != "seeded" && architecture != "pcn" &&
      architecture != "foldingnet" && architecture != "torchscript") {
    throw std::invalid_argument(
        "network.architecture '" + architecture +
        "' is unknown (valid: online, seeded, pcn, foldingnet, torchscript)");
  }
  positive(encoder1_hidden, "encoder1_hidden");
  positive(encoder1_out, "encoder1_out");
  positive(encoder2_hidden, "encoder2_hidden");
  positive(global_features, "global_features");
  positive(coarse_points, "coarse_points");
  positive(coarse_hidden, "coarse_hidden");
  positive(grid_size, "grid_size");
  positive(fold_hidden, "fold_hidden");
  positive(max_input_points, "max_input_points");
  if (!(grid_scale > 0) || !(grid_scale < 10)) {
    throw std::invalid_argument("network.grid_scale must be in (0, 10), got " +
                                std::to_string(grid_scale));
  }
  if (architecture == "seeded")
    positive(input_seeds, "input_seeds");
  if (refine_neighbors < 0 || refine_neighbors > 64) {
    throw std::invalid_argument("network.refine_neighbors must be in [0, 64], got " +
                                std::to_string(refine_neighbors));
  }
  if (refine_hidden < 2)
    throw std::invalid_argument("network.refine_hidden must be >= 2, got " +
                                std::to_string(refine_hidden));
  if (architecture != "seeded" && refine_neighbors != 0) {
    throw std::invalid_argument("network.refine_neighbors is for the seeded architecture only");
  }
  if (box_input && architecture == "torchscript") {
    throw std::invalid_argument(
        "network.box_input is for the native architectures: a TorchScript module takes points "
        "only");
  }
  if (mirror_encoder && architecture == "torchscript") {
    throw std::invalid_argument(
        "network.mirror_encoder is for the native architectures: a TorchScript module brings "
        "its own encoder");
  }
  if (canonical_side && architecture == "torchscript") {
    throw std::invalid_argument(
        "network.canonical_side is for the native architectures: a TorchScript module takes the "
        "points as they are");
  }
  if (architecture != "seeded" && input_seeds != 0) {
    throw std::invalid_argument("network.input_seeds is for the seeded architecture only, got " +
                                std::to_string(input_seeds) + " with " + architecture);
  }
  // Each factor bounded before the product (in 64 bits): a manifest claiming 640,000,003 coarse
  // points overflowed int in outputPoints() (a fuzzing finding, UBSan).
  constexpr std::int64_t kMaxPoints = 1 << 20;
  if (coarse_points > kMaxPoints || input_seeds > kMaxPoints || grid_size > 1024) {
    throw std::invalid_argument(
        "network: coarse_points and input_seeds must be <= 2^20 and "
        "grid_size <= 1024, got " +
        std::to_string(coarse_points) + ", " + std::to_string(input_seeds) + ", " +
        std::to_string(grid_size));
  }
  const std::int64_t seeds =
      static_cast<std::int64_t>(coarse_points) + std::int64_t{input_seeds} * (mirror_seeds ? 2 : 1);
  const std::int64_t grid = std::int64_t{grid_size} * grid_size;
  const std::int64_t points = architecture == "foldingnet" ? grid : seeds * grid;
  if (points > kMaxPoints) {
    throw std::invalid_argument("network: " + std::to_string(points) +
                                " output points is over 2^20");
  }
}

NetworkConfig NetworkConfig::pcn() {
  NetworkConfig c;
  c.architecture = "pcn";
  c.encoder1_hidden = 128;
  c.encoder1_out = 256;
  c.encoder2_hidden = 512;
  c.global_features = 1024;
  c.coarse_points = 1024;
  c.coarse_hidden = 1024;
  c.grid_size = 4;
  c.grid_scale = 0.05;
  c.fold_hidden = 512;
  c.max_input_points = 2048;
  return c;
}

NetworkConfig NetworkConfig::foldingnet() {
  NetworkConfig c = pcn();
  c.architecture = "foldingnet";
  c.grid_size = 128;
  c.grid_scale = 0.5;
  c.coarse_points = 1;
  return c;
}

NetworkConfig NetworkConfig::online() {
  return NetworkConfig{};
}

NetworkConfig NetworkConfig::seeded() {
  NetworkConfig c;
  c.architecture = "seeded";
  c.coarse_points = 64;
  c.input_seeds = 32;
  c.mirror_seeds = true;
  return c;
}

NetworkConfig NetworkConfig::forArchitecture(const std::string& architecture) {
  if (architecture == "pcn")
    return pcn();
  if (architecture == "foldingnet")
    return foldingnet();
  if (architecture == "seeded")
    return seeded();
  NetworkConfig c = online();
  c.architecture = architecture;
  c.validate();  // names an unknown architecture
  return c;
}

namespace {

/// The integer keys of a network config: the one list that reading and writing share.
const std::vector<std::pair<const char*, int NetworkConfig::*>>& intKeys() {
  static const std::vector<std::pair<const char*, int NetworkConfig::*>> keys{
      {"encoder1_hidden", &NetworkConfig::encoder1_hidden},
      {"encoder1_out", &NetworkConfig::encoder1_out},
      {"encoder2_hidden", &NetworkConfig::encoder2_hidden},
      {"global_features", &NetworkConfig::global_features},
      {"coarse_points", &NetworkConfig::coarse_points},
      {"coarse_hidden", &NetworkConfig::coarse_hidden},
      {"grid_size", &NetworkConfig::grid_size},
      {"fold_hidden", &NetworkConfig::fold_hidden},
      {"max_input_points", &NetworkConfig::max_input_points},
      {"input_seeds", &NetworkConfig::input_seeds},
      {"refine_neighbors", &NetworkConfig::refine_neighbors},
      {"refine_hidden", &NetworkConfig::refine_hidden}};
  return keys;
}

/// The boolean keys, in the order toYaml writes them (mirror_seeds for seeded only).
const std::vector<std::pair<const char*, bool NetworkConfig::*>>& boolKeys() {
  static const std::vector<std::pair<const char*, bool NetworkConfig::*>> keys{
      {"mirror_seeds", &NetworkConfig::mirror_seeds},
      {"box_input", &NetworkConfig::box_input},
      {"mirror_encoder", &NetworkConfig::mirror_encoder},
      {"canonical_side", &NetworkConfig::canonical_side}};
  return keys;
}

}  // namespace

NetworkConfig NetworkConfig::fromYaml(const YAML::Node& node) {
  if (!node.IsMap())
    throw std::invalid_argument("network: expected a map of keys");
  const std::string arch = node["architecture"] ? node["architecture"].as<std::string>() : "online";
  NetworkConfig c = forArchitecture(arch);
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    try {
      if (key == "architecture" || key == "output_points")
        continue;  // output_points is derived
      if (key == "grid_scale") {
        c.grid_scale = kv.second.as<double>();
        continue;
      }
      bool known = false;
      for (const auto& [name, field] : intKeys()) {
        if (key == name)
          c.*field = kv.second.as<int>(), known = true;
      }
      for (const auto& [name, field] : boolKeys()) {
        if (key == name)
          c.*field = kv.second.as<bool>(), known = true;
      }
      if (!known)
        throw std::invalid_argument("network: unknown key '" + key + "'");
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("network." + key + ": bad value (" + e.what() + ")");
    }
  }
  return c;
}

void NetworkConfig::toYaml(YAML::Emitter& y) const {
  y << YAML::Key << "architecture" << YAML::Value << architecture;
  for (const auto& [name, field] : intKeys()) {
    const bool seeded_only = field == &NetworkConfig::input_seeds ||
                             field == &NetworkConfig::refine_neighbors ||
                             field == &NetworkConfig::refine_hidden;
    if (seeded_only && architecture != "seeded")
      continue;
    y << YAML::Key << name << YAML::Value << this->*field;
  }
  y << YAML::Key << "grid_scale" << YAML::Value << grid_scale;
  for (const auto& [name, field] : boolKeys()) {
    if (field == &NetworkConfig::mirror_seeds && architecture != "seeded")
      continue;
    y << YAML::Key << name << YAML::Value << this->*field;
  }
  y << YAML::Key << "output_points" << YAML::Value << outputPoints();
}

bool isTrainingMatmulDtype(const std::string& name) {
  return name == "float32" || name == "bfloat16";
}

std::string manifestPathFor(const std::string& model_path) {
  std::filesystem::path p(model_path);
  p.replace_extension(".yaml");
  return p.string();
}

ModelManifest ModelManifest::load(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw ModelError(path + ": no model manifest (every model file needs one beside it)");
  ModelManifest m;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap())
      throw ModelError(path + ": the manifest is not a YAML map");
    m.format_version = root["format_version"] ? root["format_version"].as<int>() : 0;
    if (m.format_version < 1 || m.format_version > kFormatVersion) {
      throw ModelError(path + ": manifest format_version " + std::to_string(m.format_version) +
                       " cannot be read by this build (reads 1.." + std::to_string(kFormatVersion) +
                       ")");
    }
    if (!root["network"] || !root["network"].IsMap())
      throw ModelError(path + ": no 'network' section");
    try {
      m.network = NetworkConfig::fromYaml(root["network"]);
    } catch (const std::invalid_argument& e) {  // a bad file: the reader's own error type
      throw ModelError(path + ": " + e.what());
    }
    if (!root["weights_file"])
      throw ModelError(path + ": no 'weights_file'");
    m.weights_file = root["weights_file"].as<std::string>();
    m.weights_sha256 = root["weights_sha256"] ? root["weights_sha256"].as<std::string>() : "";
    if (root["frame"])
      m.frame = root["frame"].as<std::string>();
    if (root["libtorch_version"])
      m.libtorch_version = root["libtorch_version"].as<std::string>();
    if (const auto t = root["training"]) {
      if (t["loss"] && t["loss"]["name"])
        m.loss_name = t["loss"]["name"].as<std::string>();
      if (t["loss"] && t["loss"]["params"]) {
        for (const auto& kv : t["loss"]["params"])
          m.loss_params[kv.first.as<std::string>()] = kv.second.as<std::string>();
      }
      if (t["loss"] && t["loss"]["terms"]) {
        for (const auto& kv : t["loss"]["terms"])
          m.loss_terms[kv.first.as<std::string>()] = kv.second.as<std::string>();
      }
      if (t["dataset"])
        m.dataset = t["dataset"].as<std::string>();
      if (t["split"])
        m.split = t["split"].as<std::string>();
      if (t["steps"])
        m.steps = t["steps"].as<long long>();
      if (t["init_model"])
        m.init_model = t["init_model"].as<std::string>();
      if (t["init_steps"])
        m.init_steps = t["init_steps"].as<long long>();
      if (t["seed"])
        m.seed = t["seed"].as<long long>();
      if (t["batch_size"])
        m.batch_size = t["batch_size"].as<long long>();
      if (t["world_size"])
        m.world_size = t["world_size"].as<int>();
      if (t["matmul_dtype"])
        m.training_matmul_dtype = t["matmul_dtype"].as<std::string>();
    }
    if (const auto metrics = root["metrics"]) {
      for (const auto& kv : metrics)
        m.metrics[kv.first.as<std::string>()] = kv.second.as<double>();
    }
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": malformed manifest (" + e.what() + ")");
  }
  try {
    m.network.validate();
  } catch (const std::invalid_argument& e) {
    throw ModelError(path + ": " + e.what());
  }
  if (!m.training_matmul_dtype.empty() && !isTrainingMatmulDtype(m.training_matmul_dtype))
    throw ModelError(path + ": training.matmul_dtype must be float32 or bfloat16, got '" +
                     m.training_matmul_dtype + "'");
  if (m.frame != "pcn_canonical")
    throw ModelError(path + ": frame '" + m.frame + "' is not supported (pcn_canonical)");
  return m;
}

void ModelManifest::save(const std::string& path) const {
  YAML::Emitter y;
  y << YAML::Comment("lidar_completion model manifest: read before the weights are loaded");
  y << YAML::BeginMap;
  y << YAML::Key << "format_version" << YAML::Value << format_version;
  y << YAML::Key << "network" << YAML::Value << YAML::BeginMap;
  network.toYaml(y);
  y << YAML::EndMap;
  y << YAML::Key << "frame" << YAML::Value << frame;
  y << YAML::Key << "weights_file" << YAML::Value << weights_file;
  y << YAML::Key << "weights_sha256" << YAML::Value << weights_sha256;
  y << YAML::Key << "libtorch_version" << YAML::Value << libtorch_version;
  y << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "loss" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value
    << loss_name;
  y << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : loss_params)
    y << YAML::Key << k << YAML::Value << v;
  y << YAML::EndMap;
  if (!loss_terms.empty()) {
    y << YAML::Key << "terms" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : loss_terms)
      y << YAML::Key << k << YAML::Value << v;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  y << YAML::Key << "dataset" << YAML::Value << dataset;
  y << YAML::Key << "split" << YAML::Value << split;
  y << YAML::Key << "steps" << YAML::Value << steps;
  if (!init_model.empty()) {
    y << YAML::Key << "init_model" << YAML::Value << init_model;
    y << YAML::Key << "init_steps" << YAML::Value << init_steps;
  }
  y << YAML::Key << "seed" << YAML::Value << seed;
  if (batch_size > 0) {
    y << YAML::Key << "batch_size" << YAML::Value << batch_size;
    y << YAML::Key << "world_size" << YAML::Value << world_size;
  }
  if (!training_matmul_dtype.empty())
    y << YAML::Key << "matmul_dtype" << YAML::Value << training_matmul_dtype;
  y << YAML::EndMap;
  y << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : metrics)
    y << YAML::Key << k << YAML::Value << v;
  y << YAML::EndMap << YAML::EndMap;
  std::ofstream out(path);
  if (!out)
    throw ModelError(path + ": cannot write the manifest");
  out << y.c_str() << "\n";
}

}  // namespace lidar_completion
