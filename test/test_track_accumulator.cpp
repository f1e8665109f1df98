#include "lidar_completion/core/track_accumulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lc = lidar_completion;

namespace {

lc::OrientedBox carBox(double x, double y, double yaw) {
  lc::OrientedBox box;
  box.center = Eigen::Vector3d(x, y, 0.75);
  box.length = 4.5;
  box.width = 1.8;
  box.height = 1.5;
  box.yaw = yaw;
  return box;
}

/// n points of the car's body in its box frame, on its front half (x > 0) or its rear half.
lc::PointCloud bodyPoints(std::size_t n, bool front, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(front ? 0.1 : -2.2, front ? 2.2 : -0.1);
  std::uniform_real_distribution<double> across(-0.9, 0.9), up(-0.7, 0.7);
  lc::PointCloud cloud(n);
  for (auto& p : cloud)
    p = Eigen::Vector3d(along(rng), across(rng), up(rng));
  return cloud;
}

lc::PointCloud inSensorFrame(const lc::PointCloud& box_points, const lc::OrientedBox& box) {
  lc::PointCloud out;
  for (const auto& q : box_points)
    out.push_back(box.fromBox(q));
  return out;
}

lc::TrackAccumulationConfig enabled() {
  lc::TrackAccumulationConfig config;
  config.enabled = true;
  return config;
}

}  // namespace

TEST(OrientedBox, FromBoxInvertsToBox) {
  const lc::OrientedBox box = carBox(12.0, -3.0, 0.7);
  const Eigen::Vector3d p(10.3, -2.1, 1.4);
  EXPECT_LT((box.fromBox(box.toBox(p)) - p).norm(), 1e-12);
  EXPECT_LT((box.fromBox(Eigen::Vector3d::Zero()) - box.center).norm(), 1e-12);
}

TEST(TrackAccumulator, FirstSweepIsTheInputUnchanged) {
  lc::TrackAccumulator accumulator(enabled());
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud sweep = inSensorFrame(bodyPoints(300, true, 1), box);
  const auto r = accumulator.accumulate(5, sweep, box, 100.0);
  EXPECT_EQ(r.sweeps, 1u);
  EXPECT_EQ(r.points, sweep);
  EXPECT_EQ(accumulator.trackCount(), 1u);
}

TEST(TrackAccumulator, FollowsAMovingTurningCar) {
  lc::TrackAccumulator accumulator(enabled());
  const lc::PointCloud front = bodyPoints(200, true, 2), rear = bodyPoints(200, false, 3);
  const lc::OrientedBox before = carBox(8.0, 2.0, 0.3), after = carBox(9.5, 2.6, 0.45);
  accumulator.accumulate(7, inSensorFrame(front, before), before, 10.0);
  const lc::PointCloud sweep = inSensorFrame(rear, after);
  const auto r = accumulator.accumulate(7, sweep, after, 10.1);
  EXPECT_EQ(r.sweeps, 2u);
  ASSERT_GT(r.points.size(), sweep.size());
  for (std::size_t i = 0; i < sweep.size(); ++i)
    EXPECT_EQ(r.points[i], sweep[i]);
  // The earlier front points, thinned to one per voxel, where the car now is.
  EXPECT_LE(r.points.size(), sweep.size() + front.size());
  for (std::size_t i = sweep.size(); i < r.points.size(); ++i) {
    const Eigen::Vector3d q = after.toBox(r.points[i]);
    double nearest = 1e9;
    for (const auto& f : front)
      nearest = std::min(nearest, (f - q).norm());
    EXPECT_LT(nearest, 1e-9);
  }
}

TEST(TrackAccumulator, ASideSeenAgainIsNotDoubled) {
  lc::TrackAccumulator accumulator(enabled());
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud sweep = inSensorFrame(bodyPoints(400, true, 4), box);
  for (int k = 0; k < 5; ++k)
    accumulator.accumulate(1, sweep, box, 1.0 + 0.1 * k);
  const auto r = accumulator.accumulate(1, sweep, box, 1.5);
  EXPECT_EQ(r.points.size(), sweep.size());
  EXPECT_EQ(r.sweeps, 1u);  // every remembered voxel was overwritten by the newest sweep
}

