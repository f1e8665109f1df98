#include "lidar_completion/train/trainer.h"

#include <torch/torch.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>

#include "../model/model_io.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/sim/dataset.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

/// PCN's schedule of the fine-stage weight, at 10k/20k/50k of its 300k steps scaled to ours.
double alphaAt(long long step, long long steps) {
  const double f = static_cast<double>(step) / static_cast<double>(steps);
  return f < 0.1 ? 0.01 : f < 0.2 ? 0.1 : f < 0.5 ? 0.5 : 1.0;
}

double learningRateAt(const TrainConfig& c, long long step) {
  return std::max(c.min_learning_rate, c.learning_rate * std::pow(c.lr_decay, static_cast<double>(step / c.lr_decay_every)));
}

struct Batch {
  torch::Tensor partial, lengths, gt;
};

/// Partial inputs as a padded batch with lengths (no zero padding reaches the network or the
/// losses), ground truth as random subsets of the complete clouds.
Batch makeBatch(const std::vector<PointCloud>& partials, const std::vector<PointCloud>& completes, int max_input,
                int gt_points, std::mt19937_64& rng) {
  const std::size_t b = partials.size();
  std::vector<PointCloud> inputs;
  std::size_t longest = 1;
  for (const auto& p : partials) {
    inputs.push_back(sampleInput(p, static_cast<std::size_t>(max_input), rng));
    longest = std::max(longest, inputs.back().size());
  }
  Batch batch;
  batch.partial = torch::zeros({static_cast<std::int64_t>(b), static_cast<std::int64_t>(longest), 3});
  batch.lengths = torch::empty({static_cast<std::int64_t>(b)}, torch::kLong);
  batch.gt = torch::empty({static_cast<std::int64_t>(b), gt_points, 3});
  for (std::size_t i = 0; i < b; ++i) {
    float* p = batch.partial[static_cast<std::int64_t>(i)].data_ptr<float>();
    for (std::size_t k = 0; k < inputs[i].size(); ++k) {
      for (int c = 0; c < 3; ++c) p[3 * k + c] = static_cast<float>(inputs[i][k][c]);
    }
    batch.lengths[static_cast<std::int64_t>(i)] = static_cast<std::int64_t>(inputs[i].size());
    const PointCloud gt = sampleInput(completes[i], static_cast<std::size_t>(gt_points), rng);
    float* g = batch.gt[static_cast<std::int64_t>(i)].data_ptr<float>();
    for (int k = 0; k < gt_points; ++k) {
      const auto& q = gt[static_cast<std::size_t>(k) % gt.size()];
      for (int c = 0; c < 3; ++c) g[3 * k + c] = static_cast<float>(q[c]);
    }
  }
  return batch;
}

PointCloud toCloud(const torch::Tensor& t) {
  const torch::Tensor d = t.detach().to(torch::kDouble).contiguous();
  PointCloud out(static_cast<std::size_t>(d.size(0)));
  const double* p = d.data_ptr<double>();
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  return out;
}

void writeCurves(const fs::path& dir) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return;
  std::ofstream gp(dir / "curves.gp");
  gp << "set terminal pngcairo size 1000,600\nset output '" << (dir / "curves.png").string() << "'\n"
     << "set datafile separator ','\nset key autotitle columnhead\nset logscale y\nset grid\n"
     << "set xlabel 'step'\nset ylabel 'loss / CD-L1'\nset title 'training curves'\n"
     << "plot '" << (dir / "log.csv").string() << "' using 1:2 with lines title 'total loss', "
     << "'' using 1:3 with lines title 'coarse', '' using 1:4 with lines title 'fine', "
     << "'' using 1:($8 > 0 ? $8 : 1/0) with linespoints pt 7 lw 2 title 'val CD-L1'\n";
  gp.close();
  std::system(("gnuplot '" + (dir / "curves.gp").string() + "' 2>/dev/null").c_str());
}

}  // namespace

void TrainConfig::validate() const {
  auto fail = [](const std::string& m) { throw std::invalid_argument("train: " + m); };
  if (dataset.empty()) fail("dataset is required");
  if (out_dir.empty()) fail("out_dir is required");
  network.validate();
  if (network.architecture == "torchscript") fail("a TorchScript model cannot be trained here");
  makeLoss(loss);
  if (composition != "pcn" && composition != "sum") fail("composition must be pcn or sum, got " + composition);
  if (batch_size < 1) fail("batch_size must be >= 1");
  if (steps < 1) fail("steps must be >= 1");
  if (!(learning_rate > 0)) fail("learning_rate must be > 0");
  if (!(lr_decay > 0 && lr_decay <= 1)) fail("lr_decay must be in (0, 1]");
  if (lr_decay_every < 1) fail("lr_decay_every must be >= 1");
  if (gt_points < 1) fail("gt_points must be >= 1");
  if (val_every < 1 || checkpoint_every < 1) fail("val_every and checkpoint_every must be >= 1");
  if (val_samples < 1) fail("val_samples must be >= 1");
  if (num_threads < 1) fail("num_threads must be >= 1");
  if (!(partial_weight >= 0) || !(loss_scale > 0)) fail("partial_weight must be >= 0 and loss_scale > 0");
}

