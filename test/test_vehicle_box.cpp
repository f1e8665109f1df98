// Tests of the whole-vehicle box (core/vehicle_box.h): the L-shape heading, which axis is the
// length, and extents grown into the side the sensor cannot see.
#include <gtest/gtest.h>

#include <cmath>

#include "lidar_completion/core/vehicle_box.h"
#include "test_util.h"

namespace lidar_completion {
namespace {

/// Points every 5 cm along the segment a-b (xy), at heights 0.2-1.4 m.
void addWall(PointCloud& cloud, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.05));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * i / steps;
    for (int k = 0; k <= 4; ++k)
      cloud.emplace_back(p.x(), p.y(), 0.2 + 0.3 * k);
  }
}

/// addWall at 1 cm steps, as densely as a LiDAR samples a near object in azimuth.
void addScannedWall(PointCloud& cloud, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.01));
  for (int i = 0; i < steps; ++i)
    addWall(cloud, a + (b - a) * i / steps, a + (b - a) * (i + 1) / steps);
}

/// Corner k of a length x width rectangle at `centre` turned by `yaw`: 0 = (+l/2, +w/2), then
/// anticlockwise.
Eigen::Vector2d corner(const Eigen::Vector2d& centre, double yaw, double length, double width,
                       int k) {
  const double sx[] = {1, -1, -1, 1}, sy[] = {1, 1, -1, -1};
  const Eigen::Vector2d local(sx[k] * length / 2, sy[k] * width / 2);
  return centre + Eigen::Vector2d(std::cos(yaw) * local.x() - std::sin(yaw) * local.y(),
                                  std::sin(yaw) * local.x() + std::cos(yaw) * local.y());
}

double headingDifferenceDeg(double a, double b) {
  return std::fabs(std::remainder(a - b, M_PI)) * 180 / M_PI;
}

TEST(VehicleBox, AnLShapeGivesItsHeadingAndItsWholeExtent) {
  // A 4.5 x 1.8 m car 12 m away, turned 30 degrees: its two sides facing the sensor are seen.
  const Eigen::Vector2d centre(12, 3);
  const double yaw = 30 * M_PI / 180;
  PointCloud cloud;
  // The corner nearest the sensor, and the long and the short side meeting there.
  int nearest = 0;
  for (int k = 1; k < 4; ++k) {
    if (corner(centre, yaw, 4.5, 1.8, k).norm() < corner(centre, yaw, 4.5, 1.8, nearest).norm())
      nearest = k;
  }
  addWall(cloud, corner(centre, yaw, 4.5, 1.8, nearest),
          corner(centre, yaw, 4.5, 1.8, (nearest + 1) % 4));
  addWall(cloud, corner(centre, yaw, 4.5, 1.8, nearest),
          corner(centre, yaw, 4.5, 1.8, (nearest + 3) % 4));
  EXPECT_LT(headingDifferenceDeg(lShapeYaw(cloud, 0.01), yaw), 0.5);
  EXPECT_LT(headingDifferenceDeg(lShapeYaw(cloud, 0.1), yaw), 0.5);
  const VehicleBoxConfig config;
  const OrientedBox box = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config);
  EXPECT_LT(headingDifferenceDeg(box.yaw, yaw), 0.5);
  // Seen whole: not grown to the prior, only by the margins for the extremes a scan misses (the
  // width's on the far side).
  EXPECT_NEAR(box.length, 4.5 + config.seen_length_margin, 0.05);
  EXPECT_NEAR(box.width, 1.8 + config.seen_width_margin, 0.05);
  EXPECT_NEAR((box.center.head<2>() - centre).norm(), config.seen_width_margin / 2, 0.05);
  VehicleBoxConfig as_seen;
  as_seen.seen_length_margin = as_seen.seen_width_margin = 0;
  const OrientedBox exact = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), as_seen);
  EXPECT_NEAR(exact.length, 4.5, 0.05);
  EXPECT_NEAR(exact.width, 1.8, 0.05);
  EXPECT_NEAR((exact.center.head<2>() - centre).norm(), 0, 0.05);
  EXPECT_NEAR(box.center.z(), 0.8, 1e-9);
  EXPECT_NEAR(box.height, 1.2, 1e-9);
}

