// The trainer on a few pairs of the small mesh package, and the evaluator on hand-made cases.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/core/folder_lock.h"
#include "lidar_completion/core/gnuplot.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/losses/distillation.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/model/manifest.h"
#include "lidar_completion/model/network_io.h"
#include "lidar_completion/sim/dataset.h"
#include "lidar_completion/sim/kitti.h"
#include "lidar_completion/train/evaluator.h"
#include "lidar_completion/train/trainer.h"
#include "test_util.h"
// White-box: the box noise's draws, checkpoints and the weight average (private to the train
// layer).
#include "../src/train/batching.h"
#include "../src/train/checkpoint.h"
#include "../src/train/weight_average.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

const fs::path& smallDataset() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("lc_train_ds_" + std::to_string(::getpid()));
    MeshLibraryConfig lc;
    lc.catalogue = std::string(LC_SOURCE_DIR) + "/config/meshes.yaml";
    lc.sources = {"opencity"};
    const MeshLibrary library = MeshLibrary::load(lc);
    DatasetConfig dc;
    dc.out_dir = d.string();
    dc.views_per_mesh = 6;
    dc.complete_points = 1024;
    dc.num_threads = 2;
    buildDataset(library,
                 loadLaserCalibration(std::string(LC_SOURCE_DIR) +
                                      "/config/sensors/hdl64e_s2.1_calibration.json"),
                 dc);
    return d;
  }();
  return dir;
}

TrainConfig smallConfig(const std::string& out) {
  TrainConfig c;
  c.dataset = smallDataset().string();
  c.out_dir = out;
  c.network.encoder1_hidden = 16;
  c.network.encoder1_out = 32;
  c.network.encoder2_hidden = 32;
  c.network.global_features = 64;
  c.network.coarse_points = 32;
  c.network.coarse_hidden = 64;
  c.network.grid_size = 2;
  c.network.fold_hidden = 32;
  c.batch_size = 4;
  c.steps = 60;
  c.learning_rate = 3e-3;
  c.lr_decay_every = 1000;
  c.gt_points = 512;
  c.val_every = 30;
  c.val_samples = 4;
  c.checkpoint_every = 30;
  c.loss.name = "landau";
  return c;
}

std::vector<std::string> readLines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

/// One column of a training log.csv, step by step (0 step, 1 loss, 2 coarse, 3 fine, ...).
std::vector<double> logColumn(const fs::path& log, int column) {
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    for (int k = 0; k <= column; ++k)
      std::getline(fields, field, ',');
    out.push_back(std::stod(field));
  }
  return out;
}

std::vector<double> losses(const fs::path& log) {
  return logColumn(log, 1);
}

