#include "lidar_completion/sim/segmenter_evaluation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lidar_completion {
namespace {

double xyDistance(const Eigen::Vector3d& p) {
  return std::hypot(p.x(), p.y());
}

/// The band holding distance d, or -1 beyond the last edge.
int bandOf(const SegmenterEvaluationConfig& config, double d) {
  for (std::size_t b = 0; b + 1 < config.band_edges.size(); ++b) {
    if (d >= config.band_edges[b] && d < config.band_edges[b + 1])
      return static_cast<int>(b);
  }
  return -1;
}

/// How many indices two increasing index lists share.
std::size_t sharedIndices(const std::vector<std::int64_t>& a, const std::vector<std::int64_t>& b) {
  std::size_t n = 0;
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end();) {
    if (*i < *j) {
      ++i;
    } else if (*j < *i) {
      ++j;
    } else {
      ++n, ++i, ++j;
    }
  }
  return n;
}

/// The clutter kind whose box (grown by 0.5 m) holds the point (sensor frame), else "other".
std::string clutterAt(const DriveSimulator& drive, const Eigen::Vector3d& sensor,
                      const Eigen::Vector3d& p) {
  for (const auto& c : drive.clutter()) {
    OrientedBox box = c.box_world;
    box.center -= sensor;
    box.center.z() = p.z();
    if (box.contains(p, 0.5))
      return c.kind;
  }
  return "other";
}

}  // namespace

BoxError boxError(const OrientedBox& fitted, const OrientedBox& truth) {
  BoxError e;
  const Eigen::Vector2d axis(std::cos(truth.yaw), std::sin(truth.yaw));
  const Eigen::Vector2d normal(-axis.y(), axis.x());
  const Eigen::Vector2d offset = (fitted.center - truth.center).head<2>();
  e.along = offset.dot(axis);
  // Positive away from the sensor (at the origin): the side a one-sided view cannot see.
  const double away = truth.center.head<2>().dot(normal) >= 0 ? 1.0 : -1.0;
  e.across = away * offset.dot(normal);
  e.yaw_deg = std::fabs(std::remainder(fitted.yaw - truth.yaw, M_PI)) * 180 / M_PI;
  e.reversed = std::fabs(std::remainder(fitted.yaw - truth.yaw, 2 * M_PI)) > M_PI / 2;
  e.length = fitted.length - truth.length;
  e.width = fitted.width - truth.width;
  return e;
}

void SegmenterEvaluationConfig::validate() const {
  if (band_edges.size() < 2 || !std::is_sorted(band_edges.begin(), band_edges.end()) ||
      band_edges.front() < 0) {
    throw std::invalid_argument("segmenter evaluation: band_edges must be >= 2 increasing values");
  }
  if (!(match_margin >= 0))
    throw std::invalid_argument("segmenter evaluation: match_margin must be >= 0");
}

double SegmenterBand::precision() const {
  return vehicle_segments ? static_cast<double>(true_vehicles) / vehicle_segments : 1.0;
}

double SegmenterBand::recall() const {
  return cars_visible ? static_cast<double>(cars_found) / cars_visible : 1.0;
}

void SegmenterBand::add(const SegmenterBand& o) {
  cars_visible += o.cars_visible;
  cars_found += o.cars_found;
  vehicle_segments += o.vehicle_segments;
  true_vehicles += o.true_vehicles;
  other_segments += o.other_segments;
}

