#include "lidar_completion/train/trainer.h"

#include <torch/torch.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include "batching.h"
#include "checkpoint.h"
#include "data_parallel.h"
#include "lidar_completion/core/folder_lock.h"
#include "lidar_completion/core/gnuplot.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/parse_number.h"
#include "lidar_completion/core/sampling.h"
#include "lidar_completion/losses/distillation.h"
#include "lidar_completion/losses/low_band.h"
#include "lidar_completion/losses/repulsion.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/model/network_io.h"
#include "lidar_completion/sim/dataset.h"
#include "lidar_completion/tensor/cloud_tensor.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

/// PCN's schedule of the fine-stage weight, at 10k/20k/50k of its 300k steps scaled to ours.
double alphaAt(long long step, long long steps) {
  const double f = static_cast<double>(step) / static_cast<double>(steps);
  return f < 0.1 ? 0.01 : f < 0.2 ? 0.1 : f < 0.5 ? 0.5 : 1.0;
}

double learningRateAt(const TrainConfig& c, long long step) {
  if (c.averagesWeights() && step >= c.average_from_step && c.average_learning_rate > 0)
    return c.average_learning_rate;
  return std::max(
      c.min_learning_rate,
      c.learning_rate * std::pow(c.lr_decay, static_cast<double>(step / c.lr_decay_every)));
}

void writeCurves(const fs::path& dir) {
  if (!gnuplotAvailable())
    return;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,600\nset output '" << (dir / "curves.png").string()
     << "'\n"
     << "set datafile separator ','\nset key autotitle columnhead\nset logscale y\nset grid\n"
     << "set xlabel 'step'\nset ylabel 'loss / CD-L1'\nset title 'training curves'\n"
     << "plot '" << (dir / "log.csv").string() << "' using 1:2 with lines title 'total loss', "
     << "'' using 1:3 with lines title 'coarse', '' using 1:4 with lines title 'fine', "
     << "'' using 1:($8 > 0 ? $8 : 1/0) with linespoints pt 7 lw 2 title 'val CD-L1'\n";
  runGnuplot((dir / "curves.gp").string(), gp.str(), /*quiet=*/true);
}

double seconds(std::chrono::steady_clock::time_point& since) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - since).count();
  since = now;
  return s;
}

/// Network, optimiser and loss of one run, with the step, validation and checkpoints.
class TrainingRun {
 public:
  TrainingRun(const TrainConfig& config, const TrainingData& data)
      : config_(config),
        data_(data),
        net_(config.network),
        optimizer_(net_->parameters(), torch::optim::AdamOptions(config.learning_rate)),
        loss_(makeLoss(config.loss)),
        aux_loss_(config.aux_weight > 0 ? makeLoss(config.aux_loss) : nullptr) {
    chamfer_.nearest_neighbor.num_threads = config.num_threads;
    net_->setTrainingMatmulDtype(config.training_matmul_dtype == "bfloat16" ? torch::kBFloat16
                                                                            : torch::kFloat);
  }

  StepTimes step(long long step, TrainProgress& p);
  /// Mean CD-L1 over the validation views: of the weight average when there is one.
  double validate();
  void saveCheckpoint(const fs::path& path, long long step) {
    lidar_completion::saveCheckpoint(path, step, *net_, optimizer_, average_);
  }
  long long loadCheckpoint(const fs::path& path) {
    return lidar_completion::loadCheckpoint(path, *net_, optimizer_, average_);
  }
  /// After the optimiser's step that ends step `done` (1-based): a snapshot when it is one of
  /// the averaging's steps.
  void averageWeights(long long done) {
    if (config_.averagesWeights() && done > config_.average_from_step &&
        (done - config_.average_from_step) % config_.average_every == 0)
      average_.add(net_->parameters());
  }
  /// The saved model's weights: the mean of the snapshots where the run averages and has any,
  /// swapped in for good (the run is over). A run without averaging keeps its last weights even
  /// where its checkpoint holds a mean (the last iterate of a continued run; the mean stays in
  /// the checkpoint).
  void useAveragedWeights() {
    if (config_.averagesWeights() && average_.count() > 0)
      average_.swapInto(net_->parameters());
  }
  long long averagedSnapshots() const { return config_.averagesWeights() ? average_.count() : 0; }
  /// TrainConfig::init_model: that model's weights in place of the random ones.
  void initFromModel(const std::string& model_path);
  void writeHistogram(const fs::path& path);
  CompletionNet& net() { return net_; }
  /// Data parallel: this run is one rank of `dp` (null: a single process).
  void setDataParallel(DataParallel* dp) { dp_ = dp; }