/// A folder of this test process under the temp folder (`prefix` + pid), with whatever an
/// earlier process left there removed; not created (the trainer and the data set builder do).
fs::path freshRunDir(const std::string& prefix) {
  const fs::path dir = fs::temp_directory_path() / (prefix + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

/// Two runs' logs hold `steps` rows each with the same loss step by step, within `relative`.
void expectSameLosses(const fs::path& log_a, const fs::path& log_b, std::size_t steps,
                      double relative) {
  const auto la = losses(log_a), lb = losses(log_b);
  ASSERT_EQ(la.size(), steps);
  ASSERT_EQ(lb.size(), steps);
  for (std::size_t i = 0; i < steps; ++i)
    EXPECT_NEAR(la[i], lb[i], relative * std::abs(la[i])) << "step " << i + 1;
}

TEST(Trainer, AShortRunLowersTheLossAndWritesEverything) {
  const fs::path out = freshRunDir("lc_train_");
  TrainConfig config = smallConfig(out.string());
  config.composition = "sum";  // exercises the partial -> output term as well
  config.partial_weight = 0.5;
  const TrainResult r = train(config, false);
  EXPECT_EQ(r.steps, 60);
  const auto l = losses(out / "log.csv");
  ASSERT_EQ(l.size(), 60u);
  double first = 0, last = 0;
  for (int i = 0; i < 10; ++i) {
    first += l[static_cast<std::size_t>(i)];
    last += l[l.size() - 1 - static_cast<std::size_t>(i)];
  }
  EXPECT_LT(last, 0.8 * first) << "first 10 steps " << first / 10 << ", last 10 " << last / 10;
  for (const char* f : {"model.pt", "model.yaml", "checkpoint.pt", "histogram.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  if (gnuplotAvailable()) {
    EXPECT_GT(fs::file_size(out / "curves.png"), 1000u) << "the training curves";
  }
  EXPECT_GT(r.best_val_cd_l1, 0.0);
  // The histogram is a distribution over distances.
  std::ifstream hist(out / "histogram.csv");
  std::string line;
  std::getline(hist, line);
  ASSERT_EQ(line.rfind("# nearest-neighbour distances", 0), 0u) << line;
  const double beyond = std::stod(line.substr(line.rfind(':') + 1));
  std::getline(hist, line);
  EXPECT_EQ(line, "d,p");
  double total = 0;
  while (std::getline(hist, line))
    total += std::stod(line.substr(line.find(',') + 1));
  EXPECT_NEAR(total + beyond, 1.0, 1e-6);
  EXPECT_GT(total, 0.0);
  // distill reads it.
  EXPECT_NO_THROW(DistanceDistribution::fromHistogram((out / "histogram.csv").string()));
  fs::remove_all(out);
}

TEST(Trainer, ResumeContinuesWhereTheCheckpointStopped) {
  const fs::path a = freshRunDir("lc_train_a_");
  const fs::path b = freshRunDir("lc_train_b_");
  TrainConfig full = smallConfig(a.string());
  full.steps = 40;
  full.checkpoint_every = 20;
  train(full, false);
  TrainConfig half = smallConfig(b.string());
  half.steps = 40;
  half.checkpoint_every = 20;
  half.stop_after = 20;  // as if killed after the checkpoint of step 20
  EXPECT_EQ(train(half, false).steps, 20);
  half.stop_after = 0;
  train(half, true);
  expectSameLosses(a / "log.csv", b / "log.csv", 40, 1e-4);
  fs::remove_all(a);
  fs::remove_all(b);
}

// A second run on a folder that a run is writing fails at once, naming the folder, and leaves
// the folder as it was; once the holder is gone the run trains.
TEST(Trainer, ASecondRunOnTheSameFolderIsRefused) {
  const fs::path out = freshRunDir("lc_train_busy_");
  fs::create_directories(out);
  TrainConfig config = smallConfig(out.string());
  config.steps = 4;
  {
    const FolderLock other_run(out.string(), FolderLock::Wait::kFail, "training run");
    try {
      train(config, true);
      ADD_FAILURE() << "trained into a locked folder";
    } catch (const FolderBusy& e) {
      EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out / "log.csv"));
    EXPECT_FALSE(fs::exists(out / "checkpoint.pt"));
  }
  EXPECT_EQ(train(config, true).steps, 4);
  EXPECT_TRUE(fs::exists(out / "model.pt"));
  fs::remove_all(out);
}

// A run killed some steps after its last checkpoint, its log ending in a torn line, resumes
// as an uninterrupted run: one row per step, the same losses, and the manifest's validation
// figures over the whole run (not only the steps after the resume).
TEST(Trainer, AResumeAfterAKillKeepsOneLogRowPerStep) {
  const fs::path a = freshRunDir("lc_train_ka_");
  const fs::path b = freshRunDir("lc_train_kb_");
  TrainConfig full = smallConfig(a.string());
  full.steps = 40;
  full.checkpoint_every = 20;
  full.val_every = 10;
  train(full, false);
  TrainConfig run = full;
  run.out_dir = b.string();
  run.stop_after = 20;
  train(run, false);
  fs::copy_file(b / "checkpoint.pt", b / "step20.pt");
  run.stop_after = 30;  // the run goes on to step 30, then is killed before its next checkpoint
  train(run, true);
  fs::rename(b / "step20.pt", b / "checkpoint.pt");
  std::ofstream(b / "log.csv", std::ios::app) << "31,0.0";  // the row being written at the kill
  run.stop_after = 0;
  train(run, true);
  const auto steps = logColumn(b / "log.csv", 0);
  ASSERT_EQ(steps.size(), 40u);
  for (std::size_t i = 0; i < steps.size(); ++i)
    EXPECT_EQ(steps[i], static_cast<double>(i + 1));
  expectSameLosses(a / "log.csv", b / "log.csv", 40, 1e-4);
  const ModelManifest ma = ModelManifest::load((a / "model.yaml").string());
  const ModelManifest mb = ModelManifest::load((b / "model.yaml").string());
  for (const char* key : {"val_cd_l1_x1e3_best", "val_cd_l1_x1e3_final"}) {
    ASSERT_TRUE(mb.metrics.count(key)) << key;
    EXPECT_NEAR(mb.metrics.at(key), ma.metrics.at(key), 1e-3 * ma.metrics.at(key)) << key;
  }
  // Resumed once more at its last step, a finished run only saves its model again.
  train(run, true);
  EXPECT_EQ(logColumn(b / "log.csv", 0).size(), 40u);
  const ModelManifest again = ModelManifest::load((b / "model.yaml").string());
  // (read back from the log's 8 significant digits)
  EXPECT_NEAR(again.metrics.at("val_cd_l1_x1e3_final"), mb.metrics.at("val_cd_l1_x1e3_final"),
              1e-6 * mb.metrics.at("val_cd_l1_x1e3_final"));
  EXPECT_GT(again.metrics.at("seconds_per_step"), 0.0);
  fs::remove_all(a);
  fs::remove_all(b);
}

// Packed inputs (the default) train as the padded path does: the same losses step by step
// within float tolerance, for the online and the seeded network.
TEST(Trainer, PackedAndPaddedInputsGiveTheSameRun) {
  for (const std::string arch : {"online", "seeded"}) {
    SCOPED_TRACE(arch);
    const fs::path a = freshRunDir("lc_train_pk_");
    const fs::path b = freshRunDir("lc_train_pd_");
    TrainConfig packed = smallConfig(a.string());
    if (arch == "seeded") {
      packed.network.architecture = "seeded";
      packed.network.input_seeds = 8;
    }
    packed.steps = 15;
    TrainConfig padded = packed;
    padded.out_dir = b.string();
    padded.packed_inputs = false;
    train(packed, false);
    train(padded, false);
    expectSameLosses(a / "log.csv", b / "log.csv", 15, 1e-3);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

// Decoupled weight decay shrinks the weights: the same run with it ends with smaller weights than
// without, and the losses of its first step (before any decay acts on the output) are the same.
TEST(Trainer, WeightDecayShrinksTheWeights) {
  const fs::path a = freshRunDir("lc_train_wd0_");
  const fs::path b = freshRunDir("lc_train_wd_");
  TrainConfig plain = smallConfig(a.string());
  plain.steps = 6;
  TrainConfig decayed = plain;
  decayed.out_dir = b.string();
  decayed.weight_decay = 50;  // 5% per step at learning rate 1e-3: large, to be seen in 6 steps
  const auto squaredNorm = [](const TrainResult& r) {
    ModelManifest manifest;
    double sum = 0;
    for (const auto& p : loadNetwork(r.model_path, manifest)->parameters())
      sum += p.pow(2).sum().item<double>();
    return sum;
  };
  const double without = squaredNorm(train(plain, false));
  const double with = squaredNorm(train(decayed, false));
  EXPECT_LT(with, 0.8 * without);
  EXPECT_EQ(losses(a / "log.csv").front(), losses(b / "log.csv").front());
  fs::remove_all(a);
  fs::remove_all(b);
}

// A fine-tune starts from the given model's weights, not from its own seed's random ones, and its
// manifest says where it started; a model of another network is refused, naming the key.
TEST(Trainer, AFineTuneStartsFromTheGivenModel) {
  const fs::path a = freshRunDir("lc_train_base_");
  const fs::path b = freshRunDir("lc_train_tuned_");
  TrainConfig base = smallConfig(a.string());
  base.steps = 4;
  const TrainResult first = train(base, false);
  TrainConfig tuned = base;
  tuned.out_dir = b.string();
  tuned.seed = 7;  // other random weights than the base run's
  tuned.steps = 1;
  tuned.learning_rate = tuned.min_learning_rate = 1e-30;  // a step that moves nothing
  tuned.init_model = first.model_path;
  const TrainResult second = train(tuned, false);
  ModelManifest ma, mb;
  const auto pa = loadNetwork(first.model_path, ma)->named_parameters();
  const auto pb = loadNetwork(second.model_path, mb)->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& p : pa)
    EXPECT_TRUE(torch::allclose(p.value(), pb[p.key()], 1e-6, 1e-7)) << p.key();
  EXPECT_EQ(mb.init_model, first.model_path);
  EXPECT_EQ(mb.steps, 1);
  EXPECT_EQ(mb.init_steps, 4);  // the base run's: the weights trained 5 steps in all
  EXPECT_EQ(mb.lineageSteps(), 5);
  EXPECT_EQ(ma.init_steps, 0);
  EXPECT_TRUE(ma.init_model.empty());
  // Interrupted and resumed, a fine-tune is the uninterrupted one: it resumes from its
  // checkpoint's weights, not from init_model's again.
  const fs::path c = freshRunDir("lc_train_tuned_whole_");
  const fs::path d = freshRunDir("lc_train_tuned_part_");
  TrainConfig whole = base;
  whole.out_dir = c.string();
  whole.seed = 7;
  whole.steps = 6;
  whole.init_model = first.model_path;
  TrainConfig part = whole;
  part.out_dir = d.string();
  part.stop_after = 3;
  train(whole, false);
  train(part, false);
  part.stop_after = 0;
  train(part, true);
  EXPECT_EQ(losses(c / "log.csv"), losses(d / "log.csv"));
  tuned.out_dir = freshRunDir("lc_train_tuned_bad_").string();
  tuned.network.coarse_points = 16;
  try {
    train(tuned, false);
    ADD_FAILURE() << "a model of another network was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coarse_points"), std::string::npos) << e.what();
  }
  tuned.network = base.network;
  tuned.init_model = (a / "no_such_model.pt").string();
  try {
    train(tuned, false);
    ADD_FAILURE() << "a missing model was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("init_model"), std::string::npos) << e.what();
  }
  for (const auto& dir : {a, b, c, d, fs::path(tuned.out_dir)})
    fs::remove_all(dir);
}

TEST(WeightAverage, IsTheMeanOfItsSnapshotsAndSwapsBack) {
  torch::Tensor w = torch::full({2, 3}, 1.0f);
  torch::Tensor b = torch::full({3}, -2.0f);
  const std::vector<torch::Tensor> parameters{w, b};
  WeightAverage average;
  EXPECT_THROW(average.swapInto(parameters), std::logic_error);  // nothing to swap in yet
  for (float value : {1.0f, 2.0f, 6.0f}) {
    w.fill_(value);
    b.fill_(-value);
    average.add(parameters);
  }
  EXPECT_EQ(average.count(), 3);
  average.swapInto(parameters);
  EXPECT_TRUE(torch::allclose(w, torch::full({2, 3}, 3.0f)));
  EXPECT_TRUE(torch::allclose(b, torch::full({3}, -3.0f)));
  EXPECT_EQ(w.scalar_type(), torch::kFloat);  // the parameters keep their dtype
  average.swapInto(parameters);               // back: the last snapshot's values
  EXPECT_TRUE(torch::allclose(w, torch::full({2, 3}, 6.0f)));
  EXPECT_THROW(average.add({w}), std::logic_error);  // another network's parameters
}

/// The parameters of the network in a training checkpoint.
std::vector<torch::Tensor> checkpointParameters(const TrainConfig& config, const fs::path& file) {
  CompletionNet net(config.network);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(1e-3));
  WeightAverage ignored;
  loadCheckpoint(file, *net, optimizer, ignored);
  std::vector<torch::Tensor> out;
  for (const auto& p : net->parameters())
    out.push_back(p.detach().clone());
  return out;
}