TEST(TrackAccumulator, ForgetsPointsOlderThanTheWindow) {
  lc::TrackAccumulationConfig config = enabled();
  config.window_s = 1.0;
  lc::TrackAccumulator accumulator(config);
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud front = inSensorFrame(bodyPoints(100, true, 5), box);
  const lc::PointCloud rear = inSensorFrame(bodyPoints(100, false, 6), box);
  accumulator.accumulate(1, front, box, 0.0);
  EXPECT_GT(accumulator.accumulate(1, rear, box, 0.9).points.size(), rear.size());
  const auto late = accumulator.accumulate(1, rear, box, 1.5);  // the front is 1.5 s old
  EXPECT_EQ(late.points.size(), rear.size());
}

TEST(TrackAccumulator, KeepsAtMostMaxPointsTheNewestFirst) {
  lc::TrackAccumulationConfig config = enabled();
  config.max_points = 150;
  config.voxel_size = 0.01;
  lc::TrackAccumulator accumulator(config);
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud old_side = inSensorFrame(bodyPoints(100, true, 7), box);
  const lc::PointCloud new_side = inSensorFrame(bodyPoints(100, false, 8), box);
  accumulator.accumulate(1, old_side, box, 0.0);
  accumulator.accumulate(1, new_side, box, 0.1);
  lc::PointCloud probe{box.center + Eigen::Vector3d(0, 0, 5)};  // a voxel no side occupies
  const auto r = accumulator.accumulate(1, probe, box, 0.2);
  ASSERT_EQ(r.points.size(), 1u + 150u);
  std::size_t rear = 0;
  for (std::size_t i = 1; i < r.points.size(); ++i)
    rear += box.toBox(r.points[i]).x() < 0;
  EXPECT_EQ(rear, 100u);  // all of the newer sweep, 50 of the older one
  EXPECT_EQ(r.sweeps, 3u);
}

TEST(TrackAccumulator, StartsAfreshWhenTimeGoesBack) {
  lc::TrackAccumulator accumulator(enabled());
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud front = inSensorFrame(bodyPoints(100, true, 9), box);
  const lc::PointCloud rear = inSensorFrame(bodyPoints(100, false, 10), box);
  accumulator.accumulate(1, front, box, 50.0);
  const auto r = accumulator.accumulate(1, rear, box, 10.0);  // a bag replayed from its start
  EXPECT_EQ(r.points, rear);
  EXPECT_EQ(r.sweeps, 1u);
}

TEST(TrackAccumulator, TracksAreSeparateAndBounded) {
  lc::TrackAccumulationConfig config = enabled();
  config.max_tracks = 2;
  lc::TrackAccumulator accumulator(config);
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud front = inSensorFrame(bodyPoints(100, true, 11), box);
  const lc::PointCloud rear = inSensorFrame(bodyPoints(100, false, 12), box);
  accumulator.accumulate(1, front, box, 0.0);
  accumulator.accumulate(2, front, box, 0.0);
  EXPECT_EQ(accumulator.accumulate(3, rear, box, 0.1).points, rear);  // 1 is forgotten
  EXPECT_EQ(accumulator.trackCount(), 2u);
  EXPECT_EQ(accumulator.accumulate(1, rear, box, 0.2).points, rear);
  EXPECT_GT(accumulator.accumulate(3, front, box, 0.3).points.size(), front.size());
  accumulator.clear();
  EXPECT_EQ(accumulator.trackCount(), 0u);
}

TEST(TrackAccumulator, TracksNotSeenWithinTheWindowAreForgotten) {
  lc::TrackAccumulationConfig config = enabled();
  config.window_s = 1.0;
  lc::TrackAccumulator accumulator(config);
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud front = inSensorFrame(bodyPoints(50, true, 13), box);
  accumulator.accumulate(1, front, box, 0.0);
  accumulator.accumulate(2, front, box, 0.5);
  EXPECT_EQ(accumulator.trackCount(), 2u);
  accumulator.accumulate(3, front, box, 1.2);  // track 1 is 1.2 s old, track 2 0.7 s
  EXPECT_EQ(accumulator.trackCount(), 2u);
  accumulator.accumulate(3, front, box, 2.0);
  EXPECT_EQ(accumulator.trackCount(), 1u);
}