 private:
  double validateCurrentWeights();
  NetworkOutput forward(const Batch& batch) {
    if (config_.packed_inputs)
      return net_->forwardPacked(batch.packed, batch.lengths, batch.box);
    return net_->forward(batch.padded, batch.lengths, batch.box);
  }
  Batch batchFor(long long step);
  /// TrainConfig::merge_views_*: some of the batch's inputs merged with other views of their
  /// mesh, into `merged` (reserved: bp points into it).
  void mergeViews(long long step, const std::vector<std::size_t>& chosen,
                  std::vector<const PointCloud*>& bp, std::vector<PointCloud>& merged) const;

  const TrainConfig& config_;
  const TrainingData& data_;
  CompletionNet net_;
  torch::optim::Adam optimizer_;
  std::shared_ptr<const ChamferLoss> loss_;
  std::shared_ptr<const ChamferLoss> aux_loss_;  ///< null when aux_weight is 0
  ChamferOptions chamfer_;
  DataParallel* dp_ = nullptr;
  WeightAverage average_;  ///< empty unless TrainConfig::averagesWeights
};

/// The network's keys as "key: value" lines, in the manifest's order.
std::vector<std::string> networkLines(const NetworkConfig& network) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  network.toYaml(y);
  y << YAML::EndMap;
  std::vector<std::string> lines;
  std::istringstream in(y.c_str());
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

void TrainingRun::initFromModel(const std::string& model_path) {
  const std::string what = "train: init_model " + model_path + ": ";
  const ModelManifest manifest = [&] {
    try {
      return readCheckedManifest(model_path);
    } catch (const ModelError& e) {
      throw std::invalid_argument(what + e.what());
    }
  }();
  const std::string mismatch = initNetworkMismatch(config_.network, manifest.network);
  if (!mismatch.empty()) {
    throw std::invalid_argument(what + "its network is not the config's (" + mismatch +
                                "): set `network` to the model's");
  }
  // Into this run's network, as a checkpoint's weights are (the optimiser keeps its tensors).
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(model_path);
    net_->load(archive);
  } catch (const std::exception& e) {
    throw std::invalid_argument(what +
                                "the weights do not fit its manifest's network: " + e.what());
  }
}

void TrainingRun::mergeViews(long long step, const std::vector<std::size_t>& chosen,
                             std::vector<const PointCloud*>& bp,
                             std::vector<PointCloud>& merged) const {
  // A stream of its own, as the box noise's: the other draws stay those of a run without it.
  std::mt19937_64 rng(config_.seed * 1000039ull + static_cast<std::uint64_t>(step));
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  merged.reserve(bp.size());
  for (std::size_t b = 0; b < bp.size(); ++b) {
    const std::vector<std::size_t>& views = data_.views_of[data_.complete_of[chosen[b]]];
    if (coin(rng) >= config_.merge_views_probability || views.size() < 2)
      continue;
    const int others = std::uniform_int_distribution<int>(1, config_.merge_views_max - 1)(rng);
    PointCloud cloud = *bp[b];
    std::uniform_int_distribution<std::size_t> pick(0, views.size() - 1);
    for (int o = 0; o < others; ++o) {
      std::size_t v = views[pick(rng)];
      while (v == chosen[b])  // another view, not the input again (the mesh has two or more)
        v = views[pick(rng)];
      cloud.insert(cloud.end(), data_.partials[v].begin(), data_.partials[v].end());
    }
    bp[b] = &merged.emplace_back(std::move(cloud));
  }
}