// Weight averaging: snapshots every average_every steps after average_from_step at the constant
// rate; the saved model is the snapshots' mean, the same when the run is interrupted and resumed
// (the mean lives in the checkpoint); resumed without averaging, the run saves its last weights.
TEST(Trainer, TheSavedModelIsTheMeanOfTheSnapshotsAndSurvivesAResume) {
  const fs::path a = freshRunDir("lc_train_swa_a_");
  const fs::path b = freshRunDir("lc_train_swa_b_");
  TrainConfig config = smallConfig(a.string());
  config.steps = 30;
  config.checkpoint_every = 5;
  config.average_from_step = 10;
  config.average_every = 5;
  config.average_learning_rate = 5e-4;
  TrainConfig interrupted = config;
  interrupted.out_dir = b.string();
  std::vector<std::vector<torch::Tensor>> snapshots;  // the weights at steps 15, 20, 25, 30
  for (long long stop : {15, 20, 25, 30}) {
    interrupted.stop_after = stop;
    train(interrupted, stop > 15);
    snapshots.push_back(checkpointParameters(config, b / "checkpoint.pt"));
  }
  interrupted.stop_after = 0;
  train(interrupted, true);  // a finished run resumed at its last step saves its model
  train(config, false);      // the same run without interruption
  const auto learning_rates = logColumn(a / "log.csv", 5);
  EXPECT_NEAR(learning_rates[9], 3e-3, 1e-9);  // step 10: the schedule's
  EXPECT_NEAR(learning_rates[10], 5e-4, 1e-12);
  for (const fs::path& run : {a, b}) {
    SCOPED_TRACE(run.string());
    ModelManifest manifest;
    const auto saved = loadNetwork((run / "model.pt").string(), manifest)->parameters();
    EXPECT_EQ(manifest.metrics.at("averaged_snapshots"), 4.0);
    ASSERT_EQ(saved.size(), snapshots[0].size());
    for (std::size_t i = 0; i < saved.size(); ++i) {
      const torch::Tensor mean =
          (snapshots[0][i] + snapshots[1][i] + snapshots[2][i] + snapshots[3][i]) / 4;
      // b's own snapshots; a is the same run uninterrupted (threads: the losses within 1e-4)
      const double tolerance = run == b ? 1e-5 : 1e-3;
      EXPECT_TRUE(torch::allclose(saved[i], mean, tolerance, 1e-2 * tolerance))
          << "parameter " << i;
    }
    EXPECT_FALSE(torch::allclose(saved[0], snapshots[3][0])) << "the mean is not the last";
  }
  TrainConfig last = interrupted;
  last.average_from_step = 0;  // the control: the same checkpoint, its last weights
  train(last, true);
  ModelManifest manifest;
  const auto saved = loadNetwork((b / "model.pt").string(), manifest)->parameters();
  EXPECT_EQ(manifest.metrics.count("averaged_snapshots"), 0u);
  EXPECT_TRUE(torch::allclose(saved[0], snapshots[3][0], 1e-6, 1e-8));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(BoxNoise, ADrawIsTheSimilarityAFittedBoxMakes) {
  const PointCloud cloud{{0.5, 0.1, 0.2}, {-0.4, 0.3, -0.1}, {0.1, -0.2, 0.05}};
  std::mt19937_64 rng(3);
  TrainConfig config;
  EXPECT_FALSE(config.boxNoise());
  const BoxNoiseDraw none = BoxNoiseDraw::sample(config, rng);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    EXPECT_LT((none.apply(cloud)[i] - cloud[i]).norm(), 1e-12);
  config.box_flip_probability = 1;  // front and back swapped: x and z change sign, up stays
  const PointCloud flipped = BoxNoiseDraw::sample(config, rng).apply(cloud);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_NEAR(flipped[i].x(), -cloud[i].x(), 1e-12);
    EXPECT_NEAR(flipped[i].y(), cloud[i].y(), 1e-12);
    EXPECT_NEAR(flipped[i].z(), -cloud[i].z(), 1e-12);
  }
  config.box_flip_probability = 0.3;
  config.box_noise_along = 0.04;
  config.box_noise_across = 0.01;
  config.box_noise_log_scale = 0.05;
  config.box_noise_yaw_deg = 2;
  double along = 0, along_sq = 0, flips = 0;
  const int draws = 4000;
  for (int k = 0; k < draws; ++k) {
    const BoxNoiseDraw d = BoxNoiseDraw::sample(config, rng);
    along += d.along;
    along_sq += d.along * d.along;
    flips += std::fabs(std::remainder(d.yaw, 2 * M_PI)) > M_PI / 2;
    // A similarity: every distance scales by d.scale, and the up coordinate only scales.
    const PointCloud moved = d.apply(cloud);
    EXPECT_NEAR((moved[0] - moved[1]).norm(), d.scale * (cloud[0] - cloud[1]).norm(), 1e-12);
    EXPECT_NEAR(moved[2].y(), d.scale * cloud[2].y(), 1e-12);
  }
  EXPECT_NEAR(along / draws, 0, 0.003);
  EXPECT_NEAR(std::sqrt(along_sq / draws), 0.04, 0.002);
  EXPECT_NEAR(flips / draws, 0.3, 0.03);
}

