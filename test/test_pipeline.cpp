// The completion node's per-object work without ROS (model/pipeline.h): the sensor-frame round
// trip, every status, the MMD gate and refresh policies, tracks processed concurrently.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>

#include "lidar_completion/core/metrics.h"
#include "lidar_completion/core/parallel.h"
#include "lidar_completion/core/point_support.h"
#include "lidar_completion/model/completer.h"
#include "lidar_completion/model/network_io.h"
#include "lidar_completion/model/pipeline.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  return test::tempDir("lc_pipeline_");
}

std::unique_ptr<Completer> randomOnlineModel(const std::string& name) {
  torch::manual_seed(5);
  CompletionNet net(NetworkConfig::online());
  const std::string path = (tempDir() / (name + ".pt")).string();
  const ModelManifest defaults;
  saveNetwork(net, defaults, path);
  return Completer::load({path, 1, true, {}});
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
  // Fidelity and Consistency as the pairwise metrics give them in the canonical frame (the
  // pipeline indexes each completion once and keeps the track's tree for its next sweep).
  PointCloud moved = points;
  for (auto& p : moved)
    p += Eigen::Vector3d(0.02, -0.01, 0.0);
  const ObjectResult third = pipeline.process(moved, box, 7);
  const CanonicalFrame frame = CanonicalFrame::fromBox(box);
  const PointCloud before = frame.toCanonical(second.completed),
                   after = frame.toCanonical(third.completed);
  EXPECT_GT(third.consistency, 0.0);
  EXPECT_NEAR(third.consistency, chamferMetrics(before, after).cd_l1, 1e-9);
  EXPECT_NEAR(third.fidelity, fidelity(frame.toCanonical(moved), after), 1e-9);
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
  EXPECT_TRUE(first.seen_distance.empty() && first.mirror_distance.empty()) << "off by default";
  // Point support: per published point (kept ones too), metres to the scan and to its mirror.
  keeping.setPointSupport(true);
  const ObjectResult supported = keeping.process(points, box, -1);
  ASSERT_TRUE(supported.completedOk()) << supported.message;
  const PointSupport expected = pointSupport(supported.completed, points, box);
  EXPECT_EQ(supported.seen_distance, expected.seen_m);
  EXPECT_EQ(supported.mirror_distance, expected.mirror_m);
  EXPECT_EQ(supported.seen_distance.size(), 2048u + points.size());
  EXPECT_EQ(supported.seen_distance.back(), 0.0f) << "a kept point is on the scan";
  EXPECT_TRUE(keeping.process({}, box, 1).seen_distance.empty()) << "a failure carries none";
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

// Track accumulation: a tracked object is completed from what its track has seen, in its box
// frame, exactly as if the accumulated points had come in one message; untracked, boxless and
// bad objects are not accumulated, and the memory survives an unchanged config.
TEST(Pipeline, TrackAccumulationCompletesWhatTheTrackHasSeen) {
  std::mt19937 rng(test::testSeed(21));
  PipelineConfig config;
  config.track_accumulation.enabled = true;
  config.keep_measured_points = true;
  CompletionPipeline accumulating(randomOnlineModel("acc"), nullptr, config);
  CompletionPipeline plain(randomOnlineModel("acc"), nullptr, PipelineConfig{});
  TrackAccumulator expected(config.track_accumulation);
  OrientedBox before = carBox(), after = carBox();
  after.center += Eigen::Vector3d(1.2, 0.3, 0);
  after.yaw = 0.2;
  const PointCloud front = sideOfBox(rng, before), rear = sideOfBox(rng, after);
  const ObjectResult first = accumulating.process(front, before, 3, 1.0);
  ASSERT_TRUE(first.completedOk()) << first.message;
  EXPECT_EQ(first.points_accumulated, 0u);
  EXPECT_EQ(first.sweeps_accumulated, 1u);
  expected.accumulate(3, front, before, 1.0);
  const PointCloud seen = expected.accumulate(3, rear, after, 1.1).points;
  ASSERT_GT(seen.size(), rear.size());
  const ObjectResult second = accumulating.process(rear, after, 3, 1.1);
  ASSERT_TRUE(second.completedOk()) << second.message;
  EXPECT_EQ(second.points_in, rear.size());
  EXPECT_EQ(second.points_accumulated, seen.size() - rear.size());
  EXPECT_EQ(second.sweeps_accumulated, 2u);
  EXPECT_FALSE(second.track_restarted);
  EXPECT_EQ(second.points_measured, seen.size()) << "kept points are what was completed";
  const ObjectResult reference = plain.process(seen, after, -1, 1.1);
  ASSERT_TRUE(reference.completedOk()) << reference.message;
  ASSERT_EQ(reference.points_out, second.points_out);
  for (std::size_t i = 0; i < reference.points_out; ++i)
    ASSERT_TRUE(second.completed[i].isApprox(reference.completed[i], 1e-9)) << i;
  EXPECT_NEAR(second.fidelity, reference.fidelity, 1e-12);
  // Not accumulated: untracked, without a box, or a bad sweep (which leaves the memory as it was).
  EXPECT_EQ(accumulating.process(rear, after, -1, 1.2).points_accumulated, 0u);
  EXPECT_EQ(accumulating.process(rear, std::nullopt, 3, 1.2).points_accumulated, 0u);
  PointCloud nan = rear;
  nan[0].x() = std::nan("");
  EXPECT_EQ(accumulating.process(nan, after, 3, 1.2).status, ObjectStatus::non_finite);
  accumulating.setTrackAccumulation(config.track_accumulation);  // unchanged: memories kept
  EXPECT_EQ(accumulating.process(front, before, 3, 1.3).sweeps_accumulated, 2u);
  TrackAccumulationConfig shorter = config.track_accumulation;
  shorter.window_s = 1.0;
  accumulating.setTrackAccumulation(shorter);  // changed: every track starts afresh
  EXPECT_EQ(accumulating.process(rear, after, 3, 1.4).points_accumulated, 0u);
  OrientedBox flipped = after;  // another car under the same id: the memory is dropped
  flipped.yaw += M_PI;
  const ObjectResult other = accumulating.process(rear, flipped, 3, 1.5);
  EXPECT_TRUE(other.track_restarted);
  EXPECT_EQ(other.points_accumulated, 0u);
  shorter.voxel_size = -1;
  EXPECT_THROW(accumulating.setTrackAccumulation(shorter), std::invalid_argument);
}

// A fixed frame reaches the accumulator: a parked track is reported parked from its third sweep
// and, with parked_only, a track not parked is completed from its sweep alone.
TEST(Pipeline, TrackAccumulationInAFixedFrame) {
  std::mt19937 rng(test::testSeed(22));
  PipelineConfig config;
  config.track_accumulation.enabled = true;
  config.track_accumulation.parked_only = true;
  CompletionPipeline pipeline(randomOnlineModel("fixed"), nullptr, config);
  const OrientedBox box = carBox();
  Eigen::Isometry3d to_fixed = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 4; ++k) {
    to_fixed.translation() = Eigen::Vector3d(0.5 * k, 0, 0);  // the sensor drives on
    OrientedBox moved = box;  // the parked car, seen from the moving sensor
    moved.center -= to_fixed.translation();
    const ObjectResult r = pipeline.process(sideOfBox(rng, moved), moved, 4, 0.1 * k, to_fixed);
    ASSERT_TRUE(r.completedOk()) << r.message;
    EXPECT_EQ(r.track_parked, k >= 2) << "sweep " << k;
    // parked_only holds the memory back until the track is parked, and its memory then starts
    // afresh in the fixed frame (the box-frame one is not moved by a box it does not trust).
    EXPECT_EQ(r.points_accumulated > 0, k >= 3) << "sweep " << k;
  }
  const ObjectResult no_frame = pipeline.process(sideOfBox(rng, box), box, 4, 0.5);
  EXPECT_FALSE(no_frame.track_parked);
  EXPECT_EQ(no_frame.points_accumulated, 0u);
}

