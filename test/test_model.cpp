// Networks, manifests, save/load and TorchScript import.
#include <gtest/gtest.h>
#include <torch/script.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "../src/model/model_io.h"
#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/sha256.h"
#include "lidar_completion/model/completer.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("lc_model_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(Networks, OutputShapesForEveryBackboneAndInputSize) {
  torch::manual_seed(1);
  NetworkConfig small_pcn =
      NetworkConfig::pcn();  // the paper's widths, fewer coarse points to stay quick
  small_pcn.coarse_points = 64;
  NetworkConfig small_folding = NetworkConfig::foldingnet();
  small_folding.grid_size = 32;
  NetworkConfig refined = NetworkConfig::seeded();
  refined.refine_neighbors = 8;
  for (const NetworkConfig& config :
       {NetworkConfig::online(), NetworkConfig::seeded(), refined, small_pcn, small_folding}) {
    SCOPED_TRACE(config.architecture);
    CompletionNet net(config);
    net->eval();
    torch::NoGradGuard no_grad;
    for (std::int64_t n : {1, 7, 200, 2048, 6000}) {
      const NetworkOutput out = net->forward(torch::rand({2, n, 3}) - 0.5);
      EXPECT_EQ(out.fine.sizes(), (std::vector<std::int64_t>{2, config.outputPoints(), 3})) << n;
      EXPECT_TRUE(torch::isfinite(out.fine).all().item<bool>());
    }
  }
}

TEST(Networks, PaperConfigurationsHaveThePaperSizes) {
  CompletionNet pcn(NetworkConfig::pcn());
  EXPECT_EQ(NetworkConfig::pcn().outputPoints(), 16384);
  // The paper: about 6.86 M parameters.
  EXPECT_NEAR(static_cast<double>(pcn->parameterCount()) / 1e6, 6.86, 0.05);
  EXPECT_EQ(NetworkConfig::foldingnet().outputPoints(), 16384);
  EXPECT_EQ(NetworkConfig::online().outputPoints(), 2048);
  EXPECT_EQ(NetworkConfig::seeded().outputPoints(), 2048);
}

// The packed path (segment max-pool over concatenated points) against the padded path with a
// masked max-pool, which spends its work on padding: equal within float tolerance, forward and
// gradients.
TEST(Networks, PackedEncoderEqualsThePaddedOne) {
  torch::manual_seed(4);
  for (const NetworkConfig& config : {NetworkConfig::online(), NetworkConfig::seeded()}) {
    SCOPED_TRACE(config.architecture);
    CompletionNet net(config);
    const std::vector<std::int64_t> n{300, 1, 37, 2048};
    torch::Tensor padded = torch::full({4, 2048, 3}, 7.0f);  // garbage in the padding
    std::vector<torch::Tensor> parts;
    for (std::size_t b = 0; b < n.size(); ++b) {
      const torch::Tensor x = torch::rand({n[b], 3}) - 0.5;
      padded[static_cast<std::int64_t>(b)].narrow(0, 0, n[b]).copy_(x);
      parts.push_back(x);
    }
    const torch::Tensor lengths = torch::tensor(n, torch::kLong);
    const torch::Tensor packed = torch::cat(parts, 0);
    EXPECT_TRUE(torch::equal(packPoints(padded, lengths), packed));
    const torch::Tensor g_pad = net->encodePadded(padded, lengths);
    const torch::Tensor g_pack = net->encodePacked(packed, lengths).global;
    EXPECT_TRUE(torch::allclose(g_pad, g_pack, 1e-5, 1e-5));
    // Gradients of the whole network agree too.
    auto gradients = [&](bool use_packed) {
      net->zero_grad();
      const NetworkOutput out =
          use_packed ? net->forwardPacked(packed, lengths) : net->forward(padded, lengths);
      (out.fine.square().sum() + out.coarse.sum()).backward();
      std::vector<torch::Tensor> g;
      for (const auto& p : net->parameters())
        g.push_back(p.grad().clone());
      return g;
    };
    const auto a = gradients(true), b = gradients(false);
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_TRUE(torch::allclose(a[i], b[i], 1e-4, 1e-5)) << i;
  }
}