TEST(TrackAccumulator, FarPointsDoNotOverflowTheirVoxel) {
  lc::TrackAccumulator accumulator(enabled());
  const lc::OrientedBox box = carBox(8.0, 2.0, 0.3);
  const lc::PointCloud far{Eigen::Vector3d(1e300, -1e300, 0), Eigen::Vector3d(1, 1, 1)};
  accumulator.accumulate(1, far, box, 0.0);
  const auto r = accumulator.accumulate(1, {Eigen::Vector3d(2, 2, 2)}, box, 0.1);
  EXPECT_EQ(r.points.size(), 3u);
}

TEST(TrackAccumulationConfig, RejectsBadValuesNamingTheKey) {
  auto expectError = [](lc::TrackAccumulationConfig config, const std::string& key) {
    try {
      config.validate();
      FAIL() << "accepted a bad " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  lc::TrackAccumulationConfig c;
  EXPECT_NO_THROW(c.validate());
  c.voxel_size = 0;
  expectError(c, "voxel_size");
  c = {};
  c.voxel_size = std::nan("");
  expectError(c, "voxel_size");
  c = {};
  c.window_s = -1;
  expectError(c, "window_s");
  c = {};
  c.max_points = 0;
  expectError(c, "max_points");
  c = {};
  c.max_tracks = 0;
  expectError(c, "max_tracks");
  c = {};
  c.max_size_change = 0;
  expectError(c, "max_size_change");
  c = {};
  c.max_heading_change_deg = std::nan("");
  expectError(c, "max_heading_change_deg");
  c = {};
  c.max_speed_mps = -5;
  expectError(c, "max_speed_mps");
  c = {};
  c.max_box_jitter_m = -0.1;
  expectError(c, "max_box_jitter_m");
  c = {};
  c.max_box_jitter_deg = std::nan("");
  expectError(c, "max_box_jitter_deg");
  c = {};
  c.max_parked_speed_mps = -1;
  expectError(c, "max_parked_speed_mps");
  c = {};
  c.max_tracks = 0;
  EXPECT_THROW(lc::TrackAccumulator{c}, std::invalid_argument);
}

// A track id that now names another car (a tracker's identity switch, a reused id) starts the
// track afresh: another size, a heading turned end for end, a centre that jumped. A car that
// drives and turns as cars do keeps its memory.
TEST(TrackAccumulator, AnotherCarUnderTheSameIdStartsAfresh) {
  const lc::OrientedBox first = carBox(10.0, 4.0, 0.2);
  const lc::PointCloud front = inSensorFrame(bodyPoints(200, true, 1), first);
  auto secondSweep = [&](const lc::OrientedBox& box) {
    lc::TrackAccumulator accumulator(enabled());
    accumulator.accumulate(3, front, first, 10.0);
    return accumulator.accumulate(3, inSensorFrame(bodyPoints(150, false, 2), box), box, 10.1);
  };
  lc::OrientedBox driven = carBox(11.2, 4.1, 0.25);  // 12 m/s, 3 degrees: the same car
  driven.length = 4.6;
  EXPECT_EQ(secondSweep(driven).sweeps, 2u);
  EXPECT_FALSE(secondSweep(driven).restarted);
  lc::OrientedBox bus = first;
  bus.length = 11.0;
  lc::OrientedBox flipped = first;
  flipped.yaw += M_PI;
  lc::OrientedBox jumped = first;
  jumped.center.x() += 9.5;  // beyond 1 m + 70 m/s x 0.1 s
  for (const auto& other : {bus, flipped, jumped}) {
    const auto r = secondSweep(other);
    EXPECT_EQ(r.sweeps, 1u);
    EXPECT_TRUE(r.restarted);
    EXPECT_EQ(r.points.size(), 150u) << "the other car's points only";
  }
  lc::OrientedBox wrapped = first;  // a heading across +-pi is not a turn
  wrapped.yaw = first.yaw + 2 * M_PI - 0.01;
  EXPECT_EQ(secondSweep(wrapped).sweeps, 2u);
  lc::TrackAccumulator accumulator(enabled());  // after a 2 s gap the car may be 20 m on
  accumulator.accumulate(3, front, first, 10.0);
  const lc::OrientedBox later = carBox(30.0, 4.0, 0.2);
  EXPECT_EQ(accumulator.accumulate(3, inSensorFrame(bodyPoints(150, false, 2), later), later, 12.0)
                .sweeps,
            2u);
}

// The jitter gate: a car that drives and turns smoothly keeps accumulating; boxes that jump
// about from sweep to sweep (centre or heading) hold the memory back until they steady again,
// and with both bounds 0 the gate is off.
TEST(TrackAccumulator, JitteryBoxesHoldTheMemoryBackUntilTheySteady) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto drive = [&](lc::TrackAccumulator& accumulator, int from, int to, double centre_sigma,
                   double yaw_sigma_deg) {
    std::vector<lc::TrackAccumulator::Result> results;
    for (int k = from; k < to; ++k) {
      const double t = 0.1 * k;  // 8 m/s along x, turning at 5 degrees per second
      lc::OrientedBox box = carBox(5.0 + 8.0 * t, 2.0 + 0.3 * t * t, 0.087 * t);
      box.center.x() += centre_sigma * noise(rng);
      box.center.y() += centre_sigma * noise(rng);
      box.yaw += yaw_sigma_deg * M_PI / 180 * noise(rng);
      results.push_back(
          accumulator.accumulate(4, inSensorFrame(bodyPoints(60, k % 2 == 0, k), box), box, t));
    }
    return results;
  };
  auto gated = [](const std::vector<lc::TrackAccumulator::Result>& results, std::size_t from) {
    std::size_t n = 0;
    for (std::size_t k = from; k < results.size(); ++k)
      n += results[k].jitter_gated;
    return n;
  };
  lc::TrackAccumulator smooth(enabled());
  const auto steady = drive(smooth, 0, 30, 0.0, 0.0);
  EXPECT_EQ(gated(steady, 0), 0u);
  EXPECT_GT(steady.back().sweeps, 3u);
  lc::TrackAccumulator shaky(enabled());
  const auto moved = drive(shaky, 0, 20, 0.2, 0.0);
  EXPECT_EQ(gated(moved, 0), gated(moved, 5)) << "too few boxes to judge before the 6th";
  EXPECT_GE(gated(moved, 8), 11u);
  for (std::size_t k = 8; k < moved.size(); ++k) {
    if (moved[k].jitter_gated) {
      EXPECT_EQ(moved[k].sweeps, 1u);
      EXPECT_EQ(moved[k].points.size(), 60u) << "this sweep's points alone";
    }
  }
  const auto settled = drive(shaky, 20, 35, 0.0, 0.0);
  EXPECT_FALSE(settled.back().jitter_gated) << "12 steady boxes later";
  EXPECT_GT(settled.back().sweeps, 3u) << "what was remembered meanwhile is used again";
  lc::TrackAccumulator turning(enabled());
  EXPECT_GE(gated(drive(turning, 0, 20, 0.0, 5.0), 8), 11u) << "heading jitter";
  lc::TrackAccumulationConfig off = enabled();
  off.max_box_jitter_m = off.max_box_jitter_deg = 0;
  lc::TrackAccumulator ungated(off);
  EXPECT_EQ(gated(drive(ungated, 0, 20, 0.2, 5.0), 0), 0u);
}

// A parked car seen by a moving sensor, its boxes exact until it is found parked (its third
// sweep, when the earlier points move into the fixed frame) and then off by 0.14 m: in the fixed
// frame its earlier points come back where they were measured, whatever the box did; registered
// by the boxes they would be carried along.
TEST(TrackAccumulator, ParkedTracksAreRememberedInTheFixedFrame) {
  const lc::OrientedBox car_world = carBox(30.0, 5.0, 0.2);
  const Eigen::Vector3d offsets[] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0.1, 0.1, 0}};
  lc::TrackAccumulator fixed(enabled()), by_boxes(enabled());
  std::vector<Eigen::Vector3d> measured_world;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d sensor(0.8 * k, 0, 1.73);  // 8 m/s along x, 10 Hz
    Eigen::Isometry3d to_fixed = Eigen::Isometry3d::Identity();
    to_fixed.translation() = sensor;
    lc::OrientedBox car = car_world;  // in the sensor frame
    car.center -= sensor;
    lc::OrientedBox given = car;
    given.center += offsets[k];
    const lc::PointCloud sweep = inSensorFrame(bodyPoints(40, k % 2 == 0, 10 + k), car);
    const auto f = fixed.accumulate(3, sweep, given, 0.1 * k, &to_fixed);
    const auto b = by_boxes.accumulate(3, sweep, given, 0.1 * k);
    EXPECT_EQ(f.parked, k >= 2) << "sweep " << k;  // 3 boxes make a speed
    EXPECT_FALSE(b.parked);
    if (k == 3) {
      ASSERT_GT(f.points.size(), sweep.size());
      double worst_fixed = 0, mean_boxes = 0;
      for (std::size_t i = sweep.size(); i < f.points.size(); ++i) {
        double nearest = 1e9;
        for (const auto& w : measured_world)
          nearest = std::min(nearest, (f.points[i] + sensor - w).norm());
        worst_fixed = std::max(worst_fixed, nearest);
      }
      for (std::size_t i = sweep.size(); i < b.points.size(); ++i) {
        double nearest = 1e9;
        for (const auto& w : measured_world)
          nearest = std::min(nearest, (b.points[i] + sensor - w).norm());
        mean_boxes += nearest / static_cast<double>(b.points.size() - sweep.size());
      }
      EXPECT_LT(worst_fixed, 1e-9);  // exactly where they were measured
      EXPECT_GT(mean_boxes, 0.04);   // moved by the boxes' changes
    }
    for (const auto& p : sweep)
      measured_world.push_back(p + sensor);
  }
}