TrainConfig TrainConfig::fromYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": cannot read the training config (" + e.what() + ")");
  }
  TrainConfig c;
  try {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      if (key == "dataset") c.dataset = v.as<std::string>();
      else if (key == "out_dir") c.out_dir = v.as<std::string>();
      else if (key == "loss") c.loss = lossSpecFromYaml(v);
      else if (key == "network") {
        const std::string arch = v["architecture"] ? v["architecture"].as<std::string>() : "online";
        c.network = arch == "pcn" ? NetworkConfig::pcn() : arch == "foldingnet" ? NetworkConfig::foldingnet() : NetworkConfig::online();
        for (const auto& n : v) {
          const std::string k = n.first.as<std::string>();
          if (k == "architecture") continue;
          else if (k == "encoder1_hidden") c.network.encoder1_hidden = n.second.as<int>();
          else if (k == "encoder1_out") c.network.encoder1_out = n.second.as<int>();
          else if (k == "encoder2_hidden") c.network.encoder2_hidden = n.second.as<int>();
          else if (k == "global_features") c.network.global_features = n.second.as<int>();
          else if (k == "coarse_points") c.network.coarse_points = n.second.as<int>();
          else if (k == "coarse_hidden") c.network.coarse_hidden = n.second.as<int>();
          else if (k == "grid_size") c.network.grid_size = n.second.as<int>();
          else if (k == "grid_scale") c.network.grid_scale = n.second.as<double>();
          else if (k == "fold_hidden") c.network.fold_hidden = n.second.as<int>();
          else if (k == "max_input_points") c.network.max_input_points = n.second.as<int>();
          else throw std::invalid_argument(path + ": unknown network key '" + k + "'");
        }
      } else if (key == "composition") c.composition = v.as<std::string>();
      else if (key == "partial_weight") c.partial_weight = v.as<double>();
      else if (key == "loss_scale") c.loss_scale = v.as<double>();
      else if (key == "batch_size") c.batch_size = v.as<int>();
      else if (key == "steps") c.steps = v.as<long long>();
      else if (key == "learning_rate") c.learning_rate = v.as<double>();
      else if (key == "lr_decay") c.lr_decay = v.as<double>();
      else if (key == "lr_decay_every") c.lr_decay_every = v.as<long long>();
      else if (key == "min_learning_rate") c.min_learning_rate = v.as<double>();
      else if (key == "gt_points") c.gt_points = v.as<int>();
      else if (key == "val_every") c.val_every = v.as<long long>();
      else if (key == "val_samples") c.val_samples = v.as<int>();
      else if (key == "checkpoint_every") c.checkpoint_every = v.as<long long>();
      else if (key == "seed") c.seed = v.as<std::uint64_t>();
      else if (key == "num_threads") c.num_threads = v.as<int>();
      else throw std::invalid_argument(path + ": unknown key '" + key + "'");
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": bad value (" + e.what() + ")");
  } catch (const InvalidLossSpec& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  c.validate();
  return c;
}