Batch TrainingRun::batchFor(long long step) {
  // The batch depends only on (seed, step): a resumed run sees the same batches.
  std::mt19937_64 rng(config_.seed * 1000003ull + static_cast<std::uint64_t>(step));
  std::vector<const PointCloud*> bp, bc;
  std::vector<BoxProportions> boxes;
  std::vector<std::size_t> chosen;
  for (int b = 0; b < config_.batch_size; ++b) {
    const std::size_t k =
        std::uniform_int_distribution<std::size_t>(0, data_.partials.size() - 1)(rng);
    chosen.push_back(k);
    bp.push_back(&data_.partials[k]);
    bc.push_back(&data_.completes[data_.complete_of[k]]);
    if (config_.network.box_input)
      boxes.push_back(data_.boxes[k]);
  }
  if (config_.box_proportion_noise > 0) {  // boxes is empty without box_input
    // A stream of its own too, so that the other draws stay those of a run without it.
    std::mt19937_64 box_rng(config_.seed * 1000037ull + static_cast<std::uint64_t>(step));
    std::normal_distribution<double> normal(0.0, config_.box_proportion_noise);
    for (BoxProportions& box : boxes) {
      box.width *= std::exp(normal(box_rng));
      box.height *= std::exp(normal(box_rng));
    }
  }
  std::vector<PointCloud> merged_partials;
  if (config_.merge_views_probability > 0)
    mergeViews(step, chosen, bp, merged_partials);
  // Box noise from a stream of its own: without it the batches are those of earlier versions.
  std::vector<PointCloud> moved_partials, moved_completes;
  if (config_.boxNoise()) {
    std::mt19937_64 noise_rng(config_.seed * 1000033ull + static_cast<std::uint64_t>(step));
    moved_partials.reserve(bp.size());  // no reallocation: bp and bc point into them
    moved_completes.reserve(bc.size());
    for (std::size_t b = 0; b < bp.size(); ++b) {
      const BoxNoiseDraw draw = BoxNoiseDraw::sample(config_, noise_rng);
      bp[b] = &moved_partials.emplace_back(draw.apply(*bp[b]));
      bc[b] = &moved_completes.emplace_back(draw.apply(*bc[b]));
    }
  }
  const bool padded = !config_.packed_inputs || config_.composition == "sum";
  const Batch batch =
      makeBatch(bp, bc, config_.network.max_input_points, config_.gt_points, rng, padded, boxes);
  if (!dp_)
    return batch;
  const std::int64_t per_rank = config_.batch_size / dp_->worldSize();
  return shardOf(batch, per_rank * dp_->rank(), per_rank);
}