TEST(VehicleBox, AFlankSeenAloneIsGrownAwayFromTheSensor) {
  // A car parked along x, 6 m to the left: only its right flank (y = 5.1) is seen.
  PointCloud cloud;
  addWall(cloud, {8, 5.1}, {12.5, 5.1});
  const VehicleBoxConfig config;
  const OrientedBox box = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config);
  EXPECT_LT(headingDifferenceDeg(box.yaw, 0), 0.5);
  EXPECT_NEAR(box.length, 4.5 + config.seen_length_margin, 0.05);  // both ends
  EXPECT_NEAR(box.width, config.prior_width, 1e-9);
  EXPECT_NEAR(box.center.y(), 5.1 + config.prior_width / 2, 1e-6);  // the far side is behind it
  EXPECT_NEAR(box.center.x(), 10.25, 0.05);
  // The same flank to the right of the sensor grows the other way.
  PointCloud mirrored;
  for (const auto& p : cloud)
    mirrored.emplace_back(p.x(), -p.y(), p.z());
  EXPECT_NEAR(fitVehicleBox(mirrored, Eigen::Vector2d::Zero(), config).center.y(),
              -5.1 - config.prior_width / 2, 1e-6);
  // Without growing (priors as small as what is seen) the box hugs the points.
  VehicleBoxConfig tight;
  tight.min_seen_width = tight.prior_width = 1e-3;
  EXPECT_NEAR(fitVehicleBox(cloud, Eigen::Vector2d::Zero(), tight).center.y(), 5.1, 0.01);
}

TEST(VehicleBox, ARearSeenEndOnGetsItsLengthAlongTheLineOfSight) {
  // The rear of a car 20 m straight ahead (it drives along x): a 1.8 m face across the sight.
  PointCloud cloud;
  addWall(cloud, {20, -0.9}, {20, 0.9});
  addWall(cloud, {20, -0.9}, {20.3, -0.9});  // a little of the bumper's curve
  const VehicleBoxConfig config;
  const OrientedBox box = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config);
  EXPECT_LT(headingDifferenceDeg(box.yaw, 0), 0.5);  // length along x, not across
  EXPECT_NEAR(box.length, config.prior_length, 1e-9);
  EXPECT_NEAR(box.center.x(), 20 + config.prior_length / 2, 1e-6);  // the car is beyond its rear
  // Most of a car's width is seen: kept, with its margin on both sides (the sensor faces it).
  EXPECT_NEAR(box.width, 1.8 + config.seen_width_margin, 0.01);
  EXPECT_NEAR(box.center.y(), 0, 0.01);
}

TEST(VehicleBox, AShortStretchOfFlankIsGrownAboutItsMiddle) {
  // 2 m of a flank 15 m ahead and 5 m to the left, the car's ends hidden by its neighbours: the
  // visible part may be any part of the car, so the length grows both ways.
  PointCloud cloud;
  addWall(cloud, {14, 5}, {16, 5});
  const VehicleBoxConfig config;
  const OrientedBox box = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config);
  EXPECT_LT(headingDifferenceDeg(box.yaw, 0), 0.5);
  EXPECT_NEAR(box.length, config.prior_length, 1e-9);
  EXPECT_NEAR(box.center.x(), 15, 0.01);
  EXPECT_NEAR(box.center.y(), 5 + config.prior_width / 2, 1e-6);
}

TEST(VehicleBox, AParkedCarsBoxIsRefittedToEverySideItsTrackSaw) {
  // A car parked along x, 6 m to the left, 3.8 x 1.8 m. This sweep sees its near end (the
  // tracker's box grows it to the prior length); earlier sweeps saw its flank.
  PointCloud seen;
  addWall(seen, {10, 5.1}, {13.8, 5.1});  // the flank, from the memory
  addWall(seen, {10, 5.1}, {10, 6.9});    // the end, this sweep
  OrientedBox tracked;
  tracked.center = Eigen::Vector3d(12.2, 6.0, 0.75);
  tracked.yaw = M_PI + 0.05;  // the tracker's sense: the car's front towards -x
  tracked.length = 4.4;
  tracked.width = 1.95;
  tracked.height = 1.5;
  const BoxRefitConfig refit;
  const VehicleBoxConfig config;
  const std::optional<OrientedBox> box = refitVehicleBox(seen, tracked, refit, config);
  ASSERT_TRUE(box.has_value());
  EXPECT_NEAR(std::remainder(box->yaw - M_PI, 2 * M_PI), 0, 0.01);  // the tracker's sense kept
  EXPECT_NEAR(box->length, 3.8 + config.seen_length_margin, 0.05);
  EXPECT_NEAR(box->width, 1.8 + config.seen_width_margin, 0.05);
  EXPECT_NEAR(box->center.x(), 11.9, 0.05);
  EXPECT_NEAR(box->center.z(), 0.75, 1e-12);  // the tracker's grounded height and centre
  EXPECT_NEAR(box->height, 1.5, 1e-12);
  // A fit too far from the tracker's box is not used: turned beyond the bound, or moved.
  OrientedBox turned = tracked;
  turned.yaw += 25 * M_PI / 180;
  EXPECT_FALSE(refitVehicleBox(seen, turned, refit, config).has_value());
  BoxRefitConfig wide;
  wide.max_heading_change_deg = 30;
  EXPECT_TRUE(refitVehicleBox(seen, turned, wide, config).has_value());
  OrientedBox moved = tracked;
  moved.center.x() = 10.0;
  EXPECT_FALSE(refitVehicleBox(seen, moved, refit, config).has_value());
  // Bad bounds and input are refused by name.
  BoxRefitConfig bad;
  bad.max_heading_change_deg = 95;
  EXPECT_NE(test::validationError(bad).find("max_heading_change_deg must be in (0, 90]"),
            std::string::npos);
  bad = {};
  bad.max_center_shift_m = std::nan("");
  EXPECT_NE(test::validationError(bad).find("max_center_shift_m"), std::string::npos);
  EXPECT_THROW(refitVehicleBox({}, tracked, refit), std::invalid_argument);
}

