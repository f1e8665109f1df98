// Networks, manifests, save/load, TorchScript import and the shipped model.
#include <gtest/gtest.h>
#include <torch/script.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/sha256.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/model/network_io.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  return test::tempDir("lc_model_");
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

// segmentMax against libtorch's segment_reduce (values) and against max(dim) on the padded
// batch (gradients, routed to the row that holds each maximum), in float, double and bfloat16.
TEST(Networks, SegmentMaxEqualsSegmentReduceAndThePaddedMax) {
  torch::manual_seed(6);
  const std::vector<std::int64_t> n{5, 1, 300, 70};
  const torch::Tensor lengths = torch::tensor(n, torch::kLong);
  for (const auto dtype : {torch::kFloat, torch::kDouble, torch::kBFloat16}) {
    SCOPED_TRACE(c10::toString(dtype));
    const torch::Tensor features = torch::randn({376, 130}).to(dtype).requires_grad_(true);
    const torch::Tensor ours = segmentMax(features, lengths);
    EXPECT_TRUE(torch::equal(ours, torch::segment_reduce(features.detach(), "max", lengths)));
    const torch::Tensor weight = torch::randn({4, 130}).to(dtype);
    (ours * weight).sum().backward();
    // The padded reference: each element's rows, padded with -inf, max over dim 1.
    const torch::Tensor reference = features.detach().clone().requires_grad_(true);
    std::vector<torch::Tensor> maxima;
    std::int64_t offset = 0;
    for (const std::int64_t rows : n) {
      maxima.push_back(std::get<0>(reference.narrow(0, offset, rows).max(0)));
      offset += rows;
    }
    (torch::stack(maxima) * weight).sum().backward();
    EXPECT_TRUE(torch::equal(features.grad(), reference.grad()));
  }
  // NaN wins, as in torch.max; malformed lengths are errors.
  torch::Tensor with_nan = torch::zeros({3, 2});
  with_nan[1][0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(
      std::isnan(segmentMax(with_nan, torch::tensor({3}, torch::kLong))[0][0].item<float>()));
  EXPECT_THROW(segmentMax(with_nan, torch::tensor({2}, torch::kLong)), c10::Error);
  EXPECT_THROW(segmentMax(with_nan, torch::tensor({3, 0}, torch::kLong)), c10::Error);
}

// bfloat16 training products: close to float32 in training mode (outputs and gradients), and
// float32 exactly in eval mode, so validation and the node see the float32 network.
// The probe says what a long bfloat16 product measures: within 1% of float64 where products
// accumulate in float32, and far off (a stalled running sum) where they do not.
TEST(Networks, TheBFloat16ProbeAgreesWithALongProduct) {
  torch::manual_seed(3);
  const torch::Tensor a = torch::rand({32, 16384}), b = torch::rand({16384, 32});
  const torch::Tensor exact = torch::mm(a.to(torch::kDouble), b.to(torch::kDouble));
  const torch::Tensor low = torch::mm(a.to(torch::kBFloat16), b.to(torch::kBFloat16));
  const double error = ((low.to(torch::kDouble) - exact).norm() / exact.norm()).item<double>();
  if (bfloat16ProductsAccumulateInFloat())
    EXPECT_LT(error, 0.01);
  else
    EXPECT_GT(error, 0.05);
}

TEST(Networks, BFloat16TrainingProductsStayCloseAndEvalIsFloat32) {
  if (!bfloat16ProductsAccumulateInFloat()) {
    // The trainer does not use them here (Trainer.BFloat16ProductsTrainLikeFloat32 checks the
    // fallback); TheBFloat16ProbeAgreesWithALongProduct checks the probe on this CPU.
    GTEST_SKIP() << "this CPU's bfloat16 products accumulate in bfloat16 (no AVX-512)";
  }
  torch::manual_seed(8);
  for (const NetworkConfig& config : {NetworkConfig::seeded(), NetworkConfig::foldingnet()}) {
    SCOPED_TRACE(config.architecture);
    NetworkConfig small = config;
    if (small.architecture == "foldingnet")
      small.grid_size = 16;
    CompletionNet reference(small), lowered(small);
    lowered->setTrainingMatmulDtype(torch::kBFloat16);
    {
      torch::NoGradGuard no_grad;
      const auto a = reference->parameters(), b = lowered->parameters();
      for (std::size_t i = 0; i < a.size(); ++i)
        b[i].copy_(a[i]);
    }
    const torch::Tensor packed = torch::rand({777, 3}) - 0.5;  // 777 rows: padded to 800 inside
    const torch::Tensor lengths = torch::tensor({500, 277}, torch::kLong);
    auto run = [&](CompletionNet& net) {
      net->zero_grad();
      const NetworkOutput out = net->forwardPacked(packed, lengths);
      (out.fine.square().sum() + out.coarse.sum()).backward();
      return out;
    };
    const NetworkOutput fa = run(reference), fb = run(lowered);
    EXPECT_EQ(fb.fine.scalar_type(), torch::kFloat);
    const double scale = fa.fine.abs().max().item<double>();
    EXPECT_LT((fa.fine - fb.fine).abs().max().item<double>(), 0.02 * scale);
    EXPECT_FALSE(torch::equal(fa.fine, fb.fine)) << "bfloat16 did not take effect";
    // Gradients: the encoder's within 20% (max-pooling rounded features can pick another of
    // the nearly maximal rows), everything after the max-pool within 10% (3-6% measured).
    const auto ga = reference->named_parameters(), gb = lowered->named_parameters();
    for (const auto& item : ga) {
      const torch::Tensor a = item.value().grad(), b = gb[item.key()].grad();
      const bool encoder = item.key().rfind("e1", 0) == 0 || item.key().rfind("e2", 0) == 0;
      EXPECT_LT((a - b).norm().item<double>(), (encoder ? 0.2 : 0.1) * a.norm().item<double>())
          << item.key();
    }
    reference->eval();
    lowered->eval();
    torch::NoGradGuard no_grad;
    EXPECT_TRUE(torch::equal(reference->forwardPacked(packed, lengths).fine,
                             lowered->forwardPacked(packed, lengths).fine));
  }
  CompletionNet net(NetworkConfig::online());
  EXPECT_THROW(net->setTrainingMatmulDtype(torch::kHalf), c10::Error);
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

// box_input: the box term starts at zero (the network without it), then the box changes the
// completion; a missing or mis-shaped box is refused, and each element reads its own row.
TEST(Networks, BoxInputStartsAsTheNetworkWithoutItAndThenReadsTheBox) {
  torch::manual_seed(8);
  NetworkConfig plain = NetworkConfig::seeded();
  NetworkConfig boxed = plain;
  boxed.box_input = true;
  CompletionNet a(plain), b(boxed);
  torch::NoGradGuard no_grad;
  for (const auto& p : a->named_parameters())
    b->named_parameters()[p.key()].copy_(p.value());
  const torch::Tensor x = torch::rand({2, 120, 3}) - 0.5;
  const torch::Tensor box = torch::tensor({0.40f, 0.35f, 0.30f, 0.45f}).view({2, 2});
  EXPECT_TRUE(torch::allclose(a->forward(x).fine, b->forward(x, {}, box).fine));
  EXPECT_EQ(b->parameterCount() - a->parameterCount(), 2 * 64 + 64 + 64 * 256 + 256);
  b->named_parameters()["b2.weight"].normal_(0, 0.1);
  const torch::Tensor wide = b->forward(x, {}, box).fine;
  const torch::Tensor narrow = b->forward(x, {}, box * 0.8).fine;
  EXPECT_GT((wide - narrow).abs().max().item<float>(), 1e-4);
  // Each element reads its own row: element 0 alone gives element 0 of the batch.
  const torch::Tensor first = b->forward(x.narrow(0, 0, 1), {}, box.narrow(0, 0, 1)).fine;
  EXPECT_TRUE(torch::allclose(first[0], wide[0], 1e-5, 1e-5));
  EXPECT_THROW(b->forward(x), c10::Error);
  EXPECT_THROW(b->forward(x, {}, torch::ones({1, 2})), c10::Error);
  EXPECT_THROW(b->forward(x, {}, torch::ones({2, 3})), c10::Error);
  // A network without it ignores a box.
  EXPECT_TRUE(torch::equal(a->forward(x).fine, a->forward(x, {}, box).fine));
}

// The mirror encoder's global feature is the encoder's on the input with its mirror image, so
// a car seen from its left and the same car seen from its right get the same feature; each
// element of a ragged batch reads only its own points.
TEST(Networks, TheMirrorEncoderCannotTellWhichSideWasSeen) {
  torch::manual_seed(9);
  NetworkConfig config = NetworkConfig::seeded();
  config.mirror_encoder = true;
  CompletionNet net(config);
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::rand({70, 3}) - 0.5, b = torch::rand({40, 3}) - 0.5;
  const torch::Tensor flip = torch::tensor({1.0f, 1.0f, -1.0f});
  const torch::Tensor packed = torch::cat({a, b}), lengths = torch::tensor({70, 40}, torch::kLong);
  const Encoding mirrored = net->encodeWithMirror(packed, lengths);
  const Encoding flipped = net->encodeWithMirror(torch::cat({a * flip, b}), lengths);
  EXPECT_TRUE(torch::allclose(mirrored.global, flipped.global, 1e-6, 1e-6));
  const Encoding plain = net->encodePacked(packed, lengths);
  EXPECT_GT((mirrored.global - plain.global).abs().max().item<float>(), 1e-4);
  // Element 1 alone, encoded with its mirror image appended by hand.
  const Encoding b_alone =
      net->encodePacked(torch::cat({b, b * flip}), torch::tensor({80}, torch::kLong));
  EXPECT_TRUE(torch::allclose(mirrored.global[1], b_alone.global[0], 1e-6, 1e-6));
  ASSERT_EQ(mirrored.point_features.size(0), 110);
  EXPECT_TRUE(torch::allclose(mirrored.point_features.narrow(0, 70, 40),
                              b_alone.point_features.narrow(0, 0, 40), 1e-6, 1e-6));
  // forward uses it: the completion of the batch is that of each element alone.
  const torch::Tensor fine = net->forwardPacked(packed, lengths).fine;
  EXPECT_TRUE(torch::allclose(fine[1], net->forward(b.unsqueeze(0)).fine[0], 1e-5, 1e-5));
  config.mirror_encoder = false;
  CompletionNet without(config);
  EXPECT_EQ(net->parameterCount(), without->parameterCount());
}

// canonical_side: a car seen from its right is completed as the mirror image of the same car
// seen from its left (exactly: the network sees the same input), each element of a batch on its
// own, and gradients flow through the flips; without it the two completions differ.
TEST(Networks, TheCanonicalSideCompletesEitherSideAsMirrorImages) {
  torch::manual_seed(10);
  NetworkConfig config = NetworkConfig::seeded();
  config.canonical_side = true;
  CompletionNet net(config);
  const torch::Tensor flip = torch::tensor({1.0f, 1.0f, -1.0f});
  torch::Tensor left = torch::rand({60, 3}) - 0.5;
  left.select(1, 2).sub_(0.3);  // mostly at z < 0
  const torch::Tensor other = torch::rand({25, 3}) - 0.5;
  const torch::Tensor lengths = torch::tensor({60, 25}, torch::kLong);
  const NetworkOutput seen_left = net->forwardPacked(torch::cat({left, other}), lengths);
  const NetworkOutput seen_right = net->forwardPacked(torch::cat({left * flip, other}), lengths);
  EXPECT_TRUE(torch::allclose(seen_right.fine[0], seen_left.fine[0] * flip, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(seen_right.coarse[0], seen_left.coarse[0] * flip, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(seen_right.fine[1], seen_left.fine[1], 1e-5, 1e-6));
  EXPECT_TRUE(
      torch::allclose(seen_left.fine[0], net->forward(left.unsqueeze(0)).fine[0], 1e-5, 1e-6));
  seen_right.fine.square().sum().backward();
  for (const auto& p : net->parameters())
    ASSERT_TRUE(p.grad().defined() && torch::isfinite(p.grad()).all().item<bool>());
  config.canonical_side = false;
  torch::manual_seed(10);
  CompletionNet plain(config);
  torch::NoGradGuard no_grad;
  const torch::Tensor a = plain->forward((left * flip).unsqueeze(0)).fine[0];
  const torch::Tensor b = plain->forward(left.unsqueeze(0)).fine[0] * flip;
  EXPECT_GT((a - b).abs().max().item<float>(), 1e-3);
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
  EXPECT_FALSE(back.box_input);  // the default, and every manifest written before the key
  EXPECT_TRUE(
      NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, box_input: true}")).box_input);
  EXPECT_THROW(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, box_input: maybe}")),
               std::invalid_argument);
  EXPECT_THROW(NetworkConfig::fromYaml(YAML::Load("{architecture: torchscript, box_input: true}"))
                   .validate(),
               std::invalid_argument);
  EXPECT_FALSE(back.mirror_encoder);  // the default, and every manifest written before the key
  EXPECT_TRUE(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, mirror_encoder: true}"))
                  .mirror_encoder);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: torchscript, mirror_encoder: true}"))
          .validate(),
      std::invalid_argument);
  EXPECT_FALSE(back.canonical_side);  // the default, and every manifest written before the key
  EXPECT_TRUE(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, canonical_side: true}"))
                  .canonical_side);
  EXPECT_THROW(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, canonical_side: 2}")),
               std::invalid_argument);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: torchscript, canonical_side: true}"))
          .validate(),
      std::invalid_argument);
  try {
    NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, seeds: 3}"));
    ADD_FAILURE() << "an unknown key must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seeds"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, input_seeds: two}")),
               std::invalid_argument);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: online, input_seeds: 8}")).validate(),
      std::invalid_argument);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, input_seeds: 0}")).validate(),
      std::invalid_argument);
  EXPECT_THROW(NetworkConfig::fromYaml(YAML::Load("{architecture: seeded, refine_neighbors: 100}"))
                   .validate(),
               std::invalid_argument);
  EXPECT_THROW(
      NetworkConfig::fromYaml(YAML::Load("{architecture: online, refine_neighbors: 8}")).validate(),
      std::invalid_argument);
  // Sizes whose product overflows int (a fuzzing finding) are refused, not wrapped.
  for (const char* huge : {"{architecture: seeded, coarse_points: 640000003}",
                           "{architecture: seeded, input_seeds: 2000000000}",
                           "{architecture: foldingnet, grid_size: 65536}"}) {
    try {
      NetworkConfig::fromYaml(YAML::Load(huge)).validate();
      ADD_FAILURE() << huge << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("2^20"), std::string::npos) << e.what();
    }
  }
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