// Seeded: the observed seeds are input points, the mirrored ones their images across the
// length-up plane, so what is seen is reproduced.
TEST(Networks, SeededCoarseHoldsTheInputAndItsMirror) {
  torch::manual_seed(5);
  const NetworkConfig config = NetworkConfig::seeded();
  CompletionNet net(config);
  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::rand({1, 500, 3}) - 0.5;
  const torch::Tensor coarse = net->forward(x).coarse[0];  // [64 + 32 + 32, 3]
  ASSERT_EQ(coarse.size(0), config.seedCount());
  const torch::Tensor observed = coarse.narrow(0, config.coarse_points, config.input_seeds);
  const torch::Tensor mirrored =
      coarse.narrow(0, config.coarse_points + config.input_seeds, config.input_seeds);
  for (std::int64_t s = 0; s < config.input_seeds; ++s) {
    EXPECT_LT((x[0] - observed[s]).norm(2, 1).min().item<float>(), 1e-7) << s;
  }
  EXPECT_TRUE(torch::allclose(mirrored, observed * torch::tensor({1.0f, 1.0f, -1.0f})));
  // Fewer real points than seeds: they are repeated, nothing is invented.
  const torch::Tensor few = torch::rand({1, 5, 3});
  const torch::Tensor seeds =
      net->forward(few).coarse[0].narrow(0, config.coarse_points, config.input_seeds);
  for (std::int64_t s = 0; s < config.input_seeds; ++s) {
    EXPECT_LT((few[0] - seeds[s]).norm(2, 1).min().item<float>(), 1e-7) << s;
  }
}

// The local refinement starts as the identity (its last layer is zero) and is differentiable;
// an input with fewer points than neighbours repeats them.
TEST(Networks, RefinementStartsAsTheIdentity) {
  torch::manual_seed(6);
  NetworkConfig plain = NetworkConfig::seeded();
  NetworkConfig refined = plain;
  refined.refine_neighbors = 8;
  CompletionNet a(plain), b(refined);
  torch::NoGradGuard no_grad;
  for (const auto& p : a->named_parameters())
    b->named_parameters()[p.key()].copy_(p.value());
  for (std::int64_t n : {3, 400}) {
    const torch::Tensor x = torch::rand({1, n, 3}) - 0.5;
    EXPECT_TRUE(torch::allclose(a->forward(x).fine, b->forward(x).fine)) << n;
  }
  EXPECT_GT(b->parameterCount(), a->parameterCount());
}

TEST(Networks, ConfigKeysAreReadOnceAndCheckedByName) {
  const YAML::Node node =
      YAML::Load("{architecture: seeded, input_seeds: 16, mirror_seeds: false}");
  const NetworkConfig c = NetworkConfig::fromYaml(node);
  EXPECT_EQ(c.seedCount(), 64 + 16);
  EXPECT_EQ(c.outputPoints(), (64 + 16) * 16);
  YAML::Emitter out;
  out << YAML::BeginMap;
  c.toYaml(out);
  out << YAML::EndMap;
  const NetworkConfig back = NetworkConfig::fromYaml(YAML::Load(out.c_str()));
  EXPECT_EQ(back.input_seeds, 16);
  EXPECT_FALSE(back.mirror_seeds);
  try {
    NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, seeds: 3}"));
    ADD_FAILURE() << "an unknown key must be refused";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("seeds"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, input_seeds: two}")),
               ModelError);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: online, input_seeds: 8}")).validate(),
      ModelError);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, input_seeds: 0}")).validate(),
      ModelError);
  EXPECT_THROW(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, refine_neighbors: 100}"))
                   .validate(),
               ModelError);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: online, refine_neighbors: 8}")).validate(),
      ModelError);
}

