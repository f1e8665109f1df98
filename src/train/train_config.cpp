#include "lidar_completion/train/train_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace lidar_completion {

void TrainConfig::validate() const {
  auto fail = [](const std::string& m) { throw std::invalid_argument("train: " + m); };
  if (dataset.empty())
    fail("dataset is required");
  if (out_dir.empty())
    fail("out_dir is required");
  if (source_meshes < 0)
    fail("source_meshes must be >= 0 (0 = all), got " + std::to_string(source_meshes));
  network.validate();
  if (network.architecture == "torchscript")
    fail("a TorchScript model cannot be trained here");
  makeLoss(loss);
  if (composition != "pcn" && composition != "sum")
    fail("composition must be pcn or sum, got " + composition);
  if (batch_size < 1)
    fail("batch_size must be >= 1");
  if (steps < 1)
    fail("steps must be >= 1");
  if (!(learning_rate > 0))
    fail("learning_rate must be > 0");
  if (!(lr_decay > 0 && lr_decay <= 1))
    fail("lr_decay must be in (0, 1]");
  if (lr_decay_every < 1)
    fail("lr_decay_every must be >= 1");
  if (!(weight_decay >= 0 && weight_decay * learning_rate < 1))
    fail("weight_decay must be finite, >= 0 and below 1 / learning_rate, got " +
         std::to_string(weight_decay));
  if (average_from_step < 0 || average_from_step >= steps)
    fail("average_from_step must be in [0, steps) (0 = no weight averaging), got " +
         std::to_string(average_from_step));
  if (average_every < 1)
    fail("average_every must be >= 1, got " + std::to_string(average_every));
  if (!(average_learning_rate >= 0) || !std::isfinite(average_learning_rate))
    fail("average_learning_rate must be finite and >= 0 (0 = the schedule's), got " +
         std::to_string(average_learning_rate));
  auto sigma = [&](double v, double max, const char* key) {
    if (!(v >= 0 && v <= max))
      fail(std::string(key) + " must be in [0, " + std::to_string(max) + "], got " +
           std::to_string(v));
  };
  sigma(box_noise_along, 0.5, "box_noise_along");
  sigma(box_noise_across, 0.5, "box_noise_across");
  sigma(box_noise_log_scale, 0.5, "box_noise_log_scale");
  sigma(box_noise_yaw_deg, 45, "box_noise_yaw_deg");
  sigma(box_flip_probability, 1, "box_flip_probability");
  sigma(box_proportion_noise, 0.5, "box_proportion_noise");
  sigma(merge_views_probability, 1, "merge_views_probability");
  if (merge_views_max < 2 || merge_views_max > 16)
    fail("merge_views_max must be in [2, 16], got " + std::to_string(merge_views_max));
  // The same names as sim's parseCompleteSurface, checked here without the sim library (the
  // fuzz target of the training YAML builds this file alone).
  if (complete_surface != "mesh" && complete_surface != "visible")
    fail("complete_surface must be mesh or visible, got '" + complete_surface + "'");
  if (gt_points < 1)
    fail("gt_points must be >= 1");
  if (coarse_gt_points < 0 || coarse_gt_points > gt_points)
    fail("coarse_gt_points must be in [0, gt_points], got " + std::to_string(coarse_gt_points));
  if (val_every < 1 || checkpoint_every < 1)
    fail("val_every and checkpoint_every must be >= 1");
  if (val_samples < 1)
    fail("val_samples must be >= 1");
  if (num_threads < 1)
    fail("num_threads must be >= 1");
  if (!isTrainingMatmulDtype(training_matmul_dtype))
    fail("training_matmul_dtype must be float32 or bfloat16, got '" + training_matmul_dtype + "'");
  if (stop_after < 0)
    fail("stop_after must be >= 0");
  if (!(partial_weight >= 0) || !(loss_scale > 0))
    fail("partial_weight must be >= 0 and loss_scale > 0");
  if (!(repulsion_weight >= 0) || !std::isfinite(repulsion_weight))
    fail("repulsion_weight must be finite and >= 0, got " + std::to_string(repulsion_weight));
  if (!(repulsion_radius > 0 && repulsion_radius <= 1))
    fail("repulsion_radius must be in (0, 1], got " + std::to_string(repulsion_radius));
  if (!(aux_weight >= 0) || !std::isfinite(aux_weight))
    fail("aux_weight must be finite and >= 0, got " + std::to_string(aux_weight));
  if (!(low_band_weight >= 0) || !std::isfinite(low_band_weight))
    fail("low_band_weight must be finite and >= 0, got " + std::to_string(low_band_weight));
  if (!(low_band > 0 && low_band <= 1))
    fail("low_band must be in (0, 1], got " + std::to_string(low_band));
  if (!(low_band_miss_weight >= 0) || !std::isfinite(low_band_miss_weight))
    fail("low_band_miss_weight must be finite and >= 0, got " +
         std::to_string(low_band_miss_weight));
  if (!(low_band_miss_margin >= 0 && low_band_miss_margin < 1))
    fail("low_band_miss_margin must be in [0, 1), got " + std::to_string(low_band_miss_margin));
  try {
    makeLoss(aux_loss);
  } catch (const std::exception& e) {
    fail(std::string("aux_loss: ") + e.what());
  }
}

