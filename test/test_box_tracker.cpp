#include "lidar_completion/core/box_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lc = lidar_completion;

namespace {

lc::OrientedBox carBox(double x, double y, double yaw, double length = 4.5) {
  lc::OrientedBox box;
  box.center = Eigen::Vector3d(x, y, 0.75);
  box.length = length;
  box.width = 1.8;
  box.height = 1.5;
  box.yaw = yaw;
  return box;
}

double headingError(double a, double b) {
  return std::fabs(std::remainder(a - b, 2 * M_PI));
}

void expectError(lc::BoxTrackerConfig config, const std::string& key) {
  try {
    config.validate();
    FAIL() << key << ": no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(BoxTracker, KeepsOneIdPerCarAcrossSweeps) {
  lc::BoxTracker tracker;
  // Two parked cars 7 m apart passing the sensor at 8 m/s (the sensor frame), one oncoming car.
  for (int k = 0; k < 30; ++k) {
    const double t = 100.0 + 0.1 * k;
    const auto out =
        tracker.update({carBox(20.0 - 0.8 * k, 5.5, 0.0), carBox(27.0 - 0.8 * k, 5.5, 0.0),
                        carBox(30.0 - 1.8 * k, -2.0, M_PI)},
                       t);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].track_id, 0);
    EXPECT_EQ(out[1].track_id, 1);
    EXPECT_EQ(out[2].track_id, 2);
    EXPECT_EQ(out[0].hits, static_cast<std::size_t>(k + 1));
  }
  EXPECT_EQ(tracker.trackCount(), 3u);
}

TEST(BoxTracker, SmoothsJitterWithoutLaggingAConstantVelocity) {
  lc::BoxTracker tracker;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.15);
  double raw_error = 0, tracked_error = 0, along_bias = 0;
  int counted = 0;
  for (int k = 0; k < 60; ++k) {
    const double x = 30.0 - 1.8 * k, y = -2.0;  // 18 m/s
    const double dx = noise(rng), dy = noise(rng);
    const auto out = tracker.update({carBox(x + dx, y + dy, 0.0)}, 0.1 * k);
    ASSERT_EQ(out[0].track_id, 0);
    if (k < 10)
      continue;  // the filter settles
    raw_error += std::hypot(dx, dy);
    tracked_error += (out[0].box.center.head<2>() - Eigen::Vector2d(x, y)).norm();
    along_bias += out[0].box.center.x() - x;
    ++counted;
  }
  EXPECT_LT(tracked_error / counted, 0.8 * raw_error / counted);
  EXPECT_LT(std::fabs(along_bias / counted), 0.05);  // no lag behind a car at 18 m/s
}

TEST(BoxTracker, KeepsItsHeadingWhenADetectionFacesBackwards) {
  lc::BoxTracker tracker;
  for (int k = 0; k < 10; ++k) {
    const double yaw = (k % 2 == 0) ? 0.3 : 0.3 + M_PI;  // the cluster box's ambiguity
    const auto out = tracker.update({carBox(10.0, 4.0, yaw)}, 0.1 * k);
    EXPECT_EQ(out[0].track_id, 0);
    EXPECT_LT(headingError(out[0].box.yaw, 0.3), 1e-9) << "sweep " << k;
  }
}

TEST(BoxTracker, IgnoresTheHeadingAndSizeOfABoxTurnedAcrossTheCar) {
  lc::BoxTracker tracker;
  tracker.update({carBox(10.0, 4.0, 0.0)}, 0.0);
  lc::OrientedBox across = carBox(10.0, 4.0, M_PI / 2, 2.0);
  const auto out = tracker.update({across}, 0.1);
  EXPECT_EQ(out[0].track_id, 0);
  EXPECT_NEAR(out[0].box.yaw, 0.0, 1e-12);
  EXPECT_NEAR(out[0].box.length, 4.5, 1e-12);
}

TEST(BoxTracker, TakesTheDetectionsHeadingWhenItsOwnWasTheOutlier) {
  lc::BoxTracker tracker;
  lc::OrientedBox first = carBox(20.0, 4.0, M_PI / 3, 2.0);  // a far car's first box, turned
  tracker.update({first}, 0.0);
  lc::TrackedBox last;
  for (int k = 1; k <= 3; ++k)
    last = tracker.update({carBox(20.0, 4.0, 0.0)}, 0.1 * k)[0];
  EXPECT_EQ(last.track_id, 0);
  EXPECT_LT(std::fabs(std::remainder(last.box.yaw, M_PI)), 1e-9);
  EXPECT_NEAR(last.box.length, 4.5, 1e-12);
}