TEST(Networks, RaggedBatchMatchesOneByOne) {
  torch::manual_seed(2);
  CompletionNet net(NetworkConfig::online());
  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::rand({1, 50, 3}), b = torch::rand({1, 20, 3});
  torch::Tensor padded = torch::zeros({2, 50, 3});
  padded[0] = a[0];
  padded.narrow(1, 0, 20)[1] = b[0];
  padded.narrow(1, 20, 30)[1].fill_(100.0f);  // garbage in the padding
  const NetworkOutput both = net->forward(padded, torch::tensor({50, 20}, torch::kLong));
  EXPECT_TRUE(torch::allclose(both.fine[0], net->forward(a).fine[0], 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(both.fine[1], net->forward(b).fine[0], 1e-5, 1e-5));
}

TEST(ModelFiles, SaveLoadRoundTripGivesIdenticalOutputs) {
  torch::manual_seed(3);
  const fs::path dir = tempDir();
  CompletionNet net(NetworkConfig::online());
  ModelManifest manifest;
  manifest.loss_name = "landau";
  manifest.loss_params = {{"offset", "mode"}};
  manifest.metrics = {{"val_cd_l1_x1e3", 12.5}};
  const std::string path = (dir / "m.pt").string();
  saveNetwork(net, manifest, path);
  const auto completer = Completer::load({path, 1, true});
  EXPECT_EQ(completer->manifest().loss_name, "landau");
  EXPECT_EQ(completer->manifest().network.outputPoints(), 2048);
  std::mt19937 rng(test::testSeed(4));
  const PointCloud input = test::randomCloud(rng, 300, 0.4);
  const PointCloud a = completer->complete(input);
  net->eval();
  torch::NoGradGuard no_grad;
  torch::Tensor t = torch::empty({1, 300, 3});
  for (int i = 0; i < 300; ++i) {
    for (int c = 0; c < 3; ++c)
      t[0][i][c] = static_cast<float>(input[static_cast<std::size_t>(i)][c]);
  }
  const torch::Tensor direct = net->forward(t).fine[0];
  ASSERT_EQ(a.size(), 2048u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(static_cast<float>(a[i][c]), direct[static_cast<std::int64_t>(i)][c].item<float>());
  }
  // Same input, same output (large inputs are subsampled with a fixed seed).
  const PointCloud big = test::randomCloud(rng, 5000, 0.4);
  EXPECT_EQ(completer->complete(big), completer->complete(big));
  EXPECT_THROW(completer->complete({}), InvalidInput);
}

void expectModelError(const std::string& path, const std::string& fragment) {
  try {
    Completer::load({path, 1, false});
    ADD_FAILURE() << "no error for " << path;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ModelFiles, BadFilesAndManifestsAreClearErrors) {
  const fs::path dir = tempDir();
  CompletionNet net(NetworkConfig::online());
  const std::string path = (dir / "good.pt").string();
  const ModelManifest defaults;
  saveNetwork(net, defaults, path);
  expectModelError((dir / "missing.pt").string(), "no such model file");
  // A model without a manifest.
  fs::copy_file(path, dir / "orphan.pt", fs::copy_options::overwrite_existing);
  expectModelError((dir / "orphan.pt").string(), "no model manifest");
  // Corrupt weights: the checksum catches it before libtorch reads a byte.
  fs::copy_file(path, dir / "corrupt.pt", fs::copy_options::overwrite_existing);
  std::string manifest_text;
  {
    std::ifstream in(manifestPathFor(path));
    manifest_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto writeManifest = [&](const std::string& name, const std::string& text) {
    std::string t = text;
    const auto at = t.find("good.pt");
    if (at != std::string::npos)
      t.replace(at, 7, name + ".pt");
    std::ofstream(dir / (name + ".yaml")) << t;
  };
  writeManifest("corrupt", manifest_text);
  {
    std::fstream f(dir / "corrupt.pt", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('X');
  }
  expectModelError((dir / "corrupt.pt").string(), "checksum mismatch");
  // A manifest from the future, an unknown architecture, the wrong architecture for the weights:
  // the good weights under NAME.pt with one manifest line replaced.
  auto expectEditedManifestRejected = [&](const std::string& name, const std::string& line,
                                          const std::string& replacement,
                                          const std::string& reason) {
    fs::copy_file(path, dir / (name + ".pt"), fs::copy_options::overwrite_existing);
    std::string text = manifest_text;
    text.replace(text.find(line), line.size(), replacement);
    writeManifest(name, text);
    expectModelError((dir / (name + ".pt")).string(), reason);
  };
  expectEditedManifestRejected("future", "format_version: 1", "format_version: 9",
                               "format_version 9");
  expectEditedManifestRejected("arch", "architecture: online", "architecture: pointr",
                               "architecture 'pointr' is unknown");
  expectEditedManifestRejected("wrong", "architecture: online", "architecture: foldingnet",
                               "do not fit the 'foldingnet' network");
  std::ofstream(dir / "garbage.yaml") << "network: [unclosed";
  std::ofstream(dir / "garbage.pt") << "x";
  expectModelError((dir / "garbage.pt").string(), "malformed manifest");
}

TEST(TorchScript, AModuleMadeHereLoadsBehindTheSameInterface) {
  // A small scripted module (what a user would trace in Python): forward [B,N,3] -> (coarse, fine).
  const fs::path dir = tempDir();
  torch::jit::Module module("Completion");
  module.register_parameter("scale", torch::ones({1}) * 0.5, false);
  module.define(R"(
    def forward(self, points):
        center = points.mean(1, keepdim=True)
        fine = (points - center) * self.scale + center
        return center, fine.repeat(1, 2, 1)
  )");
  const std::string path = (dir / "user.ts").string();
  module.save(path);
  ModelManifest manifest;
  manifest.network.architecture = "torchscript";
  manifest.network.max_input_points = 4096;
  manifest.weights_file = "user.ts";
  manifest.weights_sha256 = sha256OfFile(path);
  manifest.save(manifestPathFor(path));
  const auto completer = Completer::load({path, 1, false});
  const PointCloud input{{0, 0, 0}, {1, 0, 0}};
  const PointCloud out = completer->complete(input);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_NEAR(out[0].x(), 0.25, 1e-6);
  EXPECT_NEAR(out[1].x(), 0.75, 1e-6);
  // The same file named as a native model is refused by its manifest.
  fs::copy_file(path, dir / "user_native.pt", fs::copy_options::overwrite_existing);
  manifest.weights_file = "user_native.pt";
  manifest.save(manifestPathFor((dir / "user_native.pt").string()));
  expectModelError((dir / "user_native.pt").string(), "TorchScript model");
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(std::string(1000, 'a')).substr(0, 16), "41edece42d63e8d9");
}

}  // namespace
}  // namespace lidar_completion

#include "lidar_completion/core/parallel.h"
#include "lidar_completion/model/pipeline.h"

namespace lidar_completion {
namespace {

std::unique_ptr<Completer> randomOnlineModel(const std::string& name) {
  torch::manual_seed(5);
  CompletionNet net(NetworkConfig::online());
  const std::string path = (tempDir() / (name + ".pt")).string();
  const ModelManifest defaults;
  saveNetwork(net, defaults, path);
  return Completer::load({path, 1, true});
}

TEST(Pipeline, CompletesInTheSensorFrameAndMeasuresQuality) {
  std::mt19937 rng(test::testSeed(9));
  std::vector<PointCloud> bank_clouds{test::randomCloud(rng, 500, 0.3)};
  auto bank = std::make_shared<ReferenceBank>(bank_clouds);
  CompletionPipeline pipeline(randomOnlineModel("pipe"), bank, PipelineConfig{});
  OrientedBox box;
  box.center = {15, -4, -0.9};
  box.length = 4.5;
  box.width = 1.8;
  box.height = 1.5;
  box.yaw = 0.4;
  PointCloud points;
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 300; ++i) {
    points.push_back(
        CanonicalFrame::fromBox(box).fromCanonical({u(rng), 0.15 * u(rng), 0.2 * u(rng)}));
  }
  const ObjectResult first = pipeline.process(points, box, 7);
  ASSERT_TRUE(first.completedOk()) << first.message;
  EXPECT_EQ(first.points_out, 2048u);
  EXPECT_GE(first.fidelity, 0.0);
  EXPECT_GE(first.mmd, 0.0);
  EXPECT_EQ(first.consistency, -1.0);  // no previous completion of track 7
  // The completion sits where the object is (a random network's output is centred on its box).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : first.completed)
    mean += p;
  EXPECT_LT((mean / 2048.0 - box.center).norm(), 3.0);
  const ObjectResult second = pipeline.process(points, box, 7);
  EXPECT_NEAR(second.consistency, 0.0, 1e-12);  // same input, same output
  // Kept measured points: appended after the network's points and marked; the diagnostics are
  // those of the network's points alone.
  PipelineConfig keep;
  keep.keep_measured_points = true;
  CompletionPipeline keeping(randomOnlineModel("pipe"), bank, keep);
  const ObjectResult kept = keeping.process(points, box, -1);
  ASSERT_TRUE(kept.completedOk()) << kept.message;
  EXPECT_EQ(kept.points_out, 2048u);
  EXPECT_EQ(kept.points_measured, points.size());
  ASSERT_EQ(kept.completed.size(), 2048u + points.size());
  EXPECT_DOUBLE_EQ(kept.fidelity, first.fidelity);
  EXPECT_DOUBLE_EQ(kept.mmd, first.mmd);
  for (std::size_t i = 0; i < 2048; ++i)
    ASSERT_TRUE(kept.completed[i].isApprox(first.completed[i], 1e-12)) << i;
  for (std::size_t i = 0; i < points.size(); ++i)
    ASSERT_EQ(kept.completed[2048 + i], points[i]) << i;
  const std::vector<float> mask = kept.measuredMask();
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 1.0f), static_cast<long>(points.size()));
  EXPECT_EQ(mask.front(), 0.0f);
  EXPECT_EQ(mask.back(), 1.0f);
  const std::vector<float> none = first.measuredMask();
  EXPECT_EQ(std::count(none.begin(), none.end(), 1.0f), 0) << "kept points are off by default";
  // Without a box, one is fitted.
  const ObjectResult fitted = pipeline.process(points, std::nullopt, -1);
  EXPECT_TRUE(fitted.completedOk());
  EXPECT_NEAR(fitted.box.length, 4.5, 0.3);
  // Bad inputs come back with a status, never as an exception.
  EXPECT_EQ(pipeline.process({}, box, 1).status, ObjectStatus::too_few_points);
  PointCloud nan = points;
  nan[3].y() = std::nan("");
  EXPECT_EQ(pipeline.process(nan, box, 1).status, ObjectStatus::non_finite);
  PointCloud huge(200000, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(pipeline.process(huge, box, 1).status, ObjectStatus::too_many_points);
  OrientedBox flat = box;
  flat.length = 0;
  EXPECT_EQ(pipeline.process(points, flat, 1).status, ObjectStatus::bad_box);
  // A box so small that the canonical points overflow the network: never a non-finite "ok".
  OrientedBox tiny = box;
  tiny.length = 1e-40;
  const ObjectResult overflow = pipeline.process(points, tiny, 1);
  EXPECT_FALSE(overflow.completedOk()) << overflow.message;
  for (const auto& p : overflow.completed)
    EXPECT_TRUE(p.allFinite());
  // Points near the float limit: the completion would overflow in the sensor frame.
  PointCloud far = points;
  for (auto& p : far)
    p += Eigen::Vector3d(3e38, 0, 0);
  const ObjectResult far_result = pipeline.process(far, std::nullopt, 1);
  EXPECT_FALSE(far_result.completedOk() && !far_result.completed.empty() &&
               !far_result.completed[0].allFinite());
  for (const auto& p : far_result.completed)
    EXPECT_TRUE(p.allFinite());
  // The quality gate flags, it does not drop.
  pipeline.setQualityGate(1e-12, 1e-12, true);
  EXPECT_EQ(pipeline.process(points, box, 2).status, ObjectStatus::low_quality);
  EXPECT_THROW(pipeline.setQualityGate(-1, 1, true), std::invalid_argument);
}

/// A car's box 12 m ahead in the sensor frame.
OrientedBox carBox() {
  OrientedBox box;
  box.center = {12, 3, -1};
  box.length = 4.4;
  box.width = 1.8;
  box.height = 1.5;
  return box;
}

/// 300 points of a car-sized box surface seen from one side, in the sensor frame.
PointCloud sideOfBox(std::mt19937& rng, const OrientedBox& box) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointCloud points;
  for (int i = 0; i < 300; ++i)
    points.push_back(CanonicalFrame::fromBox(box).fromCanonical({u(rng), 0.2 * u(rng), 0.2}));
  return points;
}