StepTimes TrainingRun::step(long long step, TrainProgress& p) {
  StepTimes t;
  auto clock = std::chrono::steady_clock::now();
  const double lr = learningRateAt(config_, step);
  for (auto& group : optimizer_.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  const Batch batch = batchFor(step);
  t.data = seconds(clock);
  const NetworkOutput output = forward(batch);
  t.forward = seconds(clock);
  if (!torch::isfinite(output.fine).all().item<bool>() ||
      !torch::isfinite(output.coarse).all().item<bool>()) {
    throw std::runtime_error("training stopped at step " + std::to_string(step) +
                             ": the network output is not finite (learning rate " +
                             std::to_string(lr) + "); lower learning_rate or check the data set");
  }
  const std::int64_t coarse_gt_points =
      std::min(config_.coarse_gt_points > 0 ? config_.coarse_gt_points : output.coarse.size(1),
               batch.gt.size(1));
  const torch::Tensor coarse_gt =
      batch.gt.narrow(1, 0, coarse_gt_points);  // the ground truth is a random subset already
  const torch::Tensor coarse_loss = (*loss_)(output.coarse, coarse_gt, chamfer_);
  const torch::Tensor fine_loss = (*loss_)(output.fine, batch.gt, chamfer_);
  torch::Tensor partial_loss = torch::zeros({});
  torch::Tensor total;
  if (config_.composition == "pcn") {
    total = coarse_loss + alphaAt(step, config_.steps) * fine_loss;
  } else {
    ChamferOptions one = chamfer_;
    one.pred_lengths = batch.lengths;
    // One-sided partial -> fine: the lengths mark the partial's real points.
    partial_loss = loss_->oneSided(batch.padded, output.fine, one);
    total = coarse_loss + fine_loss + config_.partial_weight * partial_loss;
  }
  if (config_.repulsion_weight > 0)
    total = total + config_.repulsion_weight * repulsionLoss(output.fine, config_.repulsion_radius);
  if (aux_loss_)
    total = total + config_.aux_weight * (*aux_loss_)(output.fine, batch.gt, chamfer_);
  if (config_.low_band_weight > 0) {
    const auto term = config_.low_band_two_sided ? lowBandChamferLoss : lowBandPrecisionLoss;
    total =
        total + config_.low_band_weight * term(output.fine, batch.gt, config_.low_band, chamfer_);
  }
  if (config_.low_band_miss_weight > 0) {
    total = total +
            config_.low_band_miss_weight * lowBandMissLoss(output.fine, batch.gt, config_.low_band,
                                                           config_.low_band_miss_margin, chamfer_);
  }
  total = config_.loss_scale * total;
  const double value = total.item<double>();
  if (!std::isfinite(value)) {
    throw std::runtime_error("training stopped at step " + std::to_string(step) + ": the loss is " +
                             std::to_string(value) + " (learning rate " + std::to_string(lr) +
                             "); lower learning_rate or check the data set");
  }
  t.loss = seconds(clock);
  optimizer_.zero_grad();
  total.backward();
  t.backward = seconds(clock);
  // The logged losses are the global batch's: means over the ranks' equal shards.
  std::vector<double> losses{value, coarse_loss.item<double>(), fine_loss.item<double>(),
                             partial_loss.item<double>()};
  if (dp_) {
    dp_->heartbeat(step);
    dp_->averageGradients(net_->parameters(), losses, step);
    t.allreduce = seconds(clock);
  }
  if (config_.weight_decay > 0) {  // decoupled, as AdamW: before the step, not in the gradient
    torch::NoGradGuard no_grad;
    for (auto& parameter : net_->parameters())
      parameter.mul_(1.0 - lr * config_.weight_decay);
  }
  optimizer_.step();
  t.optimizer = seconds(clock);
  p.loss = losses[0];
  p.coarse = losses[1];
  p.fine = losses[2];
  p.partial = losses[3];
  p.learning_rate = lr;
  return t;
}

double TrainingRun::validate() {
  // With a weight average, the mean is what is validated (and what the run will save).
  const bool averaged = config_.averagesWeights() && average_.count() > 0;
  if (averaged)
    average_.swapInto(net_->parameters());
  const double value = validateCurrentWeights();
  if (averaged)
    average_.swapInto(net_->parameters());
  return value;
}

double TrainingRun::validateCurrentWeights() {
  net_->eval();
  torch::NoGradGuard no_grad;
  double sum = 0;
  for (std::size_t i = 0; i < data_.val_partials.size(); ++i) {
    std::mt19937_64 rng(i);
    const PointCloud input = randomSubset(
        data_.val_partials[i], static_cast<std::size_t>(config_.network.max_input_points), rng);
    const torch::Tensor x = cloudToTensor(input, /*single_precision=*/true);
    const torch::Tensor box =
        config_.network.box_input ? boxTensor({data_.val_boxes[i]}) : torch::Tensor();
    sum += chamferMetrics(tensorToCloud(net_->forward(x, {}, box).fine[0]), data_.val_completes[i],
                          0.01, chamfer_.nearest_neighbor)
               .cd_l1;
  }
  net_->train();
  return data_.val_partials.empty() ? -1.0 : sum / static_cast<double>(data_.val_partials.size());
}

/// The nearest-neighbour distance histogram of the trained model on training views: the
/// reference distribution p(d) for `lidar_completion distill`.
void TrainingRun::writeHistogram(const fs::path& path) {
  net_->eval();
  torch::NoGradGuard no_grad;
  DistanceHistogram histogram;
  const std::size_t views = std::min<std::size_t>(data_.partials.size(), 64);
  for (std::size_t v = 0; v < views; ++v) {
    const std::size_t i = v * data_.partials.size() / views;  // spread over meshes and variants
    const PointCloud& complete = data_.completes[data_.complete_of[i]];
    std::mt19937_64 rng(i);
    const Batch one =
        makeBatch({&data_.partials[i]}, {&complete}, config_.network.max_input_points,
                  config_.gt_points, rng, false,
                  config_.network.box_input ? std::vector<BoxProportions>{data_.boxes[i]}
                                            : std::vector<BoxProportions>{});
    const PointCloud pred =
        tensorToCloud(net_->forwardPacked(one.packed, one.lengths, one.box).fine[0]);
    const auto nn = bidirectionalNearestNeighbors(pred, complete, chamfer_.nearest_neighbor);
    histogram.addSquared(nn.x_to_y_squared);
    histogram.addSquared(nn.y_to_x_squared);
  }
  histogram.write(path.string());
  net_->train();
}

void writeLogRow(std::ofstream& log, const TrainProgress& p, const StepTimes& t, bool validated) {
  log << p.step << ',' << p.loss << ',' << p.coarse << ',' << p.fine << ',' << p.partial << ','
      << p.learning_rate << ',' << p.seconds_per_step << ',' << (validated ? p.val_cd_l1 : -1.0)
      << ',' << t.data << ',' << t.forward << ',' << t.loss << ',' << t.backward << ','
      << t.optimizer << ',' << t.allreduce << '\n';
}

}  // namespace