// parked_box_refit: a parked track's box is refitted to its accumulated points (here a flank
// seen whole: the length as seen, the width grown to the prior), a track not parked keeps the
// given box, and so does every track with the refit off.
TEST(Pipeline, AParkedTracksBoxIsRefittedToWhatItHasSeen) {
  std::mt19937 rng(test::testSeed(23));
  PipelineConfig config;
  config.track_accumulation.enabled = true;
  config.track_accumulation.parked_only = true;
  config.parked_box_refit.enabled = true;
  CompletionPipeline pipeline(randomOnlineModel("refit"), nullptr, config);
  config.parked_box_refit.enabled = false;
  CompletionPipeline given_boxes(randomOnlineModel("refit"), nullptr, config);
  const OrientedBox box = carBox();
  const VehicleBoxConfig prior;
  Eigen::Isometry3d to_fixed = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 4; ++k) {
    to_fixed.translation() = Eigen::Vector3d(0.5 * k, 0, 0);
    OrientedBox moved = box;
    moved.center -= to_fixed.translation();
    PointCloud points;  // the flank facing the sensor (at the origin), its whole length
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int i = 0; i < 300; ++i) {
      points.emplace_back(moved.center.x() + moved.length * u(rng),
                          moved.center.y() - moved.width / 2, moved.center.z() + u(rng));
    }
    const ObjectResult r = pipeline.process(points, moved, 4, 0.1 * k, to_fixed);
    ASSERT_TRUE(r.completedOk()) << r.message;
    EXPECT_EQ(r.box_refitted, k >= 2) << "sweep " << k;
    if (k >= 2) {
      EXPECT_NEAR(r.box.width, prior.prior_width, 1e-9);
      EXPECT_GT(r.box.length, box.length - 0.1);
      EXPECT_NEAR(r.box.height, box.height, 1e-12);
    } else {
      EXPECT_NEAR(r.box.width, box.width, 1e-12);
    }
    const ObjectResult g = given_boxes.process(points, moved, 4, 0.1 * k, to_fixed);
    EXPECT_FALSE(g.box_refitted);
    EXPECT_NEAR(g.box.width, box.width, 1e-12);
  }
  PipelineConfig bad;
  bad.parked_box_refit.max_center_shift_m = 0;
  EXPECT_NE(test::validationError(bad).find("max_center_shift_m must be"), std::string::npos);
}