void scoreSegmentation(const DriveSimulator& drive, const DriveFrame& frame,
                       const ClusterSegmentation& segmentation,
                       const SegmenterEvaluationConfig& config, SegmenterEvaluation& out) {
  const auto& cars = frame.objects;
  const Eigen::Vector3d sensor = frame.ego_position + drive.config().velo_in_imu;
  std::vector<OrientedBox> boxes;
  for (const auto& car : cars)
    boxes.push_back(car.box);
  // The sweep's points in each car's box, and in it grown by the match margin (sorted indices).
  const std::vector<Segment> in_box = segmentByBoxes(frame.sweep.points, boxes);
  const std::vector<Segment> near_box =
      segmentByBoxes(frame.sweep.points, boxes, BoxCrop{config.match_margin, 0.0});
  std::vector<bool> found(cars.size(), false), claimed(cars.size(), false);
  for (std::size_t k = 0; k < segmentation.segments.size(); ++k) {
    const Segment& s = segmentation.segments[k];
    std::vector<std::size_t> inside(cars.size(), 0);
    for (std::size_t c = 0; c < cars.size(); ++c)
      inside[c] = sharedIndices(s.indices, near_box[c].indices);
    const auto best = std::max_element(inside.begin(), inside.end());
    const bool on_car = best != inside.end() && 2 * *best >= s.indices.size();
    const auto car = static_cast<std::size_t>(best - inside.begin());
    const std::string truth = !on_car        ? clutterAt(drive, sensor, s.box.center)
                              : claimed[car] ? "car_part"
                                             : "car";
    claimed[car] = claimed[car] || on_car;
    SegmentRecord record{frame.index, truth, s.evidence, s.vehicle_score, s.vehicle};
    record.segment = static_cast<int>(k);
    record.car = on_car ? static_cast<int>(car) : -1;
    out.segments.push_back(record);
    // By the smallest box's centre: a vehicle's whole box is grown away from the sensor.
    const int band = bandOf(config, s.evidence.distance);
    if (band < 0)
      continue;
    SegmenterBand& b = out.bands[static_cast<std::size_t>(band)];
    if (!s.vehicle) {
      ++b.other_segments;
      continue;
    }
    ++b.vehicle_segments;
    if (on_car && !found[car]) {
      found[car] = true;
      ++b.true_vehicles;
    }
  }
  for (std::size_t c = 0; c < cars.size(); ++c) {
    const int band = bandOf(config, xyDistance(cars[c].box.center));
    if (band < 0)
      continue;
    if (in_box[c].indices.size() < config.min_visible_points)
      continue;
    SegmenterBand& b = out.bands[static_cast<std::size_t>(band)];
    ++b.cars_visible;
    b.cars_found += found[c];
    if (!found[c]) {  // what the car showed, for the records
      PointCloud points;
      for (auto i : in_box[c].indices)
        points.push_back(frame.sweep.points[static_cast<std::size_t>(i)]);
      const ClusterEvidence e =
          describeCluster(points, fitOrientedBox(points), segmentation.ground_plane);
      SegmentRecord missed{frame.index, "missed_car", e, vehicleScore(e), false};
      missed.car = static_cast<int>(c);
      out.segments.push_back(missed);
    }
  }
}

SegmenterEvaluation evaluateClusterSegmenter(const DriveSimulator& drive, std::size_t first,
                                             std::size_t count,
                                             const ClusterSegmenterConfig& segmenter,
                                             const SegmenterEvaluationConfig& config,
                                             const SegmentedFrameVisitor& visit) {
  config.validate();
  segmenter.validate();
  if (first + count > drive.frameCount())
    throw std::invalid_argument("segmenter evaluation: frames beyond the drive");
  SegmenterEvaluation out;
  for (std::size_t b = 0; b + 1 < config.band_edges.size(); ++b)
    out.bands.push_back({config.band_edges[b], config.band_edges[b + 1]});
  for (std::size_t k = first; k < first + count; ++k) {
    const DriveFrame frame = drive.frame(k);
    const ClusterSegmentation segmentation = segmentByClusters(frame.sweep.points, segmenter);
    const std::size_t before = out.segments.size();
    scoreSegmentation(drive, frame, segmentation, config, out);
    ++out.frames;
    if (visit) {
      const std::vector<SegmentRecord> added(
          out.segments.begin() + static_cast<std::ptrdiff_t>(before), out.segments.end());
      visit(frame, segmentation, added);
    }
  }
  out.total = {config.band_edges.front(), config.band_edges.back()};
  for (const auto& b : out.bands)
    out.total.add(b);
  return out;
}

}  // namespace lidar_completion