namespace {

using KeyReader = std::function<void(TrainConfig&, const YAML::Node&)>;

/// A reader of one scalar field: the key's value converted to the field's type.
template <typename T>
KeyReader field(T TrainConfig::*member) {
  return [member](TrainConfig& c, const YAML::Node& v) { c.*member = v.as<T>(); };
}

/// Every key of a training config and how it is read: one table, so a new field is one line.
const std::map<std::string, KeyReader>& trainKeys() {
  static const std::map<std::string, KeyReader> keys{
      {"dataset", field(&TrainConfig::dataset)},
      {"out_dir", field(&TrainConfig::out_dir)},
      {"init_model", field(&TrainConfig::init_model)},
      {"source_meshes", field(&TrainConfig::source_meshes)},
      {"source_mesh_seed", field(&TrainConfig::source_mesh_seed)},
      {"loss", [](TrainConfig& c, const YAML::Node& v) { c.loss = lossSpecFromYaml(v); }},
      {"network",
       [](TrainConfig& c, const YAML::Node& v) { c.network = NetworkConfig::fromYaml(v); }},
      {"composition", field(&TrainConfig::composition)},
      {"partial_weight", field(&TrainConfig::partial_weight)},
      {"loss_scale", field(&TrainConfig::loss_scale)},
      {"repulsion_weight", field(&TrainConfig::repulsion_weight)},
      {"repulsion_radius", field(&TrainConfig::repulsion_radius)},
      {"aux_loss", [](TrainConfig& c, const YAML::Node& v) { c.aux_loss = lossSpecFromYaml(v); }},
      {"aux_weight", field(&TrainConfig::aux_weight)},
      {"low_band_weight", field(&TrainConfig::low_band_weight)},
      {"low_band", field(&TrainConfig::low_band)},
      {"low_band_two_sided", field(&TrainConfig::low_band_two_sided)},
      {"low_band_miss_weight", field(&TrainConfig::low_band_miss_weight)},
      {"low_band_miss_margin", field(&TrainConfig::low_band_miss_margin)},
      {"batch_size", field(&TrainConfig::batch_size)},
      {"steps", field(&TrainConfig::steps)},
      {"learning_rate", field(&TrainConfig::learning_rate)},
      {"lr_decay", field(&TrainConfig::lr_decay)},
      {"lr_decay_every", field(&TrainConfig::lr_decay_every)},
      {"min_learning_rate", field(&TrainConfig::min_learning_rate)},
      {"weight_decay", field(&TrainConfig::weight_decay)},
      {"average_from_step", field(&TrainConfig::average_from_step)},
      {"average_every", field(&TrainConfig::average_every)},
      {"average_learning_rate", field(&TrainConfig::average_learning_rate)},
      {"box_noise_along", field(&TrainConfig::box_noise_along)},
      {"box_noise_across", field(&TrainConfig::box_noise_across)},
      {"box_noise_log_scale", field(&TrainConfig::box_noise_log_scale)},
      {"box_noise_yaw_deg", field(&TrainConfig::box_noise_yaw_deg)},
      {"box_flip_probability", field(&TrainConfig::box_flip_probability)},
      {"box_proportion_noise", field(&TrainConfig::box_proportion_noise)},
      {"merge_views_probability", field(&TrainConfig::merge_views_probability)},
      {"merge_views_max", field(&TrainConfig::merge_views_max)},
      {"complete_surface", field(&TrainConfig::complete_surface)},
      {"gt_points", field(&TrainConfig::gt_points)},
      {"coarse_gt_points", field(&TrainConfig::coarse_gt_points)},
      {"val_every", field(&TrainConfig::val_every)},
      {"val_samples", field(&TrainConfig::val_samples)},
      {"checkpoint_every", field(&TrainConfig::checkpoint_every)},
      {"seed", field(&TrainConfig::seed)},
      {"num_threads", field(&TrainConfig::num_threads)},
      {"packed_inputs", field(&TrainConfig::packed_inputs)},
      {"tune_allocator", field(&TrainConfig::tune_allocator)},
      {"training_matmul_dtype", field(&TrainConfig::training_matmul_dtype)}};
  return keys;
}

/// Reads one `key: value` of `path` into `c`; errors name the file and the key.
void readKey(TrainConfig& c, const YAML::Node& key_node, const YAML::Node& value,
             const std::string& path) {
  const std::string key = key_node.as<std::string>();
  const auto reader = trainKeys().find(key);
  if (reader == trainKeys().end())
    throw std::invalid_argument(path + ": unknown key '" + key + "'");
  try {
    reader->second(c, value);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": " + key + ": bad value (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {  // a loss spec or the network's keys
    throw std::invalid_argument(path + ": " + key + ": " + e.what());
  }
}

}  // namespace

TrainConfig TrainConfig::fromYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": cannot read the training config (" + e.what() + ")");
  }
  TrainConfig c;
  try {
    for (const auto& kv : root)
      readKey(c, kv.first, kv.second, path);
  } catch (const YAML::Exception& e) {  // a document that is not a map of keys
    throw std::invalid_argument(path + ": not a map of training keys (" + e.what() + ")");
  }
  // The whole config's checks name the file too, the network's included (a fuzzing run found
  // `network: {architecture: online, input_seeds: 64}` escaping without it).
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return c;
}

}  // namespace lidar_completion