// The MMD gate for every object; exact values per mmd_refresh: every (in process), budget (per
// track in refreshMmd, published with their age on the track's next object), off.
TEST(Pipeline, AnObjectWithoutABoxGetsItsWholeVehicleBox) {
  // The flank of a car parked 6 m to the left of the sensor (at the origin), seen alone.
  PointCloud flank;
  for (int i = 0; i <= 90; ++i) {
    for (int k = 0; k < 5; ++k)
      flank.emplace_back(8 + 0.05 * i, 5.1, -1.5 + 0.3 * k);
  }
  CompletionPipeline whole(randomOnlineModel("pipe_box"), nullptr, PipelineConfig{});
  const ObjectResult r = whole.process(flank, std::nullopt, -1);
  ASSERT_TRUE(r.completedOk()) << r.message;
  const VehicleBoxConfig prior;
  EXPECT_NEAR(r.box.width, prior.prior_width, 1e-9);
  EXPECT_NEAR(r.box.center.y(), 5.1 + prior.prior_width / 2, 1e-6);  // grown away from the sensor
  PipelineConfig smallest;
  smallest.fit_vehicle_boxes = false;
  CompletionPipeline tight(randomOnlineModel("pipe_box"), nullptr, smallest);
  const ObjectResult t = tight.process(flank, std::nullopt, -1);
  ASSERT_TRUE(t.completedOk()) << t.message;
  EXPECT_NEAR(t.box.center.y(), 5.1, 0.01);  // the smallest box sits on the flank
  // A given box is used as it is, and a bad vehicle-box setting is refused by name.
  const ObjectResult given = whole.process(flank, t.box, -1);
  EXPECT_NEAR(given.box.center.y(), t.box.center.y(), 1e-12);
  PipelineConfig bad;
  bad.vehicle_box.prior_width = -1;
  try {
    bad.validate();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("prior_width"), std::string::npos) << e.what();
  }
}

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