TEST(Trainer, BoxNoiseMovesTheTrainingViewsAndOnlyThem) {
  const fs::path a = freshRunDir("lc_train_nonoise_");
  const fs::path b = freshRunDir("lc_train_noise_");
  TrainConfig exact = smallConfig(a.string());
  exact.steps = 3;
  TrainConfig noisy = exact;
  noisy.out_dir = b.string();
  noisy.box_noise_along = 0.05;
  noisy.box_flip_probability = 0.5;
  train(exact, false);
  train(noisy, false);
  EXPECT_NE(losses(a / "log.csv").front(), losses(b / "log.csv").front());
  fs::remove_all(a);
  fs::remove_all(b);
}

// Merged views change the inputs (and so the losses) and nothing else: a run without them is the
// run of earlier versions, and two runs with them are the same run.
TEST(Trainer, MergedViewsChangeTheInputsDeterministically) {
  const fs::path a = freshRunDir("lc_train_single_");
  const fs::path b = freshRunDir("lc_train_merged_");
  const fs::path c = freshRunDir("lc_train_merged_again_");
  TrainConfig single = smallConfig(a.string());
  single.steps = 3;
  TrainConfig merged = single;
  merged.out_dir = b.string();
  merged.merge_views_probability = 1.0;
  merged.merge_views_max = 4;
  TrainConfig again = merged;
  again.out_dir = c.string();
  train(single, false);
  train(merged, false);
  train(again, false);
  EXPECT_NE(losses(a / "log.csv").front(), losses(b / "log.csv").front());
  EXPECT_EQ(losses(b / "log.csv"), losses(c / "log.csv"));
  for (const auto& dir : {a, b, c})
    fs::remove_all(dir);
}

// bfloat16 products train the same network: each step's loss within 5% of float32's over a
// short run, and the saved model is float32 (its manifest and weights load as any other).
TEST(Trainer, BFloat16ProductsTrainLikeFloat32) {
  const fs::path a = freshRunDir("lc_train_f32_");
  const fs::path b = freshRunDir("lc_train_bf16_");
  TrainConfig f32 = smallConfig(a.string());
  f32.network.architecture = "seeded";
  f32.network.input_seeds = 8;
  f32.steps = 15;
  TrainConfig bf16 = f32;
  bf16.out_dir = b.string();
  bf16.training_matmul_dtype = "bfloat16";
  train(f32, false);
  const TrainResult r = train(bf16, false);
  expectSameLosses(a / "log.csv", b / "log.csv", 15, 0.05);
  const auto la = losses(a / "log.csv"), lb = losses(b / "log.csv");
  // Where bfloat16 products would accumulate in bfloat16 (AVX2 CPUs), the run falls back to
  // float32 products: the same losses, and the manifest says so.
  const bool native = bfloat16ProductsAccumulateInFloat();
  if (native)
    EXPECT_NE(la, lb) << "bfloat16 did not take effect";
  else
    EXPECT_EQ(la, lb) << "the fallback to float32 products did not take effect";
  ModelManifest manifest;
  const CompletionNet saved = loadNetwork(r.model_path, manifest);
  for (const auto& p : saved->parameters())
    EXPECT_EQ(p.scalar_type(), torch::kFloat);
  // How it was trained is recorded.
  EXPECT_EQ(manifest.training_matmul_dtype, native ? "bfloat16" : "float32");
  EXPECT_EQ(ModelManifest::load((a / "model.yaml").string()).training_matmul_dtype, "float32");
  fs::remove_all(a);
  fs::remove_all(b);
}