// The MMD gate for every object; exact values per mmd_refresh: every (in process), budget (per
// track in refreshMmd, published with their age on the track's next object), off.
TEST(Pipeline, MmdGateForEveryObjectAndExactValuesPerRefreshPolicy) {
  std::mt19937 rng(test::testSeed(12));
  std::vector<PointCloud> bank_clouds{test::randomCloud(rng, 500, 0.3),
                                      test::randomCloud(rng, 600, 0.3)};
  auto bank = std::make_shared<ReferenceBank>(bank_clouds);
  const OrientedBox box = carBox();
  const PointCloud points = sideOfBox(rng, box);
  PipelineConfig config;
  config.max_fidelity = 1.0;  // this test is about MMD
  config.max_mmd = 1.0;       // far above a random network's MMD against these clouds
  config.mmd_refresh = MmdRefresh::every;
  CompletionPipeline every(randomOnlineModel("mmd_every"), bank, config);
  const ObjectResult exact = every.process(points, box, 3, 10.0);
  ASSERT_TRUE(exact.completedOk()) << exact.message;
  EXPECT_EQ(exact.mmd_gate, MmdGate::within);
  EXPECT_GE(exact.mmd, 0.0);
  EXPECT_EQ(exact.mmd_age_s, 0.0);
  EXPECT_EQ(every.refreshMmd(100).refreshed, 0u) << "every: nothing left to refresh";

  config.mmd_refresh = MmdRefresh::budget;
  CompletionPipeline budget(randomOnlineModel("mmd_every"), bank, config);
  const ObjectResult first = budget.process(points, box, 3, 10.0);
  EXPECT_EQ(first.mmd_gate, MmdGate::within);
  EXPECT_EQ(first.mmd, -1.0) << "no exact value yet";
  EXPECT_EQ(first.mmd_age_s, -1.0);
  EXPECT_EQ(budget.refreshMmd(0).refreshed, 0u) << "a zero budget computes nothing";
  EXPECT_EQ(budget.refreshMmd(100, [] { return true; }).refreshed, 0u) << "interrupted";
  EXPECT_EQ(budget
                .refreshMmd(
                    0, [] { return true; }, 0.5)
                .refreshed,
            0u)
      << "not due yet";
  budget.process(points, box, 3, 10.5);  // 0.5 s after the track's first completion: due
  const auto due = budget.refreshMmd(
      0, [] { return true; }, 0.5);
  EXPECT_EQ(due.refreshed, 1u) << "a due track is refreshed whatever the budget and interrupt";
  EXPECT_EQ(due.due, 1u);
  budget.process(points, box, 4, 10.0);  // a second track
  const auto report = budget.refreshMmd(1000);
  EXPECT_EQ(report.refreshed, 1u) << "track 3 has its value from the due refresh";
  EXPECT_EQ(report.pending, 0u);
  EXPECT_EQ(budget.refreshMmd(1000).refreshed, 0u) << "every track's latest completion measured";
  const ObjectResult later = budget.process(points, box, 3, 11.0);
  EXPECT_NEAR(later.mmd, exact.mmd, 1e-12) << "the exact value of the track's earlier completion";
  EXPECT_NEAR(later.mmd_age_s, 0.5, 1e-12);
  EXPECT_EQ(budget.refreshMmd(1000).refreshed, 1u) << "only track 3 has a new completion";
  const ObjectResult untracked = budget.process(points, box, -1, 11.5);
  EXPECT_EQ(untracked.mmd_gate, MmdGate::within);
  EXPECT_EQ(untracked.mmd, -1.0) << "budget keeps values per track only";

  config.mmd_refresh = MmdRefresh::off;
  CompletionPipeline off(randomOnlineModel("mmd_every"), bank, config);
  const ObjectResult gate_only = off.process(points, box, 3, 10.0);
  EXPECT_EQ(gate_only.mmd_gate, MmdGate::within);
  EXPECT_EQ(gate_only.mmd, -1.0);
  EXPECT_EQ(off.refreshMmd(1000).refreshed, 0u);
  // Over the threshold: the gate says exceeded and flags the object.
  off.setQualityGate(1.0, 1e-9, true);
  const ObjectResult flagged = off.process(points, box, 3, 10.1);
  EXPECT_EQ(flagged.mmd_gate, MmdGate::exceeded);
  EXPECT_EQ(flagged.status, ObjectStatus::low_quality);
  off.setQualityGate(1.0, 1e-9, false);
  EXPECT_EQ(off.process(points, box, 3, 10.2).mmd_gate, MmdGate::not_checked);
  CompletionPipeline no_bank(randomOnlineModel("mmd_every"), nullptr, config);
  EXPECT_EQ(no_bank.process(points, box, 3, 10.0).mmd_gate, MmdGate::not_checked);
  EXPECT_EQ(parseMmdRefresh("budget"), MmdRefresh::budget);
  EXPECT_THROW(parseMmdRefresh("sometimes"), std::invalid_argument);
}