TrainResult train(const TrainConfig& config, bool resume, const std::function<void(const TrainProgress&)>& progress) {
  config.validate();
  const auto t0 = std::chrono::steady_clock::now();
  at::set_num_threads(config.num_threads);
  torch::manual_seed(config.seed);
  const fs::path out(config.out_dir);
  fs::create_directories(out);
  const DatasetReader train_set = DatasetReader::open(config.dataset, "train");
  const DatasetReader val_set = DatasetReader::open(config.dataset, "val");
  if (train_set.samples().empty()) throw std::runtime_error(config.dataset + ": no training views");
  // All clouds in memory: a data set of this package is small (tens of MB).
  std::vector<PointCloud> partials, completes;
  std::map<std::string, PointCloud> complete_by_mesh;
  for (std::size_t i = 0; i < train_set.samples().size(); ++i) {
    partials.push_back(train_set.partial(i));
    auto& c = complete_by_mesh[train_set.samples()[i].mesh_id];
    if (c.empty()) c = train_set.complete(i);
    completes.push_back(c);
  }
  std::vector<PointCloud> val_partials, val_completes;
  for (std::size_t i = 0; i < val_set.samples().size() && static_cast<int>(i) < config.val_samples; ++i) {
    val_partials.push_back(val_set.partial(i));
    val_completes.push_back(val_set.complete(i));
  }

  CompletionNet net(config.network);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(config.learning_rate));
  const std::shared_ptr<const ChamferLoss> loss = makeLoss(config.loss);
  ChamferOptions chamfer;
  chamfer.nearest_neighbor.num_threads = config.num_threads;
  long long start_step = 0;
  const fs::path checkpoint = out / "checkpoint.pt";
  if (resume && fs::exists(checkpoint)) {
    torch::serialize::InputArchive archive;
    archive.load_from(checkpoint.string());
    torch::serialize::InputArchive model_archive, optimizer_archive;
    archive.read("model", model_archive);
    archive.read("optimizer", optimizer_archive);
    net->load(model_archive);
    optimizer.load(optimizer_archive);
    torch::Tensor step;
    archive.read("step", step);
    start_step = step.item<std::int64_t>();
  }
  std::ofstream log(out / "log.csv", resume && start_step > 0 ? std::ios::app : std::ios::trunc);
  if (start_step == 0) log << "step,loss,coarse,fine,partial,learning_rate,seconds_per_step,val_cd_l1\n";
  log << std::setprecision(8);

  TrainResult result;
  TrainProgress p;
  p.steps = config.steps;
  double step_seconds = 0;
  auto validate = [&]() {
    net->eval();
    torch::NoGradGuard no_grad;
    double sum = 0;
    for (std::size_t i = 0; i < val_partials.size(); ++i) {
      std::mt19937_64 rng(i);
      const PointCloud input = sampleInput(val_partials[i], static_cast<std::size_t>(config.network.max_input_points), rng);
      torch::Tensor x = torch::empty({1, static_cast<std::int64_t>(input.size()), 3});
      for (std::size_t k = 0; k < input.size(); ++k) {
        for (int c = 0; c < 3; ++c) x[0][static_cast<std::int64_t>(k)][c] = static_cast<float>(input[k][c]);
      }
      sum += chamferMetrics(toCloud(net->forward(x).fine[0]), val_completes[i], 0.01, chamfer.nearest_neighbor).cd_l1;
    }
    net->train();
    return val_partials.empty() ? -1.0 : sum / static_cast<double>(val_partials.size());
  };
  auto saveCheckpoint = [&](long long step) {
    torch::serialize::OutputArchive archive, model_archive, optimizer_archive;
    net->save(model_archive);
    optimizer.save(optimizer_archive);
    archive.write("model", model_archive);
    archive.write("optimizer", optimizer_archive);
    archive.write("step", torch::tensor(static_cast<std::int64_t>(step)));
    const fs::path tmp = out / "checkpoint.pt.tmp";
    archive.save_to(tmp.string());
    fs::rename(tmp, checkpoint);  // never a half-written checkpoint
  };

  net->train();
  const long long last_step = config.stop_after > 0 ? std::min(config.stop_after, config.steps) : config.steps;
  for (long long step = start_step; step < last_step; ++step) {
    const auto s0 = std::chrono::steady_clock::now();
    const double lr = learningRateAt(config, step);
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    // The batch depends only on (seed, step): a resumed run sees the same batches.
    std::mt19937_64 rng(config.seed * 1000003ull + static_cast<std::uint64_t>(step));
    std::vector<PointCloud> bp, bc;
    for (int b = 0; b < config.batch_size; ++b) {
      const std::size_t k = std::uniform_int_distribution<std::size_t>(0, partials.size() - 1)(rng);
      bp.push_back(partials[k]);
      bc.push_back(completes[k]);
    }
    const Batch batch = makeBatch(bp, bc, config.network.max_input_points, config.gt_points, rng);
    const NetworkOutput output = net->forward(batch.partial, batch.lengths);
    if (!torch::isfinite(output.fine).all().item<bool>() || !torch::isfinite(output.coarse).all().item<bool>()) {
      throw std::runtime_error("training stopped at step " + std::to_string(step) +
                               ": the network output is not finite (learning rate " + std::to_string(lr) +
                               "); lower learning_rate or check the data set");
    }
    const torch::Tensor coarse_gt = output.coarse.size(1) < batch.gt.size(1)
                                        ? batch.gt.narrow(1, 0, output.coarse.size(1))  // a random subset already
                                        : batch.gt;
    const torch::Tensor coarse_loss = (*loss)(output.coarse, coarse_gt, chamfer);
    const torch::Tensor fine_loss = (*loss)(output.fine, batch.gt, chamfer);
    torch::Tensor partial_loss = torch::zeros({});
    torch::Tensor total;
    if (config.composition == "pcn") {
      total = coarse_loss + alphaAt(step, config.steps) * fine_loss;
    } else {
      ChamferOptions one = chamfer;
      one.pred_lengths = batch.lengths;
      // One-sided partial -> fine: the lengths mark the partial's real points.
      partial_loss = loss->oneSided(batch.partial, output.fine, one);
      total = coarse_loss + fine_loss + config.partial_weight * partial_loss;
    }
    total = config.loss_scale * total;
    const double value = total.item<double>();
    if (!std::isfinite(value)) {
      throw std::runtime_error("training stopped at step " + std::to_string(step) + ": the loss is " +
                               std::to_string(value) + " (learning rate " + std::to_string(lr) +
                               "); lower learning_rate or check the data set");
    }
    optimizer.zero_grad();
    total.backward();
    optimizer.step();
    step_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    p.step = step + 1;
    p.loss = value;
    p.seconds_per_step = step_seconds;
    const bool do_val = (step + 1) % config.val_every == 0 || step + 1 == config.steps;
    if (do_val) {
      p.val_cd_l1 = validate();
      if (p.val_cd_l1 >= 0 && (result.best_val_cd_l1 < 0 || p.val_cd_l1 < result.best_val_cd_l1)) {
        result.best_val_cd_l1 = p.val_cd_l1;
      }
    }
    log << step + 1 << ',' << value << ',' << coarse_loss.item<double>() << ',' << fine_loss.item<double>() << ','
        << partial_loss.item<double>() << ',' << lr << ',' << step_seconds << ',' << (do_val ? p.val_cd_l1 : -1.0) << '\n';
    if ((step + 1) % config.checkpoint_every == 0) {
      log.flush();
      saveCheckpoint(step + 1);
    }
    if (progress) progress(p);
    result.final_loss = value;
  }
  log.flush();
  saveCheckpoint(last_step);
  if (last_step < config.steps) {
    result.steps = last_step;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;  // interrupted on purpose: resume with the same config
  }

  // The nearest-neighbour distance histogram of the trained model on training views: the
  // reference distribution p(d) for `lidar_completion distill`.
  {
    net->eval();
    torch::NoGradGuard no_grad;
    const double bin = 2e-4, d_max = 0.05;
    std::vector<double> counts(static_cast<std::size_t>(d_max / bin), 0.0);
    double total = 0;
    for (std::size_t i = 0; i < std::min<std::size_t>(partials.size(), 64); ++i) {
      std::mt19937_64 rng(i);
      const Batch one = makeBatch({partials[i]}, {completes[i]}, config.network.max_input_points, config.gt_points, rng);
      const PointCloud pred = toCloud(net->forward(one.partial).fine[0]);
      const auto nn = bidirectionalNearestNeighbors(pred, completes[i], chamfer.nearest_neighbor);
      for (const auto* side : {&nn.x_to_y_squared, &nn.y_to_x_squared}) {
        for (double d2 : *side) {
          const auto k = static_cast<std::size_t>(std::sqrt(d2) / bin);
          if (k < counts.size()) counts[k] += 1;
          total += 1;
        }
      }
    }
    std::ofstream hist(out / "histogram.csv");
    double inside = 0;
    for (double c : counts) inside += c;
    // p is the share of all nearest-neighbour distances (both directions) in each bin of width 2e-4;
    // distances beyond the last bin are counted in the comment line only.
    hist << "# nearest-neighbour distances of the trained model on training views, both directions; share beyond "
         << d_max << ": " << (total > 0 ? 1.0 - inside / total : 0.0) << "\n";
    hist << "d,p\n" << std::setprecision(8);
    for (std::size_t k = 0; k < counts.size(); ++k) hist << (static_cast<double>(k) + 0.5) * bin << ',' << counts[k] / std::max(1.0, total) << '\n';
  }
  ModelManifest manifest;
  manifest.loss_name = config.loss.name;
  manifest.loss_params = makeLoss(config.loss)->parameters();
  manifest.dataset = config.dataset;
  manifest.steps = config.steps;
  manifest.seed = static_cast<long long>(config.seed);
  if (result.best_val_cd_l1 >= 0) manifest.metrics["val_cd_l1_x1e3_best"] = 1e3 * result.best_val_cd_l1;
  manifest.metrics["val_cd_l1_x1e3_final"] = 1e3 * p.val_cd_l1;
  manifest.metrics["seconds_per_step"] = step_seconds;
  result.model_path = (out / "model.pt").string();
  saveNetwork(net, manifest, result.model_path);
  writeCurves(out);
  result.steps = config.steps;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.seconds_per_step = step_seconds;
  return result;
}

}  // namespace lidar_completion