// An augmented data set trains: variants' complete clouds are found through the index.
TEST(Trainer, TrainsOnAnAugmentedSet) {
  const fs::path data = freshRunDir("lc_train_aug_ds_");
  const fs::path out = freshRunDir("lc_train_aug_");
  MeshLibraryConfig lc;
  lc.catalogue = std::string(LC_SOURCE_DIR) + "/config/meshes.yaml";
  lc.sources = {"opencity"};
  DatasetConfig dc;
  dc.out_dir = data.string();
  dc.views_per_mesh = 2;
  dc.complete_points = 512;
  dc.num_threads = 2;
  dc.augmentation.variants_per_mesh = 2;
  buildDataset(MeshLibrary::load(lc),
               loadLaserCalibration(std::string(LC_SOURCE_DIR) +
                                    "/config/sensors/hdl64e_s2.1_calibration.json"),
               dc);
  TrainConfig config = smallConfig(out.string());
  config.dataset = data.string();
  config.steps = 10;
  EXPECT_EQ(train(config, false).steps, 10);
  EXPECT_TRUE(fs::exists(out / "model.pt"));
  // One source mesh of the two: its 2 views and the 2 views of each of its 2 variants.
  config.source_meshes = 1;
  config.steps = 1;
  train(config, false);
  const std::vector<std::string> lines = readLines(out / "train_meshes.txt");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].substr(lines[0].find(' ')), " 6") << lines[0];
  fs::remove_all(data);
  fs::remove_all(out);
}

// source_meshes trains on a seeded subset of the training meshes (both of the two, each chosen
// under some seed), lists it with its views in train_meshes.txt, and refuses more than there are.
TEST(Trainer, TrainsOnASeededSubsetOfTheSourceMeshes) {
  const fs::path out = test::tempDir("lc_train_subset_");
  TrainConfig config = smallConfig(out.string());
  config.steps = 1;
  train(config, false);
  EXPECT_EQ(readLines(out / "train_meshes.txt"),
            (std::vector<std::string>{"oc_buick 6", "oc_clio 6"}));
  std::set<std::string> chosen;
  config.source_meshes = 1;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    config.source_mesh_seed = seed;
    train(config, false);
    const std::vector<std::string> lines = readLines(out / "train_meshes.txt");
    ASSERT_EQ(lines.size(), 1u);
    chosen.insert(lines[0]);
  }
  EXPECT_EQ(chosen, (std::set<std::string>{"oc_buick 6", "oc_clio 6"}));
  config.source_meshes = 3;
  try {
    train(config, false);
    ADD_FAILURE() << "3 of 2 source meshes accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("source_meshes: 3 asked for, the training split has 2"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(out);
}

// complete_surface: visible trains and validates against the data set's visible_complete/
// clouds (the same views, other ground truth), and the evaluator scores against them on request.
TEST(Trainer, TheVisibleSurfaceIsTheGroundTruthWhenAsked) {
  const fs::path out = test::tempDir("lc_train_visible_");
  TrainConfig config = smallConfig(out.string());
  const TrainingData mesh = loadTrainingData(config);
  config.complete_surface = "visible";
  const TrainingData visible = loadTrainingData(config);
  EXPECT_EQ(visible.partials, mesh.partials);
  ASSERT_EQ(visible.completes.size(), mesh.completes.size());
  for (std::size_t i = 0; i < mesh.completes.size(); ++i)
    EXPECT_NE(visible.completes[i], mesh.completes[i]);
  const DatasetReader reader =
      DatasetReader::open(config.dataset, "train", CompleteSurface::kVisible);
  EXPECT_EQ(visible.completes[visible.complete_of[0]], reader.complete(0));
  ASSERT_FALSE(visible.val_completes.empty());
  EXPECT_NE(visible.val_completes[0], mesh.val_completes[0]);
  config.steps = 2;
  const TrainResult trained = train(config, false);
  EvalConfig ec;
  ec.model_path = trained.model_path;
  ec.dataset = config.dataset;
  ec.split = "val";
  const double on_mesh = evaluate(ec).sets.at("val").mean.at("cd_l1_x1e3");
  ec.complete_surface = "visible";
  EXPECT_NE(evaluate(ec).sets.at("val").mean.at("cd_l1_x1e3"), on_mesh);
  ec.complete_surface = "hull";
  EXPECT_THROW(evaluate(ec), std::invalid_argument);
  fs::remove_all(out);
}

// A box_input network trains on each view's box (with the proportions' noise) and leaves the
// zero start: the saved model completes differently for different boxes, and eval passes them.
TEST(Trainer, ABoxInputNetworkLearnsFromEachViewsBox) {
  const fs::path out = test::tempDir("lc_train_boxinput_");
  TrainConfig config = smallConfig(out.string());
  config.network.box_input = true;
  config.box_proportion_noise = 0.02;
  config.steps = 4;
  const TrainingData data = loadTrainingData(config);
  ASSERT_EQ(data.boxes.size(), data.partials.size());
  ASSERT_EQ(data.val_boxes.size(), data.val_partials.size());
  const DatasetReader reader = DatasetReader::open(config.dataset, "train");
  EXPECT_EQ(data.boxes[0].width, reader.boxProportions(0).width);
  EXPECT_GT(data.boxes[0].height, 0.2);
  const TrainResult trained = train(config, false);
  const auto completer = Completer::load({trained.model_path, 1, true, {}});
  ASSERT_TRUE(completer->manifest().network.box_input);
  const PointCloud partial = reader.partial(0);
  EXPECT_NE(completer->complete(partial, BoxProportions{0.35, 0.30}),
            completer->complete(partial, BoxProportions{0.45, 0.40}));
  EvalConfig ec;
  ec.model_path = trained.model_path;
  ec.dataset = config.dataset;
  ec.split = "val";
  EXPECT_GT(evaluate(ec).sets.at("val").mean.at("cd_l1_x1e3"), 0);
  fs::remove_all(out);
}