// heading_band: the heading from the body's lower band only. Returns above the body that line
// up along other directions (here a dense corner of the cabin, turned by 45 degrees) pull the
// fit over every point; the band leaves them out. Fewer than 10 points in the band: all.
TEST(VehicleBox, TheHeadingBandFitsTheLowerBodyOnly) {
  const Eigen::Vector2d centre(15, -2);
  const double yaw = 20 * M_PI / 180;
  PointCloud body;
  addWall(body, corner(centre, yaw, 4.5, 1.8, 2), corner(centre, yaw, 4.5, 1.8, 3));
  addWall(body, corner(centre, yaw, 4.5, 1.8, 2), corner(centre, yaw, 4.5, 1.8, 1));
  PointCloud cloud;
  for (const auto& p : body) {
    if (p.z() < 0.9)
      cloud.push_back(p);
  }
  const double turned = yaw + M_PI / 4;
  for (const Eigen::Vector2d& dir : {Eigen::Vector2d(std::cos(turned), std::sin(turned)),
                                     Eigen::Vector2d(-std::sin(turned), std::cos(turned))}) {
    for (int i = 0; i <= 120; ++i) {
      for (double z : {1.30, 1.35, 1.40, 1.45, 1.50})
        cloud.emplace_back(centre.x() + 0.01 * i * dir.x(), centre.y() + 0.01 * i * dir.y(), z);
    }
  }
  VehicleBoxConfig all, band;
  all.heading_band = 1;
  const double from_all = headingDifferenceDeg(fitVehicleBox(cloud, {0, 0}, all).yaw, yaw);
  const double from_band = headingDifferenceDeg(fitVehicleBox(cloud, {0, 0}, band).yaw, yaw);
  EXPECT_LT(from_band, 1.0);
  EXPECT_GT(from_all, from_band);
  // Too few points in the band: the fit uses every point (and stays usable).
  PointCloud sparse{{10, 0, 0}, {10.5, 0.1, 1.2}, {11, 0.2, 1.5}};
  EXPECT_TRUE(fitVehicleBox(sparse, {0, 0}, band).usable());
}

/// A sweep of the street around a car's cluster: the road (z = 0) out to 40 m, and a building
/// front along y = 15.
PointCloud streetSweep() {
  PointCloud sweep;
  for (double x = -40; x <= 40; x += 0.1)
    for (double y = -10; y <= 14.9; y += 0.5)
      sweep.emplace_back(x, y, 0);
  addWall(sweep, {-40, 15}, {40, 15});
  return sweep;
}

TEST(VehicleBox, FreeSpaceSaysWhereTheSensorSawThrough) {
  PointCloud sweep = streetSweep();
  addScannedWall(sweep, {8, 5}, {10, 5});  // something standing 5 m to the left
  const FreeSpace free_space(sweep, Eigen::Vector4d(0, 0, 1, 0));
  EXPECT_TRUE(free_space.seenPast({6, 5}, 0.25));    // in front of the building, nothing before
  EXPECT_FALSE(free_space.seenPast({11, 6}, 0.25));  // behind the standing thing
  EXPECT_FALSE(free_space.seenPast({9, 5}, 0.25));   // at it
  EXPECT_FALSE(free_space.seenPast({9, 16}, 0.25));  // behind the building: nothing returned beyond
  EXPECT_FALSE(free_space.seenPast({-9, 40}, 0.25));  // no return at all in that direction
}