namespace {

std::unique_ptr<DataParallel> joinDataParallel(const TrainConfig& config,
                                               const DistributedConfig& distributed) {
  if (!distributed.enabled())
    return nullptr;
  distributed.validate();
  if (config.batch_size % distributed.world_size != 0) {
    throw std::invalid_argument("train: batch_size " + std::to_string(config.batch_size) +
                                " is the global batch and must be divisible by the world size " +
                                std::to_string(distributed.world_size));
  }
  return std::make_unique<DataParallel>(distributed);
}

/// The step to start from: the checkpoint's with `resume`, else 0 (with init_model's weights
/// where one is given); across ranks, every rank must have resumed from rank 0's step, and a
/// fresh start takes rank 0's initial weights.
long long startingStep(TrainingRun& run, const fs::path& checkpoint, bool resume, DataParallel* dp,
                       const std::string& init_model) {
  const long long step = resume && fs::exists(checkpoint) ? run.loadCheckpoint(checkpoint) : 0;
  if (step == 0 && !init_model.empty())
    run.initFromModel(init_model);
  if (!dp)
    return step;
  const long long lead = dp->broadcastValue(step);
  if (lead != step) {
    throw std::runtime_error("distributed: rank " + std::to_string(dp->rank()) +
                             " resumed from step " + std::to_string(step) + " but rank 0 from " +
                             std::to_string(lead) + " (" + checkpoint.string() +
                             "): give every rank the same checkpoint");
  }
  if (step == 0)
    dp->broadcastParameters(run.net()->parameters());
  return step;
}

constexpr const char* kLogHeader =
    "step,loss,coarse,fine,partial,learning_rate,seconds_per_step,val_cd_l1,data_s,forward_s,"
    "loss_s,backward_s,optimizer_s,allreduce_s";

/// What a resumed run knows of its steps before the checkpoint, read back from its log.
struct LogHistory {
  double best_val_cd_l1 = -1, last_val_cd_l1 = -1, seconds_per_step = 0;
};

/// Rewrites log.csv as the header and one whole row per step up to `step` (the checkpoint's).
/// A run killed after its last checkpoint wrote rows past it, perhaps a torn last line; resumed
/// from the checkpoint, it would append those steps again, and the torn line would swallow the
/// next row. Of a step logged twice (by an earlier resume) the later row is kept.
LogHistory trimLogTo(const fs::path& path, long long step) {
  std::map<long long, std::string> rows;
  std::ifstream in(path);
  std::string line;
  const std::string header = kLogHeader;
  const auto commas = std::count(header.begin(), header.end(), ',');
  while (std::getline(in, line)) {
    if (std::count(line.begin(), line.end(), ',') != commas)
      continue;  // a torn or glued line
    const std::optional<double> row_step = parseWholeNumber(line.substr(0, line.find(',')));
    if (row_step && *row_step >= 1 && *row_step <= static_cast<double>(step))
      rows[static_cast<long long>(*row_step)] = line;
  }
  LogHistory history;
  std::string kept = header + "\n";
  for (const auto& [row_step, row] : rows) {
    std::vector<std::string> field;
    std::stringstream fields(row);
    for (std::string f; std::getline(fields, f, ',');)
      field.push_back(f);
    const double val = parseWholeNumber(field[7]).value_or(-1);
    if (val >= 0) {
      history.last_val_cd_l1 = val;
      if (history.best_val_cd_l1 < 0 || val < history.best_val_cd_l1)
        history.best_val_cd_l1 = val;
    }
    history.seconds_per_step = parseWholeNumber(field[6]).value_or(0);
    kept += row + "\n";
  }
  writeFileAtomically(path.string(), kept);
  return history;
}

/// "source_mesh views" per line: the meshes a run trained on and their views, variants included.
std::string meshViewLines(const TrainingData& data) {
  std::string text;
  for (const auto& [mesh, views] : data.views_per_source_mesh)
    text += mesh + " " + std::to_string(views) + "\n";
  return text;
}

std::ofstream openLog(const fs::path& out, long long start_step, bool lead) {
  if (!lead)
    return {};
  std::ofstream log(out / "log.csv", start_step > 0 ? std::ios::app : std::ios::trunc);
  if (start_step == 0)
    log << kLogHeader << "\n";
  log << std::setprecision(8);
  return log;
}

/// The steps behind a fine-tune's initial weights (ModelManifest::init_steps), read from
/// init_model's manifest as the run ends; 0 without one, or when it is gone by then (a model
/// shipped over it), with a note.
long long initLineageSteps(const std::string& init_model) {
  if (init_model.empty())
    return 0;
  try {
    const ModelManifest init = readCheckedManifest(init_model);
    return init.lineageSteps();
  } catch (const ModelError& e) {
    std::cerr << "train: init_model " << init_model
              << " cannot be read now; its steps are not recorded (init_steps 0): " << e.what()
              << "\n";
    return 0;
  }
}

/// The terms TrainConfig adds to the loss, as the manifest records them (ModelManifest::
/// loss_terms), so that a model's manifest says what it was trained with beyond its loss.
std::map<std::string, std::string> addedLossTerms(const TrainConfig& config) {
  std::map<std::string, std::string> terms;
  const auto text = [](const auto&... parts) {
    std::ostringstream out;
    (out << ... << parts);
    return out.str();
  };
  if (config.repulsion_weight > 0)
    terms["repulsion"] =
        text("weight ", config.repulsion_weight, ", radius ", config.repulsion_radius);
  if (config.aux_weight > 0)
    terms["aux"] = text(config.aux_loss.name, ", weight ", config.aux_weight);
  if (config.low_band_weight > 0)
    terms["low_band"] = text("weight ", config.low_band_weight, ", band ", config.low_band,
                             config.low_band_two_sided ? ", two-sided" : ", precision half");
  if (config.low_band_miss_weight > 0)
    terms["low_band_miss"] = text("weight ", config.low_band_miss_weight, ", band ",
                                  config.low_band, ", margin ", config.low_band_miss_margin);
  return terms;
}

void saveModel(const TrainConfig& config, const TrainProgress& p, TrainResult& result,
               TrainingRun& run, int world_size) {
  const fs::path out(config.out_dir);
  run.useAveragedWeights();  // the model, its histogram and its manifest are the mean's
  run.writeHistogram(out / "histogram.csv");
  ModelManifest manifest;
  manifest.loss_name = config.loss.name;
  manifest.loss_params = makeLoss(config.loss)->parameters();
  manifest.loss_terms = addedLossTerms(config);
  manifest.dataset = config.dataset;
  manifest.init_model = config.init_model;
  manifest.init_steps = initLineageSteps(config.init_model);
  manifest.steps = config.steps;
  manifest.seed = static_cast<long long>(config.seed);
  manifest.batch_size = config.batch_size;
  manifest.world_size = world_size;
  manifest.training_matmul_dtype = config.training_matmul_dtype;
  if (result.best_val_cd_l1 >= 0)
    manifest.metrics["val_cd_l1_x1e3_best"] = 1e3 * result.best_val_cd_l1;
  manifest.metrics["val_cd_l1_x1e3_final"] = 1e3 * p.val_cd_l1;
  manifest.metrics["seconds_per_step"] = p.seconds_per_step;
  if (run.averagedSnapshots() > 0)
    manifest.metrics["averaged_snapshots"] = static_cast<double>(run.averagedSnapshots());
  result.model_path = (out / "model.pt").string();
  saveNetwork(run.net(), manifest, result.model_path);
  writeCurves(out);
}

/// The products' dtype this CPU can honour: bfloat16 only where its products accumulate in
/// float32; otherwise float32 with a warning, and the manifest records float32.
TrainConfig withUsableMatmulDtype(TrainConfig config) {
  if (config.training_matmul_dtype == "bfloat16" && !bfloat16ProductsAccumulateInFloat()) {
    std::fprintf(stderr,
                 "train: warning: training_matmul_dtype bfloat16, but this CPU's bfloat16 "
                 "products accumulate in bfloat16 (no AVX-512: 7-18%% off on long sums, and slower "
                 "than float32); training with float32 products\n");
    config.training_matmul_dtype = "float32";
  }
  return config;
}

}  // namespace