/// Step 1's log rows (step, total, coarse and fine terms) and the manifests' added loss terms of
/// a one-step run of smallConfig and of the same run changed by `change`: the same seed, so the
/// same batch and initial network.
struct FirstSteps {
  std::vector<double> plain, changed;
  std::map<std::string, std::string> plain_terms, changed_terms;
};

FirstSteps firstStepBeside(const std::string& name,
                           const std::function<void(TrainConfig&)>& change) {
  const fs::path a = test::tempDir("lc_train_no" + name + "_"),
                 b = test::tempDir("lc_train_" + name + "_");
  TrainConfig plain = smallConfig(a.string());
  plain.steps = 1;
  TrainConfig changed = plain;
  changed.out_dir = b.string();
  change(changed);
  train(plain, false);
  train(changed, false);
  FirstSteps steps;
  for (int column : {0, 1, 2, 3}) {
    steps.plain.push_back(logColumn(a / "log.csv", column).at(0));
    steps.changed.push_back(logColumn(b / "log.csv", column).at(0));
  }
  steps.plain_terms = ModelManifest::load((a / "model.yaml").string()).loss_terms;
  steps.changed_terms = ModelManifest::load((b / "model.yaml").string()).loss_terms;
  fs::remove_all(a);
  fs::remove_all(b);
  return steps;
}

// What a term added at step 1 adds to the total (log column 1), the same batch and network
// (column 2, the coarse term, unchanged).
double addedAtStepOne(const FirstSteps& s) {
  EXPECT_NEAR(s.changed[2], s.plain[2], 1e-6 * std::abs(s.plain[2]))
      << "the same batch and network";
  return s.changed[1] - s.plain[1];
}

// The low band's precision term (low_band_weight) adds its weighted value on the fine output in
// the same way as an auxiliary loss (below): a mean distance in canonical units, in (0, 1] at
// step 1. The band is the whole height here: an untrained network's points gather about the
// centre, above the wheels' band. The manifest records the term (and none without it).
TEST(Trainer, TheLowBandTermAddsItsTermToTheTotal) {
  const FirstSteps s = firstStepBeside("band", [](TrainConfig& c) {
    c.low_band_weight = 1.0;
    c.low_band = 1.0;
  });
  const double added = addedAtStepOne(s);
  EXPECT_GT(added, 0.0);
  EXPECT_LE(added, 1.0);
  EXPECT_TRUE(s.plain_terms.empty());
  EXPECT_EQ(s.changed_terms,
            (std::map<std::string, std::string>{{"low_band", "weight 1, band 1, precision half"}}));
  const FirstSteps both = firstStepBeside("band2", [](TrainConfig& c) {
    c.low_band_weight = 0.5;
    c.low_band_two_sided = true;
  });
  EXPECT_EQ(both.changed_terms.at("low_band"), "weight 0.5, band 0.1, two-sided");
}

// The band's miss term (low_band_miss_weight) is added the same way: with margin 0 it is the
// precision half's mean distance, in (0, 1] at step 1; the manifest names it with its margin.
TEST(Trainer, TheLowBandMissTermAddsItsTermToTheTotal) {
  const FirstSteps s = firstStepBeside("miss", [](TrainConfig& c) {
    c.low_band_miss_weight = 1.0;
    c.low_band_miss_margin = 0.0;
    c.low_band = 1.0;
  });
  const double added = addedAtStepOne(s);
  EXPECT_GT(added, 0.0);
  EXPECT_LE(added, 1.0);
  EXPECT_EQ(s.changed_terms,
            (std::map<std::string, std::string>{{"low_band_miss", "weight 1, band 1, margin 0"}}));
}

// An auxiliary loss (aux_loss, aux_weight) adds its weighted value on the fine output: at step 1
// (same seed, so the same batch and the same initial network) the totals differ by exactly
// that, DCD's mean in (0, 1], while the coarse and fine terms are the same.
TEST(Trainer, AnAuxiliaryLossAddsItsTermToTheTotal) {
  const FirstSteps s = firstStepBeside("aux", [](TrainConfig& c) {
    c.aux_loss.name = "dcd";
    c.aux_weight = 1.0;
  });
  const auto &p = s.plain, &q = s.changed;
  EXPECT_EQ(s.changed_terms, (std::map<std::string, std::string>{{"aux", "dcd, weight 1"}}));
  EXPECT_NEAR(q[2], p[2], 1e-6 * std::abs(p[2])) << "coarse term";
  EXPECT_NEAR(q[3], p[3], 1e-6 * std::abs(p[3])) << "fine term";
  EXPECT_GT(q[1] - p[1], 0.0) << "the DCD term";
  EXPECT_LE(q[1] - p[1], 1.0 + 1e-6);
}

