#include "batching.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "lidar_completion/core/sampling.h"
#include "lidar_completion/sim/dataset.h"

namespace lidar_completion {

Batch makeBatch(const std::vector<const PointCloud*>& partials,
                const std::vector<const PointCloud*>& completes, int max_input, int gt_points,
                std::mt19937_64& rng, bool with_padded, const std::vector<BoxProportions>& boxes) {
  const auto b = static_cast<std::int64_t>(partials.size());
  std::vector<PointCloud> inputs;
  std::int64_t total = 0, longest = 1;
  for (const PointCloud* p : partials) {
    inputs.push_back(randomSubset(*p, static_cast<std::size_t>(max_input), rng));
    total += static_cast<std::int64_t>(inputs.back().size());
    longest = std::max(longest, static_cast<std::int64_t>(inputs.back().size()));
  }
  Batch batch;
  batch.packed = torch::empty({total, 3});
  batch.lengths = torch::empty({b}, torch::kLong);
  batch.gt = torch::empty({b, gt_points, 3});
  if (with_padded)
    batch.padded = torch::zeros({b, longest, 3});
  float* packed = batch.packed.data_ptr<float>();
  for (std::int64_t i = 0; i < b; ++i) {
    const PointCloud& input = inputs[static_cast<std::size_t>(i)];
    float* padded = with_padded ? batch.padded[i].data_ptr<float>() : nullptr;
    for (std::size_t k = 0; k < input.size(); ++k) {
      for (int c = 0; c < 3; ++c) {
        *packed++ = static_cast<float>(input[k][c]);
        if (padded)
          padded[3 * k + c] = static_cast<float>(input[k][c]);
      }
    }
    batch.lengths[i] = static_cast<std::int64_t>(input.size());
    const PointCloud gt = randomSubset(*completes[static_cast<std::size_t>(i)],
                                       static_cast<std::size_t>(gt_points), rng);
    float* g = batch.gt[i].data_ptr<float>();
    for (int k = 0; k < gt_points; ++k) {
      const auto& q = gt[static_cast<std::size_t>(k) % gt.size()];
      for (int c = 0; c < 3; ++c)
        g[3 * k + c] = static_cast<float>(q[c]);
    }
  }
  if (!boxes.empty())
    batch.box = boxTensor(boxes);
  return batch;
}

at::Tensor boxTensor(const std::vector<BoxProportions>& boxes) {
  torch::Tensor t = torch::empty({static_cast<std::int64_t>(boxes.size()), 2});
  float* out = t.data_ptr<float>();
  for (const BoxProportions& b : boxes) {
    *out++ = static_cast<float>(b.width);
    *out++ = static_cast<float>(b.height);
  }
  return t;
}

BoxNoiseDraw BoxNoiseDraw::sample(const TrainConfig& config, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  BoxNoiseDraw d;
  d.along = config.box_noise_along * normal(rng);
  d.across = config.box_noise_across * normal(rng);
  d.scale = std::exp(config.box_noise_log_scale * normal(rng));
  d.yaw = config.box_noise_yaw_deg * M_PI / 180 * normal(rng);
  if (std::uniform_real_distribution<double>(0, 1)(rng) < config.box_flip_probability)
    d.yaw += M_PI;
  return d;
}

PointCloud BoxNoiseDraw::apply(const PointCloud& cloud) const {
  // A turn about the up axis (y) in the x-z plane, as a box's yaw turns the car on the ground.
  const double c = std::cos(yaw), s = std::sin(yaw);
  PointCloud out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) {
    out.emplace_back(scale * (c * p.x() + s * p.z()) + along, scale * p.y(),
                     scale * (-s * p.x() + c * p.z()) + across);
  }
  return out;
}