std::string initNetworkMismatch(const NetworkConfig& wanted, const NetworkConfig& model) {
  const std::vector<std::string> w = networkLines(wanted), m = networkLines(model);
  for (std::size_t i = 0; i < std::max(w.size(), m.size()); ++i) {
    const std::string want = i < w.size() ? w[i] : "(none)";
    const std::string found = i < m.size() ? m[i] : "(none)";
    if (want != found)
      return "the model has '" + found + "', the config '" + want + "'";
  }
  return {};
}

TrainResult train(const TrainConfig& requested, bool resume,
                  const std::function<void(const TrainProgress&)>& progress,
                  const DistributedConfig& distributed) {
  requested.validate();
  const TrainConfig config = withUsableMatmulDtype(requested);
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<DataParallel> dp = joinDataParallel(config, distributed);
  const bool lead = !dp || dp->rank() == 0;  // writes the log, checkpoints and the model
  if (config.tune_allocator)
    tuneAllocatorForTorch();
  setComputeThreads(config.num_threads);
  torch::manual_seed(config.seed);
  const fs::path out(config.out_dir);
  fs::create_directories(out);
  // One lead per run folder: a second run on it would interleave log rows and checkpoints.
  std::optional<FolderLock> folder_lock;
  if (lead)
    folder_lock.emplace(out.string(), FolderLock::Wait::kFail, "training run");
  const TrainingData data = loadTrainingData(config);
  if (lead)  // what a data-scaling run saw (every source mesh when source_meshes is 0)
    writeFileAtomically((out / "train_meshes.txt").string(), meshViewLines(data));
  TrainingRun run(config, data);
  run.setDataParallel(dp.get());
  const fs::path checkpoint = out / "checkpoint.pt";
  const long long start_step = startingStep(run, checkpoint, resume, dp.get(), config.init_model);
  const LogHistory history =
      lead && start_step > 0 ? trimLogTo(out / "log.csv", start_step) : LogHistory{};
  std::ofstream log = openLog(out, start_step, lead);

  TrainResult result;
  result.best_val_cd_l1 = history.best_val_cd_l1;
  TrainProgress p;
  p.steps = config.steps;
  p.val_cd_l1 = history.last_val_cd_l1;
  p.seconds_per_step = history.seconds_per_step;
  const long long last_step =
      config.stop_after > 0 ? std::min(config.stop_after, config.steps) : config.steps;
  for (long long step = start_step; step < last_step; ++step) {
    const StepTimes t = run.step(step, p);
    run.averageWeights(step + 1);
    p.step = step + 1;
    p.seconds_per_step = t.total();
    p.times = t;
    const bool do_val = lead && ((step + 1) % config.val_every == 0 || step + 1 == config.steps);
    if (do_val) {
      p.val_cd_l1 = run.validate();
      if (p.val_cd_l1 >= 0 && (result.best_val_cd_l1 < 0 || p.val_cd_l1 < result.best_val_cd_l1)) {
        result.best_val_cd_l1 = p.val_cd_l1;
      }
    }
    if (lead) {
      writeLogRow(log, p, t, do_val);
      if ((step + 1) % config.checkpoint_every == 0) {
        log.flush();
        run.saveCheckpoint(checkpoint, step + 1);
      }
    }
    if (progress)
      progress(p);
    result.final_loss = p.loss;
  }
  if (lead) {
    log.flush();
    run.saveCheckpoint(checkpoint, last_step);
  }
  result.steps = last_step;
  result.seconds_per_step = p.seconds_per_step;
  if (lead && last_step == config.steps)  // else interrupted on purpose: resume with the config
    saveModel(config, p, result, run, dp ? dp->worldSize() : 1);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace lidar_completion