/// A training config of `dataset`, `out_dir` and `keys` must be refused with `fragment` in the
/// message.
void expectConfigError(const std::string& keys, const std::string& fragment) {
  const fs::path yaml = fs::temp_directory_path() / "lc_train_bad.yaml";
  std::ofstream(yaml) << "dataset: x\nout_dir: y\n" << keys;
  try {
    TrainConfig::fromYaml(yaml.string());
    ADD_FAILURE() << "accepted: " << keys;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Trainer, NanStopsWithAClearMessageAndBadConfigsAreRejected) {
  const fs::path out = fs::temp_directory_path() / ("lc_train_nan_" + std::to_string(::getpid()));
  TrainConfig config = smallConfig(out.string());
  config.learning_rate = 1e12;
  config.steps = 30;
  try {
    train(config, false);
    ADD_FAILURE() << "no error on an exploding run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("training stopped at step"), std::string::npos)
        << e.what();
  }
  fs::remove_all(out);
  TrainConfig bad = smallConfig(out.string());
  bad.composition = "mean";
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = smallConfig(out.string());
  bad.loss.name = "cd_l3";
  EXPECT_THROW(bad.validate(), std::exception);
  // An unknown key, a network or training key of the wrong type, or a value out of range: the
  // error names the key.
  expectConfigError("stepz: 3\n", "unknown key 'stepz'");
  expectConfigError("network: {architecture: seeded, input_seeds: many}\n", "input_seeds");
  expectConfigError("batch_size: sixteen\n", "batch_size");
  expectConfigError("gt_points: 1024\ncoarse_gt_points: 2048\n", "coarse_gt_points");
  // Checks across keys name the file too, the network's included (they throw ModelError
  // inside; a fuzzing run found one escaping: test/fuzz/regressions/train_config/).
  expectConfigError("network: {architecture: online, input_seeds: 64}\n",
                    "lc_train_bad.yaml: network.input_seeds is for the seeded architecture");
  expectConfigError("learning_rate: -1\n", "lc_train_bad.yaml: train: learning_rate");
  expectConfigError("repulsion_weight: -0.5\n", "repulsion_weight must be finite and >= 0");
  expectConfigError("repulsion_radius: 0\n", "repulsion_radius must be in (0, 1]");
  expectConfigError("aux_weight: -1\n", "aux_weight must be finite and >= 0");
  expectConfigError("low_band_weight: -1\n", "low_band_weight must be finite and >= 0");
  expectConfigError("low_band: 0\n", "low_band must be in (0, 1]");
  expectConfigError("low_band_two_sided: maybe\n", "low_band_two_sided");
  expectConfigError("low_band_miss_weight: -0.5\n", "low_band_miss_weight must be finite and >= 0");
  expectConfigError("low_band_miss_margin: 1\n", "low_band_miss_margin must be in [0, 1)");
  expectConfigError("low_band_miss_margin: .nan\n", "low_band_miss_margin must be in [0, 1)");
  expectConfigError("weight_decay: -0.1\n", "weight_decay must be finite, >= 0");
  expectConfigError("weight_decay: .nan\n", "weight_decay must be finite, >= 0");
  expectConfigError("weight_decay: 5000\n", "below 1 / learning_rate");
  expectConfigError("box_noise_along: -0.1\n", "box_noise_along must be in [0, 0.5");
  expectConfigError("box_noise_yaw_deg: 90\n", "box_noise_yaw_deg must be in [0, 45");
  expectConfigError("box_flip_probability: 1.5\n", "box_flip_probability must be in [0, 1");
  expectConfigError("merge_views_probability: -0.1\n", "merge_views_probability must be in [0, 1");
  expectConfigError("merge_views_max: 1\n", "merge_views_max must be in [2, 16], got 1");
  expectConfigError("box_proportion_noise: 0.9\n", "box_proportion_noise must be in [0, 0.5");
  expectConfigError("box_noise_log_scale: .nan\n", "box_noise_log_scale");
  expectConfigError("complete_surface: hull\n",
                    "complete_surface must be mesh or visible, got 'hull'");
  expectConfigError("average_from_step: 5000\n", "average_from_step must be in [0, steps)");
  expectConfigError("average_from_step: -1\n", "average_from_step must be in [0, steps)");
  expectConfigError("average_every: 0\n", "average_every must be >= 1");
  expectConfigError("average_learning_rate: -1e-4\n", "average_learning_rate must be finite");
  expectConfigError("average_learning_rate: .inf\n", "average_learning_rate must be finite");
  expectConfigError("average_every: often\n", "average_every");
  expectConfigError("source_meshes: -2\n", "source_meshes must be >= 0");
  expectConfigError("source_meshes: many\n", "source_meshes");
  expectConfigError("training_matmul_dtype: float16\n",
                    "training_matmul_dtype must be float32 or bfloat16, got 'float16'");
  expectConfigError("aux_loss: {name: nope}\naux_weight: 0.5\n", "aux_loss");
  expectConfigError("aux_loss: {name: dcd, params: {beta: 1}}\n", "aux_loss");
  // Every shipped config parses.
  for (const auto& entry : fs::directory_iterator(std::string(LC_SOURCE_DIR) + "/config/train")) {
    if (entry.path().extension() == ".yaml") {
      EXPECT_NO_THROW(TrainConfig::fromYaml(entry.path().string())) << entry.path();
    }
  }
}

// A shipped config that fine-tunes a shipped model (init_model: models/...) names that model's
// network, which training requires (TrainingRun::initFromModel): a new shipped model must not
// leave its users' fine-tuning recipe unloadable.
TEST(TrainConfig, ShippedFineTuneConfigsHaveTheirModelsNetwork) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(std::string(LC_SOURCE_DIR) + "/config/train")) {
    if (entry.path().extension() != ".yaml")
      continue;
    const TrainConfig config = TrainConfig::fromYaml(entry.path().string());
    if (config.init_model.rfind("models/", 0) != 0)
      continue;
    const ModelManifest manifest =
        readCheckedManifest(std::string(LC_SOURCE_DIR) + "/" + config.init_model);
    EXPECT_EQ(initNetworkMismatch(config.network, manifest.network), "") << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 1) << "config/train/finetune_shipped_landau.yaml should be checked";
}