// A car driving in the fixed frame is registered by its boxes; a sweep without the fixed frame
// (a transform missing) starts a parked track's memory afresh rather than mixing frames.
TEST(TrackAccumulator, MovingTracksAndMissingTransformsUseTheBoxes) {
  lc::TrackAccumulator accumulator(enabled());
  for (int k = 0; k < 5; ++k) {
    Eigen::Isometry3d to_fixed = Eigen::Isometry3d::Identity();
    const lc::OrientedBox box = carBox(10.0 + 1.0 * k, 2.0, 0.0);  // 10 m/s in the fixed frame
    const auto r = accumulator.accumulate(8, inSensorFrame(bodyPoints(30, true, 20 + k), box), box,
                                          0.1 * k, &to_fixed);
    EXPECT_FALSE(r.parked);
  }
  lc::TrackAccumulator parked(enabled());
  const lc::OrientedBox box = carBox(10.0, 2.0, 0.0);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  lc::TrackAccumulator::Result r;
  for (int k = 0; k < 4; ++k)
    r = parked.accumulate(9, inSensorFrame(bodyPoints(30, k % 2 == 0, 30 + k), box), box, 0.1 * k,
                          &identity);
  EXPECT_TRUE(r.parked);
  EXPECT_GT(r.points.size(), 30u);
  const lc::PointCloud sweep = inSensorFrame(bodyPoints(30, true, 40), box);
  r = parked.accumulate(9, sweep, box, 0.4);  // no transform this sweep
  EXPECT_FALSE(r.parked);
  EXPECT_EQ(r.points.size(), sweep.size());
  r = parked.accumulate(9, inSensorFrame(bodyPoints(30, false, 41), box), box, 0.5);
  EXPECT_GT(r.points.size(), 30u);  // remembered by its boxes from here on
}