// Under sustained load (input always waiting), due tracks are still refreshed: every track's
// value stays within twice the due age, the node's max_mmd_age.
TEST(Pipeline, DueTracksKeepFreshValuesUnderLoad) {
  std::mt19937 rng(test::testSeed(13));
  auto bank = std::make_shared<ReferenceBank>(
      std::vector<PointCloud>{test::randomCloud(rng, 500, 0.3), test::randomCloud(rng, 500, 0.3)});
  const OrientedBox box = carBox();
  const PointCloud points = sideOfBox(rng, box);
  PipelineConfig config;
  config.max_fidelity = config.max_mmd = 1.0;
  config.mmd_refresh = MmdRefresh::budget;
  CompletionPipeline pipeline(randomOnlineModel("mmd_due"), bank, config);
  double worst_age = 0;
  std::size_t with_value = 0;
  // A track seen once at the start and never again must not hold the others back.
  pipeline.process(points, box, 99, -0.1);
  for (int sweep = 0; sweep < 40; ++sweep) {  // 4 s at 10 Hz, 12 tracks
    const double stamp = 0.1 * sweep;
    for (std::int64_t track = 0; track < 12; ++track) {
      const ObjectResult r = pipeline.process(points, box, track, stamp);
      if (stamp >= 2.0) {
        ASSERT_GE(r.mmd, 0.0) << "track " << track << " at " << stamp << " s has no value";
        worst_age = std::max(worst_age, r.mmd_age_s);
        ++with_value;
      }
    }
    pipeline.refreshMmd(
        25, [] { return true; }, 1.0);  // input always waits: due tracks only
  }
  EXPECT_EQ(with_value, 12u * 20);
  EXPECT_LE(worst_age, 2.0 + 1e-9);
}