// eval writes one row per object (metrics not computed stay empty, never 0) and a picture.
TEST(Evaluator, WritesPerObjectRowsAndAPicture) {
  const fs::path run = fs::temp_directory_path() / ("lc_eval_run_" + std::to_string(::getpid()));
  const fs::path out = fs::temp_directory_path() / ("lc_eval_out_" + std::to_string(::getpid()));
  fs::remove_all(run);
  fs::remove_all(out);
  TrainConfig config = smallConfig(run.string());
  config.steps = 5;
  const TrainResult trained = train(config, false);
  EvalConfig ec;
  ec.model_path = trained.model_path;
  ec.dataset = smallDataset().string();
  ec.split = "train";
  ec.limit = 5;
  ec.out_dir = out.string();
  const EvalResult r = evaluate(ec);
  ASSERT_EQ(r.sets.count("train"), 1u);
  EXPECT_EQ(r.sets.at("train").samples, 5u);
  std::ifstream csv(out / "objects.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "set,name,points_in,distance_m,fidelity_x1e3,mmd_x1e3,cd_l1_x1e3,cd_l2_x1e3,f1,"
            "precision,recall,cd_l1_to_truth_x1e3,cd_l1_to_output_x1e3,low_recall,"
            "low_recall_input,kept,low_kept,low_precision");
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');)
      fields.push_back(f);
    fields.resize(18);
    EXPECT_EQ(fields[0], "train");
    EXPECT_GT(std::stod(fields[2]), 0.0);
    EXPECT_GT(std::stod(fields[3]), 0.0) << "the view's distance";
    EXPECT_TRUE(fields[5].empty()) << "no MMD without KITTI or real sets: empty, not 0";
    EXPECT_GT(std::stod(fields[6]), 0.0);
    const double f1 = std::stod(fields[8]), p = std::stod(fields[9]), rc = std::stod(fields[10]);
    if (p + rc > 0) {
      EXPECT_NEAR(f1, 2 * p * rc / (p + rc), 1e-6) << "F1 from its precision and recall";
    }
    EXPECT_NEAR(std::stod(fields[6]), 0.5 * (std::stod(fields[11]) + std::stod(fields[12])), 1e-4)
        << "CD-L1 is the mean of its two directions";
    // The low band's shares (low_recall, low_recall_input, kept, low_kept, low_precision):
    // within [0, 1] where present; kept is present when the input covers some of the truth,
    // low_kept exactly when it covers some of the band.
    for (int k = 13; k <= 17; ++k) {
      if (fields[k].empty())
        continue;
      EXPECT_GE(std::stod(fields[k]), 0.0) << k;
      EXPECT_LE(std::stod(fields[k]), 1.0) << k;
    }
    ASSERT_FALSE(fields[13].empty());
    ASSERT_FALSE(fields[14].empty());
    EXPECT_FALSE(fields[15].empty()) << "the input covers some of the truth";
    EXPECT_EQ(fields[16].empty(), std::stod(fields[14]) == 0.0)
        << "low_kept exactly when the input covers some of the band";
  }
  EXPECT_EQ(rows, 5u);
  if (gnuplotAvailable()) {
    EXPECT_TRUE(fs::exists(out / "grid.png"));
  }
  fs::remove_all(run);
  fs::remove_all(out);
}

/// A PCN KITTI layout folder at `dir` with `cars` cars of 80 points on the near side of a
/// 4 x 1.8 x 1.5 m box 10 m ahead, one tracklet.
void writeKittiLayout(const fs::path& dir, int cars) {
  fs::create_directories(dir / "cars");
  fs::create_directories(dir / "bboxes");
  fs::create_directories(dir / "tracklets");
  OrientedBox box;
  box.center = {10, 0, -1};
  box.length = 4;
  box.width = 1.8;
  box.height = 1.5;
  std::ofstream tracklet(dir / "tracklets" / "tracklet_0.txt");
  for (int i = 0; i < cars; ++i) {
    const std::string id = "frame_" + std::to_string(i) + "_car_0";
    PointCloud side;
    for (int k = 0; k < 80; ++k)
      side.emplace_back(8 + 0.05 * k, -0.9, -1.7 + 0.015 * (k % 40));
    savePointCloud((dir / "cars" / (id + ".pcd")).string(), side);
    writeBoxCorners((dir / "bboxes" / (id + ".txt")).string(), box.corners());
    tracklet << id << "\n";
  }
}

// Two --kitti folders with the same name (kitti_sim/cars, kitti_sim/clear005/cars) stay two sets;
// the same folder twice is refused.
TEST(Evaluator, KittiFoldersOfTheSameNameStayApart) {
  const fs::path root = fs::temp_directory_path() / ("lc_eval_kitti_" + std::to_string(::getpid()));
  fs::remove_all(root);
  writeKittiLayout(root / "sim" / "cars", 2);
  writeKittiLayout(root / "sim" / "clear" / "cars", 3);
  TrainConfig config = smallConfig((root / "run").string());
  config.steps = 2;
  EvalConfig ec;
  ec.model_path = train(config, false).model_path;
  ec.kitti_sets = {(root / "sim" / "cars").string(), (root / "sim" / "clear" / "cars/").string()};
  ec.out_dir = (root / "out").string();
  const EvalResult r = evaluate(ec);
  ASSERT_EQ(r.sets.count("kitti:sim/cars"), 1u);
  ASSERT_EQ(r.sets.count("kitti:clear/cars"), 1u);
  EXPECT_EQ(r.sets.at("kitti:sim/cars").samples, 2u);
  EXPECT_EQ(r.sets.at("kitti:clear/cars").samples, 3u);
  writeKittiLayout(root / "sim" / "other", 1);  // a third folder's name is unique: kept short
  ec.kitti_sets.push_back((root / "sim" / "other").string());
  const EvalResult three = evaluate(ec);
  EXPECT_EQ(three.sets.count("kitti:sim/cars"), 1u);
  EXPECT_EQ(three.sets.count("kitti:other"), 1u);
  ec.kitti_sets = {(root / "sim" / "cars").string()};  // alone: the plain name, as before
  EXPECT_EQ(evaluate(ec).sets.count("kitti:cars"), 1u);
  ec.kitti_sets = {(root / "sim" / "cars").string(),
                   (root / "sim" / ".." / "sim" / "cars").string()};
  try {
    evaluate(ec);
    ADD_FAILURE() << "the same folder twice was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("given twice"), std::string::npos) << e.what();
  }
  fs::remove_all(root);
}

TEST(Evaluator, ConsistencyOnHandMadeTracks) {
  const PointCloud a{{0, 0, 0}, {1, 0, 0}}, b{{0, 0, 0.1}, {1, 0, 0.1}};
  // Two frames 0.1 apart everywhere: CD-L1 = 0.1; a single-frame track adds nothing.
  EXPECT_NEAR(consistency({{a, b}, {a}}), 0.1, 1e-12);
  EXPECT_NEAR(consistency({{a, a, a}}), 0.0, 1e-15);
  EXPECT_NEAR(consistency({{a, b, a}}), 0.1, 1e-12);
  EXPECT_EQ(consistency({}), 0.0);
}

}  // namespace
}  // namespace lidar_completion