TEST(ComputeThreads, SetTorchAndOpenBlasPoolsTogether) {
  // Debian's libtorch runs on OpenBLAS, whose own pool at::set_num_threads does not touch.
  EXPECT_EQ(setComputeThreads(2), 2);
  EXPECT_EQ(at::get_num_threads(), 2);
  EXPECT_EQ(setComputeThreads(1), 1);
  EXPECT_EQ(at::get_num_threads(), 1);
  EXPECT_THROW(setComputeThreads(0), std::invalid_argument);
  EXPECT_EQ(at::get_num_threads(), 1);
}

TEST(ModelFiles, SaveLoadRoundTripGivesIdenticalOutputs) {
  torch::manual_seed(3);
  const fs::path dir = tempDir();
  CompletionNet net(NetworkConfig::online());
  ModelManifest manifest;
  manifest.loss_name = "landau";
  manifest.loss_params = {{"offset", "mode"}};
  manifest.loss_terms = {{"low_band", "weight 0.5, band 0.1, two-sided"}};
  manifest.metrics = {{"val_cd_l1_x1e3", 12.5}};
  const std::string path = (dir / "m.pt").string();
  saveNetwork(net, manifest, path);
  const auto completer = Completer::load({path, 1, true, {}});
  EXPECT_EQ(completer->manifest().loss_name, "landau");
  EXPECT_EQ(completer->manifest().loss_terms, manifest.loss_terms);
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

// A box_input model file: the manifest keeps the key, the completer passes the box, and without
// a box it tells the network the input's own extents.
TEST(ModelFiles, ABoxInputModelIsToldTheBoxOrTheInputsOwnExtents) {
  torch::manual_seed(5);
  const fs::path dir = tempDir();
  NetworkConfig config = NetworkConfig::seeded();
  config.box_input = true;
  CompletionNet net(config);
  {
    torch::NoGradGuard no_grad;
    net->named_parameters()["b2.weight"].normal_(0, 0.1);
  }
  const std::string path = (dir / "boxed.pt").string();
  saveNetwork(net, ModelManifest{}, path);
  const auto completer = Completer::load({path, 1, true, {}});
  ASSERT_TRUE(completer->manifest().network.box_input);
  std::mt19937 rng(test::testSeed(6));
  const PointCloud input = test::randomCloud(rng, 200, 0.15);
  const BoxProportions car{0.40, 0.35};
  const PointCloud told = completer->complete(input, car);
  EXPECT_EQ(told, completer->complete(input, car));
  EXPECT_NE(told, completer->complete(input, BoxProportions{0.30, 0.45}));
  EXPECT_EQ(completer->complete(input),
            completer->complete(input, BoxProportions::ofCanonicalPoints(input)));
  for (const BoxProportions bad :
       {BoxProportions{0, 0.3}, BoxProportions{0.4, std::nan("")}, BoxProportions{-0.4, 0.3}}) {
    EXPECT_THROW(completer->complete(input, bad), InvalidInput);
    EXPECT_THROW(completer->completeBatch({input, input}, {car, bad}), InvalidInput);
  }
  // In a batch each object is told its own box (or, without one, its own extents).
  const std::vector<PointCloud> batch =
      completer->completeBatch({input, input}, {car, std::nullopt});
  ASSERT_EQ(batch.size(), 2u);
  test::expectCloudsNear(batch[0], told, 1e-5);
  test::expectCloudsNear(batch[1], completer->complete(input), 1e-5);
  EXPECT_THROW(completer->completeBatch({input, input}, {car}), std::invalid_argument);
}

void expectModelError(const std::string& path, const std::string& fragment) {
  try {
    Completer::load({path, 1, false, {}});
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
  expectEditedManifestRejected("dtype", "split: train", "split: train\n  matmul_dtype: float16",
                               "training.matmul_dtype must be float32 or bfloat16, got 'float16'");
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
  const auto completer = Completer::load({path, 1, false, {}});
  const PointCloud input{{0, 0, 0}, {1, 0, 0}};
  const PointCloud out = completer->complete(input);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_NEAR(out[0].x(), 0.25, 1e-6);
  EXPECT_NEAR(out[1].x(), 0.75, 1e-6);
  // A batch is completed one by one through the module.
  const PointCloud other{{0, 0, 0}, {0, 2, 0}, {0, 4, 0}};
  const std::vector<PointCloud> batch = completer->completeBatch({input, other});
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_EQ(batch[0], out);
  EXPECT_EQ(batch[1], completer->complete(other));
  // The same file named as a native model is refused by its manifest.
  fs::copy_file(path, dir / "user_native.pt", fs::copy_options::overwrite_existing);
  manifest.weights_file = "user_native.pt";
  manifest.save(manifestPathFor((dir / "user_native.pt").string()));
  expectModelError((dir / "user_native.pt").string(), "TorchScript model");
}

// The surface projection can change between calls (the node's dynamic_reconfigure): radius 0
// gives the network's own points, the default puts many of them on the measured side, and a bad
// setting is refused and changes nothing.
TEST(ShippedModel, SurfaceProjectionChangesBetweenCalls) {
  const auto completer =
      Completer::load({std::string(LC_SOURCE_DIR) + "/models/online_landau.pt", 1, true, {}});
  std::mt19937 rng(test::testSeed(9));
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointCloud side;  // the near side of a car-sized box in the canonical frame (z = -0.2)
  for (int i = 0; i < 400; ++i)
    side.emplace_back(u(rng), 0.3 * u(rng), -0.2);
  const auto onSide = [](const PointCloud& cloud) {
    return std::count_if(cloud.begin(), cloud.end(),
                         [](const Eigen::Vector3d& p) { return std::abs(p.z() + 0.2) < 1e-9; });
  };
  const PointCloud projected = completer->complete(side);
  SurfaceProjectionConfig off;
  off.radius = 0;
  completer->setSurfaceProjection(off);
  const PointCloud network = completer->complete(side);
  EXPECT_EQ(onSide(network), 0);
  EXPECT_GT(onSide(projected), 100);
  SurfaceProjectionConfig bad;
  bad.radius = -1;
  EXPECT_THROW(completer->setSurfaceProjection(bad), std::invalid_argument);
  EXPECT_EQ(completer->surfaceProjection().radius, 0.0) << "a refused setting changed it";
  completer->setSurfaceProjection(SurfaceProjectionConfig{});
  EXPECT_EQ(completer->complete(side), projected);
}

/// Both shipped models: online_landau.pt (exact boxes: tracks) and online_landau_clusters.pt
/// (trained with box noise for the cluster segmenter's boxes, launch/robot.launch).
class ShippedModels : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedModels, LoadAndCompleteTheRealScanIntoACarSizedCloud) {
  const std::string model = std::string(LC_SOURCE_DIR) + "/models/" + GetParam();
  const auto completer = Completer::load({model, 2, true, {}});
  EXPECT_EQ(completer->manifest().loss_name, "landau");
  EXPECT_EQ(completer->manifest().network.architecture, "seeded");
  EXPECT_GE(completer->manifest().lineageSteps(), 20000);  // a fine-tune's with its init model's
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
  // Fidelity bound: the issue's goal for this car, 0.35e-3 (the model cards, models/*.eval.md:
  // online_landau 0.105e-3, the clusters model 0.155e-3; the paper's Landau-CD FoldingNet
  // reaches 1.956e-3 on KITTI).
  EXPECT_LT(fidelity(input, out), 0.35e-3);
}

// A sweep's objects in one forward pass give each object's own completion (the node's batched
// path): the same points within float rounding, projection included, whatever the objects'
// sizes (one of them over the manifest's input cap) and their order.
TEST_P(ShippedModels, ABatchCompletesEachObjectAsAloneWouldWithinRounding) {
  const auto completer =
      Completer::load({std::string(LC_SOURCE_DIR) + "/models/" + GetParam(), 1, true, {}});
  std::mt19937 rng(test::testSeed(12));
  std::vector<PointCloud> inputs;
  for (const int n : {40, 300, 1200, 3000, 7})
    inputs.push_back(test::randomCloud(rng, n, 0.2));
  const std::vector<PointCloud> batch = completer->completeBatch(inputs);
  ASSERT_EQ(batch.size(), inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    SCOPED_TRACE(i);
    test::expectCloudsNear(batch[i], completer->complete(inputs[i]), 1e-4);
  }
  const std::vector<PointCloud> reversed =
      completer->completeBatch({inputs.rbegin(), inputs.rend()});
  test::expectCloudsNear(reversed.front(), batch.back(), 1e-4);
  EXPECT_TRUE(completer->completeBatch({}).empty());
  // A bad input anywhere in the batch: the error names it, and nothing is completed.
  inputs[2][5].x() = std::nan("");
  EXPECT_THROW(completer->completeBatch(inputs), InvalidInput);
  EXPECT_THROW(completer->completeBatch({inputs[0], PointCloud{}}), InvalidInput);
}

TEST_P(ShippedModels, WereTrainedAgainstTheVisibleSurface) {
  // Since sessions 20 (online_landau) and 21 (online_landau_clusters): the truth is the shell a
  // sensor outside the car could see, not the seats and floors inside the meshes.
  const std::string model = std::string(LC_SOURCE_DIR) + "/models/" + GetParam();
  const std::string config = model.substr(0, model.size() - 3) + ".train.yaml";
  EXPECT_EQ(YAML::LoadFile(config)["complete_surface"].as<std::string>(), "visible") << config;
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedModels,
                         ::testing::Values("online_landau.pt", "online_landau_clusters.pt"));

// Since session 25 the tracks model's encoder reads its input with its mirror image
// (network.mirror_encoder): a car seen from its left and from its right is completed alike. The
// clusters model (no mirror encoder) is the contrast that shows the check can fail.
TEST(ShippedModel, TheTracksModelCompletesEitherSideAlike) {
  const std::string models = std::string(LC_SOURCE_DIR) + "/models/";
  SurfaceProjectionConfig off;  // the network's own points: the projection would mirror too
  off.radius = 0;
  std::mt19937 rng(test::testSeed(11));
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointCloud left, right;  // one side of a car-sized box and its mirror image (canonical z -> -z)
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d p(u(rng), 0.3 * u(rng), -0.2 + 0.02 * u(rng));
    left.push_back(p);
    right.emplace_back(p.x(), p.y(), -p.z());
  }
  const auto sideGap = [&](Completer& completer) {
    return chamferMetrics(completer.complete(left), completer.complete(right)).cd_l1;
  };
  const auto tracks = Completer::load({models + "online_landau.pt", 1, true, off});
  const auto clusters = Completer::load({models + "online_landau_clusters.pt", 1, true, off});
  EXPECT_TRUE(tracks->manifest().network.mirror_encoder);
  EXPECT_FALSE(clusters->manifest().network.mirror_encoder);
  const double tracks_gap = sideGap(*tracks), clusters_gap = sideGap(*clusters);
  std::cout << "CD-L1 between the completions of either side: tracks model " << tracks_gap
            << ", clusters model " << clusters_gap << "\n";
  EXPECT_LT(tracks_gap, 0.5 * clusters_gap);
}

TEST(ShippedModel, TheClustersModelWasTrainedWithBoxNoise) {
  // Its training config ships beside it; the manifest records the bfloat16 products.
  const std::string root = std::string(LC_SOURCE_DIR) + "/models/online_landau_clusters";
  const YAML::Node config = YAML::LoadFile(root + ".train.yaml");
  EXPECT_GT(config["box_noise_along"].as<double>(), 0);
  EXPECT_EQ(config["box_flip_probability"].as<double>(), 0.5);
  EXPECT_EQ(ModelManifest::load(root + ".yaml").training_matmul_dtype, "bfloat16");
}

}  // namespace
}  // namespace lidar_completion
