#include "lidar_completion/core/canonical_frame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lidar_completion {

BoxCorners OrientedBox::corners() const {
  const double hl = length / 2, hw = width / 2, hh = height / 2;
  const double xs[4] = {-hl, -hl, hl, hl}, ys[4] = {hw, -hw, -hw, hw};
  const double c = std::cos(yaw), s = std::sin(yaw);
  BoxCorners out;
  for (int i = 0; i < 8; ++i) {
    const double x = xs[i % 4], y = ys[i % 4], z = i < 4 ? -hh : hh;
    out[static_cast<std::size_t>(i)] = center + Eigen::Vector3d(c * x - s * y, s * x + c * y, z);
  }
  return out;
}

Eigen::Vector3d OrientedBox::toBox(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - center;
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

Eigen::Vector3d OrientedBox::fromBox(const Eigen::Vector3d& q) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return center + Eigen::Vector3d(c * q.x() - s * q.y(), s * q.x() + c * q.y(), q.z());
}

OrientedBox OrientedBox::transformed(const Eigen::Isometry3d& transform) const {
  OrientedBox out = *this;
  out.center = transform * center;
  const Eigen::Matrix3d r = transform.rotation();
  out.yaw = yaw + std::atan2(r(1, 0), r(0, 0));
  return out;
}

bool OrientedBox::usable() const {
  return length > 0 && width > 0 && height > 0 && center.allFinite() && std::isfinite(yaw);
}

bool OrientedBox::contains(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d q = toBox(p);
  return std::abs(q.x()) <= length / 2 + margin && std::abs(q.y()) <= width / 2 + margin &&
         std::abs(q.z()) <= height / 2 + margin;
}

OrientedBox OrientedBox::fromCorners(const BoxCorners& b) {
  for (const auto& p : b) {
    if (!p.allFinite())
      throw InvalidInput("box corners: non-finite coordinate");
  }
  OrientedBox box;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : b)
    sum += p;
  box.center = sum / 8.0;
  box.length = (b[3] - b[0]).norm();
  box.width = (b[1] - b[0]).norm();
  box.height = (b[4] - b[0]).norm();
  if (!(box.length > 0) || !(box.width > 0) || !(box.height > 0)) {
    throw InvalidInput("box corners: degenerate box (zero length, width or height)");
  }
  box.yaw = std::atan2(b[3].y() - b[0].y(), b[3].x() - b[0].x());
  return box;
}

bool BoxProportions::usable() const {
  return std::isfinite(width) && std::isfinite(height) && width > 0 && height > 0;
}

BoxProportions BoxProportions::of(const OrientedBox& box) {
  return {box.width / box.length, box.height / box.length};
}

BoxProportions BoxProportions::ofCorners(const BoxCorners& corners) {
  return of(OrientedBox::fromCorners(corners));
}

BoxProportions BoxProportions::ofCanonicalPoints(const PointCloud& canonical) {
  const AxisAlignedBox extent = boundingBox(canonical);  // InvalidInput when empty
  const double z_max = std::max(std::abs(extent.min.z()), std::abs(extent.max.z()));
  constexpr double kSmallest = 1e-3;
  return {std::max(kSmallest, 2 * z_max), std::max(kSmallest, extent.extent().y())};
}

namespace {

struct Rectangle {
  double area, yaw, x_min, x_max, y_min, y_max;
};

Rectangle rectangleAt(const PointCloud& cloud, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Rectangle r{0, yaw, 1e300, -1e300, 1e300, -1e300};
  for (const auto& p : cloud) {
    const double x = c * p.x() + s * p.y(), y = -s * p.x() + c * p.y();
    r.x_min = std::min(r.x_min, x);
    r.x_max = std::max(r.x_max, x);
    r.y_min = std::min(r.y_min, y);
    r.y_max = std::max(r.y_max, y);
  }
  r.area = (r.x_max - r.x_min) * (r.y_max - r.y_min);
  return r;
}

}  // namespace