TEST(BoxTracker, StartsNewTracksForFarJumpsAndForgetsStaleOnes) {
  lc::BoxTracker tracker;
  tracker.update({carBox(10.0, 4.0, 0.0)}, 0.0);
  const auto jumped = tracker.update({carBox(14.0, 4.0, 0.0)}, 0.1);  // 4 m in 0.1 s
  EXPECT_EQ(jumped[0].track_id, 1);
  EXPECT_EQ(tracker.trackCount(), 2u);
  const auto later = tracker.update({carBox(14.0, 4.0, 0.0)}, 1.0);  // both coasted > 0.5 s
  EXPECT_EQ(later[0].track_id, 2);
  EXPECT_EQ(tracker.trackCount(), 1u);
}

TEST(BoxTracker, NearestPairIsAssociatedFirst) {
  lc::BoxTracker tracker;
  tracker.update({carBox(0.0, 0.0, 0.0), carBox(3.0, 0.0, 0.0)}, 0.0);
  // Given in the other order, each lands nearest its own track.
  const auto out = tracker.update({carBox(3.1, 0.0, 0.0), carBox(0.2, 0.0, 0.0)}, 0.1);
  EXPECT_EQ(out[0].track_id, 1);
  EXPECT_EQ(out[1].track_id, 0);
}

TEST(BoxTracker, UnusableBoxesAreNotTrackedAndTimeGoingBackForgetsTracks) {
  lc::BoxTracker tracker;
  lc::OrientedBox bad = carBox(5.0, 0.0, 0.0);
  bad.center.x() = std::nan("");
  const auto out = tracker.update({bad, carBox(10.0, 0.0, 0.0)}, 5.0);
  EXPECT_EQ(out[0].track_id, -1);
  EXPECT_TRUE(std::isnan(out[0].box.center.x()));
  EXPECT_EQ(out[1].track_id, 0);
  const auto looped = tracker.update({carBox(10.0, 0.0, 0.0)}, 1.0);  // a bag looped
  EXPECT_EQ(looped[0].track_id, 1);
  EXPECT_EQ(tracker.trackCount(), 1u);
}

TEST(BoxTracker, BoundsTheTracksKept) {
  lc::BoxTrackerConfig config;
  config.max_tracks = 2;
  lc::BoxTracker tracker(config);
  tracker.update({carBox(0.0, 0.0, 0.0)}, 0.0);
  tracker.update({carBox(0.0, 0.0, 0.0), carBox(10.0, 0.0, 0.0)}, 0.1);
  tracker.update({carBox(20.0, 0.0, 0.0)}, 0.2);
  EXPECT_EQ(tracker.trackCount(), 2u);
}

TEST(BoxTracker, ConfigErrorsNameTheKey) {
  auto with = [](auto set) {
    lc::BoxTrackerConfig c;
    set(c);
    return c;
  };
  expectError(with([](auto& c) { c.max_distance = 0; }), "max_distance");
  expectError(with([](auto& c) { c.max_distance = std::nan(""); }), "max_distance");
  expectError(with([](auto& c) { c.max_coast_s = -1; }), "max_coast_s");
  expectError(with([](auto& c) { c.position_gain = 0; }), "position_gain");
  expectError(with([](auto& c) { c.velocity_gain = 1.5; }), "velocity_gain");
  expectError(with([](auto& c) { c.heading_gain = std::nan(""); }), "heading_gain");
  expectError(with([](auto& c) { c.size_gain = 2; }), "size_gain");
  expectError(with([](auto& c) { c.max_heading_residual_deg = 91; }), "max_heading_residual_deg");
  expectError(with([](auto& c) { c.max_tracks = 0; }), "max_tracks");
  expectError(with([](auto& c) { c.heading_misses = 0; }), "heading_misses");
  EXPECT_THROW(lc::BoxTracker(with([](auto& c) { c.max_tracks = 0; })), std::invalid_argument);
}