TEST(VehicleBox, AShortCarSeenWholeKeepsItsLengthWithTheSweepsFreeSpace) {
  // A Smart (2.5 m) parked along x 6 m to the left, its right flank seen whole.
  PointCloud cloud;
  addWall(cloud, {8, 5.1}, {10.5, 5.1});
  const Eigen::Vector4d ground(0, 0, 1, 0);
  PointCloud sweep = streetSweep();
  sweep.insert(sweep.end(), cloud.begin(), cloud.end());
  const FreeSpace free_space(sweep, ground);
  VehicleBoxConfig config;
  // Without the option, or without a sweep: a length under min_seen_length is a partial view.
  EXPECT_NEAR(fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config, &free_space).length,
              config.prior_length, 1e-9);
  config.occlusion_aware_length = true;
  EXPECT_NEAR(fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config).length, config.prior_length,
              1e-9);
  // Both ends show the road and the building through where a longer car would be: as seen.
  OrientedBox box = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config, &free_space);
  EXPECT_NEAR(box.length, 2.5 + config.seen_length_margin, 0.05);
  EXPECT_NEAR(box.center.x(), 9.25, 0.05);
  // Something standing nearer the sensor in the line of sight past the rear end: the car may
  // continue behind it, so it is grown from its front end, which the sensor saw past.
  PointCloud occluded = sweep;
  addScannedWall(occluded, {4.0, 3}, {4.9, 3});
  const FreeSpace behind_a_pole(occluded, ground);
  box = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config, &behind_a_pole);
  EXPECT_FALSE(behind_a_pole.seenPast({7.5, 5.1}, 0.25));
  EXPECT_TRUE(behind_a_pole.seenPast({11, 5.1}, 0.25));
  EXPECT_NEAR(box.length, config.prior_length, 1e-9);
  EXPECT_NEAR(box.center.x() + box.length / 2, 10.5 + config.seen_length_margin / 2, 0.05);
  // The car goes on past the cluster's front (points the segmenter did not give it): not whole.
  PointCloud longer = sweep;
  addScannedWall(longer, {10.5, 5.1}, {12.5, 5.1});
  const FreeSpace goes_on(longer, ground);
  box = fitVehicleBox(cloud, Eigen::Vector2d::Zero(), config, &goes_on);
  EXPECT_NEAR(box.length, config.prior_length, 1e-9);
  EXPECT_NEAR(box.center.x() - box.length / 2, 8 - config.seen_length_margin / 2, 0.05);
}

TEST(VehicleBox, BadConfigAndInputAreRefusedByName) {
  auto message = [](const VehicleBoxConfig& c) { return test::validationError(c); };
  VehicleBoxConfig c;
  EXPECT_EQ(message(c), "");
  c.prior_length = std::nan("");
  EXPECT_NE(message(c).find("prior_length"), std::string::npos);
  c = {};
  c.min_seen_width = 0;
  EXPECT_NE(message(c).find("min_seen_width"), std::string::npos);
  c = {};
  c.min_seen_length = c.prior_length + 1;
  EXPECT_NE(message(c).find("min_seen_length must be <= prior_length"), std::string::npos);
  c = {};
  c.seen_length_margin = -0.1;
  EXPECT_NE(message(c).find("seen_length_margin"), std::string::npos);
  c = {};
  c.seen_width_margin = 2;
  EXPECT_NE(message(c).find("seen_width_margin"), std::string::npos);
  c = {};
  c.occlusion_aware_length = true;
  c.min_whole_length = c.min_seen_length + 0.1;
  EXPECT_NE(message(c).find("min_whole_length must be <= min_seen_length"), std::string::npos);
  c.occlusion_aware_length = false;  // not used then
  EXPECT_EQ(message(c), "");
  c = {};
  c.end_probe_distance = 3;
  EXPECT_NE(message(c).find("end_probe_distance"), std::string::npos);
  c = {};
  c.free_space_margin = 0;
  EXPECT_NE(message(c).find("free_space_margin"), std::string::npos);
  c = {};
  c.min_end_face_width = -1;
  EXPECT_NE(message(c).find("min_end_face_width"), std::string::npos);
  for (double band : {0.0, 1.5, std::nan("")}) {
    c = {};
    c.heading_band = band;
    EXPECT_NE(message(c).find("heading_band must be in (0, 1]"), std::string::npos) << band;
  }
  for (double d0 : {0.0, 1.0, -0.01}) {
    c = {};
    c.heading_min_distance = d0;
    EXPECT_NE(message(c).find("heading_min_distance must be in (0, 1)"), std::string::npos) << d0;
  }
  EXPECT_THROW(fitVehicleBox({}, Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(fitVehicleBox({{std::nan(""), 0, 0}}, Eigen::Vector2d::Zero()),
               std::invalid_argument);
  // One point still gets a usable box.
  EXPECT_TRUE(fitVehicleBox({{10, 0, 0}}, Eigen::Vector2d::Zero()).usable());
}

}  // namespace
}  // namespace lidar_completion