Batch shardOf(const Batch& batch, std::int64_t first, std::int64_t count) {
  if (first == 0 && count == batch.lengths.size(0))
    return batch;
  const std::int64_t row = batch.lengths.narrow(0, 0, first).sum().item<std::int64_t>();
  Batch shard;
  shard.lengths = batch.lengths.narrow(0, first, count).clone();
  shard.packed = batch.packed.narrow(0, row, shard.lengths.sum().item<std::int64_t>()).clone();
  shard.gt = batch.gt.narrow(0, first, count).clone();
  if (batch.padded.defined())
    shard.padded = batch.padded.narrow(0, first, count).clone();
  if (batch.box.defined())
    shard.box = batch.box.narrow(0, first, count).clone();
  return shard;
}

std::vector<std::string> chooseSourceMeshes(const std::vector<DatasetSample>& train,
                                            int source_meshes, std::uint64_t source_mesh_seed) {
  std::set<std::string> names;
  for (const DatasetSample& s : train)
    names.insert(s.source_mesh);
  std::vector<std::string> order(names.begin(), names.end());
  if (source_meshes == 0)
    return order;
  if (static_cast<std::size_t>(source_meshes) > order.size())
    throw std::invalid_argument("source_meshes: " + std::to_string(source_meshes) +
                                " asked for, the training split has " +
                                std::to_string(order.size()) + " source meshes");
  // Fisher-Yates on the engine's raw output (std::shuffle's draws differ between libraries).
  std::mt19937_64 rng(source_mesh_seed);
  for (std::size_t i = order.size() - 1; i > 0; --i)
    std::swap(order[i], order[rng() % (i + 1)]);
  order.resize(static_cast<std::size_t>(source_meshes));
  std::sort(order.begin(), order.end());
  return order;
}

TrainingData loadTrainingData(const TrainConfig& config) {
  const CompleteSurface surface = parseCompleteSurface(config.complete_surface, "complete_surface");
  const DatasetReader train_set = DatasetReader::open(config.dataset, "train", surface);
  const DatasetReader val_set = DatasetReader::open(config.dataset, "val", surface);
  if (train_set.samples().empty())
    throw std::runtime_error(config.dataset + ": no training views");
  TrainingData data;
  for (const std::string& name :
       chooseSourceMeshes(train_set.samples(), config.source_meshes, config.source_mesh_seed))
    data.views_per_source_mesh[name] = 0;
  std::map<std::string, std::size_t> mesh_index;
  for (std::size_t i = 0; i < train_set.samples().size(); ++i) {
    const auto chosen = data.views_per_source_mesh.find(train_set.samples()[i].source_mesh);
    if (chosen == data.views_per_source_mesh.end())
      continue;
    ++chosen->second;
    data.partials.push_back(train_set.partial(i));
    if (config.network.box_input)  // the others read no box file
      data.boxes.push_back(train_set.boxProportions(i));
    const auto [it, inserted] =
        mesh_index.emplace(train_set.samples()[i].mesh_id, data.completes.size());
    if (inserted) {
      data.completes.push_back(train_set.complete(i));
      data.views_of.emplace_back();
    }
    data.views_of[it->second].push_back(data.partials.size() - 1);
    data.complete_of.push_back(it->second);
  }
  // Validation views spread evenly over the set (it is ordered by mesh), so every validation
  // mesh is seen.
  const std::size_t n_val = val_set.samples().size();
  const std::size_t take =
      std::min<std::size_t>(n_val, static_cast<std::size_t>(config.val_samples));
  std::map<std::string, PointCloud> val_complete;
  for (std::size_t k = 0; k < take; ++k) {
    const std::size_t i = k * n_val / take;
    data.val_partials.push_back(val_set.partial(i));
    if (config.network.box_input)
      data.val_boxes.push_back(val_set.boxProportions(i));
    auto& c = val_complete[val_set.samples()[i].mesh_id];
    if (c.empty())
      c = val_set.complete(i);
    data.val_completes.push_back(c);
  }
  return data;
}

}  // namespace lidar_completion
