#include "lidar_completion/model/manifest.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

namespace lidar_completion {

int NetworkConfig::outputPoints() const {
  if (architecture == "foldingnet") return grid_size * grid_size;
  return coarse_points * grid_size * grid_size;
}

void NetworkConfig::validate() const {
  auto positive = [](int v, const char* name) {
    if (v < 1) throw ModelError(std::string("network.") + name + " must be >= 1, got " + std::to_string(v));
  };
  if (architecture != "online" && architecture != "pcn" && architecture != "foldingnet" && architecture != "torchscript") {
    throw ModelError("network.architecture '" + architecture + "' is unknown (valid: online, pcn, foldingnet, torchscript)");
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
  if (!(grid_scale > 0)) throw ModelError("network.grid_scale must be > 0");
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

NetworkConfig NetworkConfig::online() { return NetworkConfig{}; }

std::string manifestPathFor(const std::string& model_path) {
  std::filesystem::path p(model_path);
  p.replace_extension(".yaml");
  return p.string();
}

namespace {

void readNetwork(const YAML::Node& n, NetworkConfig& c) {
  auto get = [&](const char* key, auto& field) {
    if (n[key]) field = n[key].as<std::decay_t<decltype(field)>>();
  };
  get("architecture", c.architecture);
  get("encoder1_hidden", c.encoder1_hidden);
  get("encoder1_out", c.encoder1_out);
  get("encoder2_hidden", c.encoder2_hidden);
  get("global_features", c.global_features);
  get("coarse_points", c.coarse_points);
  get("coarse_hidden", c.coarse_hidden);
  get("grid_size", c.grid_size);
  get("grid_scale", c.grid_scale);
  get("fold_hidden", c.fold_hidden);
  get("max_input_points", c.max_input_points);
}

}  // namespace

ModelManifest ModelManifest::load(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ModelError(path + ": no model manifest (every model file needs one beside it)");
  ModelManifest m;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) throw ModelError(path + ": the manifest is not a YAML map");
    m.format_version = root["format_version"] ? root["format_version"].as<int>() : 0;
    if (m.format_version < 1 || m.format_version > kFormatVersion) {
      throw ModelError(path + ": manifest format_version " + std::to_string(m.format_version) +
                       " cannot be read by this build (reads 1.." + std::to_string(kFormatVersion) + ")");
    }
    if (!root["network"] || !root["network"].IsMap()) throw ModelError(path + ": no 'network' section");
    readNetwork(root["network"], m.network);
    if (!root["weights_file"]) throw ModelError(path + ": no 'weights_file'");
    m.weights_file = root["weights_file"].as<std::string>();
    m.weights_sha256 = root["weights_sha256"] ? root["weights_sha256"].as<std::string>() : "";
    if (root["frame"]) m.frame = root["frame"].as<std::string>();
    if (root["libtorch_version"]) m.libtorch_version = root["libtorch_version"].as<std::string>();
    if (const auto t = root["training"]) {
      if (t["loss"] && t["loss"]["name"]) m.loss_name = t["loss"]["name"].as<std::string>();
      if (t["loss"] && t["loss"]["params"]) {
        for (const auto& kv : t["loss"]["params"]) m.loss_params[kv.first.as<std::string>()] = kv.second.as<std::string>();
      }
      if (t["dataset"]) m.dataset = t["dataset"].as<std::string>();
      if (t["split"]) m.split = t["split"].as<std::string>();
      if (t["steps"]) m.steps = t["steps"].as<long long>();
      if (t["seed"]) m.seed = t["seed"].as<long long>();
    }
    if (const auto metrics = root["metrics"]) {
      for (const auto& kv : metrics) m.metrics[kv.first.as<std::string>()] = kv.second.as<double>();
    }
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": malformed manifest (" + e.what() + ")");
  }
  try {
    m.network.validate();
  } catch (const ModelError& e) {
    throw ModelError(path + ": " + e.what());
  }
  if (m.frame != "pcn_canonical") throw ModelError(path + ": frame '" + m.frame + "' is not supported (pcn_canonical)");
  return m;
}

void ModelManifest::save(const std::string& path) const {
  YAML::Emitter y;
  y << YAML::Comment("lidar_completion model manifest: read before the weights are loaded");
  y << YAML::BeginMap;
  y << YAML::Key << "format_version" << YAML::Value << format_version;
  y << YAML::Key << "network" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "architecture" << YAML::Value << network.architecture;
  y << YAML::Key << "encoder1_hidden" << YAML::Value << network.encoder1_hidden;
  y << YAML::Key << "encoder1_out" << YAML::Value << network.encoder1_out;
  y << YAML::Key << "encoder2_hidden" << YAML::Value << network.encoder2_hidden;
  y << YAML::Key << "global_features" << YAML::Value << network.global_features;
  y << YAML::Key << "coarse_points" << YAML::Value << network.coarse_points;
  y << YAML::Key << "coarse_hidden" << YAML::Value << network.coarse_hidden;
  y << YAML::Key << "grid_size" << YAML::Value << network.grid_size;
  y << YAML::Key << "grid_scale" << YAML::Value << network.grid_scale;
  y << YAML::Key << "fold_hidden" << YAML::Value << network.fold_hidden;
  y << YAML::Key << "max_input_points" << YAML::Value << network.max_input_points;
  y << YAML::Key << "output_points" << YAML::Value << network.outputPoints();
  y << YAML::EndMap;
  y << YAML::Key << "frame" << YAML::Value << frame;
  y << YAML::Key << "weights_file" << YAML::Value << weights_file;
  y << YAML::Key << "weights_sha256" << YAML::Value << weights_sha256;
  y << YAML::Key << "libtorch_version" << YAML::Value << libtorch_version;
  y << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "loss" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value << loss_name;
  y << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : loss_params) y << YAML::Key << k << YAML::Value << v;
  y << YAML::EndMap << YAML::EndMap;
  y << YAML::Key << "dataset" << YAML::Value << dataset;
  y << YAML::Key << "split" << YAML::Value << split;
  y << YAML::Key << "steps" << YAML::Value << steps;
  y << YAML::Key << "seed" << YAML::Value << seed;
  y << YAML::EndMap;
  y << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : metrics) y << YAML::Key << k << YAML::Value << v;
  y << YAML::EndMap << YAML::EndMap;
  std::ofstream out(path);
  if (!out) throw ModelError(path + ": cannot write the manifest");
  out << y.c_str() << "\n";
}

}  // namespace lidar_completion