TEST(Pipeline, ObjectsOfDifferentTracksAtOnceGiveTheSequentialResults) {
  std::mt19937 rng(test::testSeed(10));
  std::vector<PointCloud> bank_clouds;
  for (int i = 0; i < 4; ++i)
    bank_clouds.push_back(test::randomCloud(rng, 400, 0.3));
  ReferenceBankConfig bank_config;
  bank_config.search_threads = 2;  // concurrent searches share one bank and its worker pool
  auto bank = std::make_shared<ReferenceBank>(bank_clouds, std::vector<std::string>{}, bank_config);
  CompletionPipeline sequential(randomOnlineModel("seq"), bank, PipelineConfig{});
  CompletionPipeline concurrent(randomOnlineModel("conc"), bank, PipelineConfig{});
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<PointCloud> objects;
  OrientedBox box;
  box.center = {10, 2, -1};
  box.length = 4.2;
  box.width = 1.7;
  box.height = 1.4;
  for (int k = 0; k < 8; ++k) {
    PointCloud points;
    for (int i = 0; i < 100 + 40 * k; ++i) {
      points.push_back(
          CanonicalFrame::fromBox(box).fromCanonical({u(rng), 0.2 * u(rng), 0.2 * u(rng)}));
    }
    objects.push_back(points);
  }
  // Two sweeps of eight tracks: the second has Consistency with the first.
  for (int sweep = 0; sweep < 2; ++sweep) {
    SCOPED_TRACE("sweep " + std::to_string(sweep));
    std::vector<ObjectResult> expected, got(objects.size());
    for (std::size_t k = 0; k < objects.size(); ++k) {
      expected.push_back(sequential.process(objects[k], box, static_cast<std::int64_t>(k)));
    }
    WorkerPool pool(3);
    pool.run(objects.size(), [&](std::size_t k) {
      got[k] = concurrent.process(objects[k], box, static_cast<std::int64_t>(k));
    });
    for (std::size_t k = 0; k < objects.size(); ++k) {
      ASSERT_TRUE(got[k].completedOk()) << got[k].message;
      ASSERT_EQ(got[k].completed.size(), expected[k].completed.size());
      for (std::size_t i = 0; i < got[k].completed.size(); ++i) {
        ASSERT_LT((got[k].completed[i] - expected[k].completed[i]).norm(), 1e-5)
            << "object " << k << " point " << i;
      }
      EXPECT_NEAR(got[k].fidelity, expected[k].fidelity, 1e-6 * expected[k].fidelity + 1e-12);
      EXPECT_NEAR(got[k].mmd, expected[k].mmd, 1e-6 * expected[k].mmd + 1e-12);
      if (sweep == 0) {
        EXPECT_EQ(got[k].consistency, -1.0);
      } else {
        EXPECT_GE(got[k].consistency, 0.0);
        EXPECT_NEAR(got[k].consistency, expected[k].consistency,
                    1e-6 * expected[k].consistency + 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace lidar_completion

namespace lidar_completion {
namespace {

TEST(ShippedModel, LoadsAndCompletesTheRealScanIntoACarSizedCloud) {
  const std::string model = std::string(LC_SOURCE_DIR) + "/models/online_landau.pt";
  const auto completer = Completer::load({model, 2, true});
  EXPECT_EQ(completer->manifest().loss_name, "landau");
  EXPECT_EQ(completer->manifest().network.architecture, "seeded");
  EXPECT_GE(completer->manifest().steps, 20000);
  // The PCN demo car: a real KITTI car already in the canonical frame (not redistributable, so
  // only where ../shared/data/real is beside the repository).
  const std::string path = test::realScan("pcn_demo_car.pcd");
  if (path.empty())
    GTEST_SKIP() << "pcn_demo_car.pcd not found (../shared/data/real): the real-car check skipped";
  const PointCloud input = loadPointCloud(path);
  const PointCloud out = completer->complete(input);
  ASSERT_EQ(out.size(), 2048u);
  const AxisAlignedBox box = boundingBox(out);
  // Car-sized in the canonical frame: length ~1 along x, height and width of a car.
  EXPECT_GT(box.extent().x(), 0.8);
  EXPECT_LT(box.extent().x(), 1.25);
  EXPECT_GT(box.extent().y(), 0.15);
  EXPECT_LT(box.extent().y(), 0.5);
  EXPECT_GT(box.extent().z(), 0.25);
  EXPECT_LT(box.extent().z(), 0.6);
  // Fidelity bound: the issue's goal for this car, 0.35e-3 (the shipped model: 0.19e-3; the
  // paper's Landau-CD FoldingNet reaches 1.956e-3 on KITTI).
  EXPECT_LT(fidelity(input, out), 0.35e-3);
}

}  // namespace
}  // namespace lidar_completion