OrientedBox fitOrientedBox(const PointCloud& cloud) {
  requireFiniteNonEmpty(view(cloud), "box fit input");
  const double degree = M_PI / 180;
  Rectangle best = rectangleAt(cloud, 0);
  for (int i = 1; i < 90; ++i) {
    const Rectangle r = rectangleAt(cloud, i * degree);
    if (r.area < best.area)
      best = r;
  }
  const double coarse = best.yaw;
  for (double d = -1.0; d <= 1.0; d += 0.05) {
    const Rectangle r = rectangleAt(cloud, coarse + d * degree);
    if (r.area < best.area)
      best = r;
  }
  double z_min = cloud.front().z(), z_max = z_min;
  for (const auto& p : cloud) {
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
  }
  OrientedBox box;
  double length = best.x_max - best.x_min, width = best.y_max - best.y_min, yaw = best.yaw;
  const double cx = (best.x_min + best.x_max) / 2, cy = (best.y_min + best.y_max) / 2;
  const double c = std::cos(yaw), s = std::sin(yaw);
  box.center = Eigen::Vector3d(c * cx - s * cy, s * cx + c * cy, (z_min + z_max) / 2);
  if (width > length) {  // keep x along the longer side
    std::swap(length, width);
    yaw += M_PI / 2;
  }
  box.yaw = std::remainder(yaw, 2 * M_PI);
  // A cluster of one point, or of collinear points, still gets a box a network can use.
  box.length = std::max(length, 1e-3);
  box.width = std::max(width, 1e-3);
  box.height = std::max(z_max - z_min, 1e-3);
  return box;
}

void BoxCrop::validate() const {
  auto nonNegative = [](double v, const char* key) {
    if (!(std::isfinite(v) && v >= 0)) {
      throw std::invalid_argument(std::string(key) + " must be finite and >= 0, got " +
                                  std::to_string(v));
    }
  };
  nonNegative(margin, "margin");
  nonNegative(ground_clearance, "ground_clearance");
}

bool BoxCrop::keeps(const OrientedBox& box, const Eigen::Vector3d& p) const {
  if (!box.contains(p, margin))
    return false;
  // Boxes are upright: the bottom face is at centre.z - height / 2 in the box's frame too.
  return ground_clearance <= 0 || p.z() >= box.center.z() - box.height / 2 + ground_clearance;
}

PointCloud cropToBox(const PointCloud& cloud, const OrientedBox& box, const BoxCrop& crop) {
  PointCloud inside;
  for (const auto& p : cloud) {
    if (crop.keeps(box, p))
      inside.push_back(p);
  }
  return inside;
}

CanonicalFrame CanonicalFrame::fromCorners(const BoxCorners& b) {
  Eigen::Vector3d lo = b[0], hi = b[0];
  for (const auto& p : b) {
    if (!p.allFinite())
      throw InvalidInput("box corners: non-finite coordinate");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  CanonicalFrame f;
  f.center_ = (lo + hi) / 2;
  f.yaw_ = std::atan2(b[3].y() - b[0].y(), b[3].x() - b[0].x());
  f.cos_ = std::cos(f.yaw_);
  f.sin_ = std::sin(f.yaw_);
  // s = ((B - c) R)[3].x - ((B - c) R)[0].x: the length measured along the rotated x axis.
  auto along = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - f.center_;
    return f.cos_ * d.x() + f.sin_ * d.y();
  };
  f.scale_ = along(b[3]) - along(b[0]);
  if (!(f.scale_ > 0))
    throw InvalidInput("box corners: zero length, no canonical frame");
  return f;
}

Eigen::Vector3d CanonicalFrame::toCanonical(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - center_;
  const double x = cos_ * d.x() + sin_ * d.y();
  const double y = -sin_ * d.x() + cos_ * d.y();
  return Eigen::Vector3d(x, d.z(), y) / scale_;  // y and z swapped: up becomes +y
}

Eigen::Vector3d CanonicalFrame::fromCanonical(const Eigen::Vector3d& q) const {
  const double x = q.x() * scale_, y = q.z() * scale_, z = q.y() * scale_;
  return center_ + Eigen::Vector3d(cos_ * x - sin_ * y, sin_ * x + cos_ * y, z);
}

PointCloud CanonicalFrame::toCanonical(const PointCloud& cloud) const {
  PointCloud out;
  out.reserve(cloud.size());
  for (const auto& p : cloud)
    out.push_back(toCanonical(p));
  return out;
}

PointCloud CanonicalFrame::fromCanonical(const PointCloud& cloud) const {
  PointCloud out;
  out.reserve(cloud.size());
  for (const auto& q : cloud)
    out.push_back(fromCanonical(q));
  return out;
}

}  // namespace lidar_completion
