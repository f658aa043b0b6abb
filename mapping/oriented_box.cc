#include "mapping/oriented_box.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace amaius {

Eigen::Vector3d OrientedBox::ToLocal(const Eigen::Vector3d& world_m) const {
  const Eigen::Vector2d d = Eigen::Rotation2Dd(-yaw_rad) * (world_m - centre_m).head<2>();
  return {d.x(), d.y(), world_m.z() - centre_m.z()};
}

bool OrientedBox::Contains(const Eigen::Vector3d& world_m, double margin_m) const {
  return BoxMembership(*this, margin_m)(world_m);
}

BoxMembership::BoxMembership(const OrientedBox& box, double margin_m)
    : centre_m_(box.centre_m),
      half_m_(box.size_m.array() / 2 + margin_m),
      cos_(std::cos(box.yaw_rad)),
      sin_(std::sin(box.yaw_rad)) {}

bool BoxMembership::operator()(const Eigen::Vector3d& world_m) const {
  const Eigen::Vector3d d = world_m - centre_m_;
  return std::abs(d.z()) <= half_m_.z() && std::abs(cos_ * d.x() + sin_ * d.y()) <= half_m_.x() &&
         std::abs(cos_ * d.y() - sin_ * d.x()) <= half_m_.y();
}

bool OrientedBox::Contains(const OrientedBox& inner, double margin_m) const {
  for (const Eigen::Vector3d& corner : inner.Corners()) {
    if (!Contains(corner, margin_m)) return false;
  }
  return true;
}

double OrientedBox::RayEntry(const Eigen::Vector3d& from_m, const Eigen::Vector3d& direction,
                             double max_t) const {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d o = ToLocal(from_m), d = ToLocal(from_m + direction) - o;
  double enter = 0, leave = max_t;
  for (int axis = 0; axis < 3; ++axis) {
    const double half = size_m[axis] / 2;
    if (std::abs(d[axis]) < 1e-12) {
      if (std::abs(o[axis]) > half) return kNever;
      continue;
    }
    double t0 = (-half - o[axis]) / d[axis], t1 = (half - o[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
    if (enter > leave) return kNever;
  }
  return enter;
}

std::array<Eigen::Vector2d, 4> OrientedBox::FootprintCorners() const {
  const Eigen::Rotation2Dd yaw(yaw_rad);
  const Eigen::Vector2d c = centre_m.head<2>();
  const double hx = size_m.x() / 2, hy = size_m.y() / 2;
  return {c + yaw * Eigen::Vector2d(-hx, -hy), c + yaw * Eigen::Vector2d(hx, -hy),
          c + yaw * Eigen::Vector2d(hx, hy), c + yaw * Eigen::Vector2d(-hx, hy)};
}

std::array<Eigen::Vector3d, 8> OrientedBox::Corners() const {
  std::array<Eigen::Vector3d, 8> corners;
  const auto footprint = FootprintCorners();
  for (size_t i = 0; i < 4; ++i) {
    corners[i] = {footprint[i].x(), footprint[i].y(), Bottom()};
    corners[i + 4] = {footprint[i].x(), footprint[i].y(), Top()};
  }
  return corners;
}

namespace {

cv::RotatedRect Footprint(const OrientedBox& o) {
  return {cv::Point2f(static_cast<float>(o.centre_m.x()), static_cast<float>(o.centre_m.y())),
          cv::Size2f(static_cast<float>(o.size_m.x()), static_cast<float>(o.size_m.y())),
          static_cast<float>(o.yaw_rad * 180.0 / M_PI)};
}

}  // namespace

double FootprintIntersection(const OrientedBox& a, const OrientedBox& b) {
  if ((a.centre_m - b.centre_m).head<2>().norm() >
      (a.size_m.head<2>().norm() + b.size_m.head<2>().norm()) / 2) {
    return 0;  // too far apart to touch
  }
  std::vector<cv::Point2f> polygon;
  if (cv::rotatedRectangleIntersection(Footprint(a), Footprint(b), polygon) == cv::INTERSECT_NONE ||
      polygon.size() < 3) {
    return 0;
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(polygon, hull);
  return cv::contourArea(hull);
}

double FootprintIoU(const OrientedBox& a, const OrientedBox& b) {
  const double overlap = FootprintIntersection(a, b);
  const double together = a.size_m.x() * a.size_m.y() + b.size_m.x() * b.size_m.y() - overlap;
  return together > 0 ? overlap / together : 0;
}

double BoxIntersection(const OrientedBox& a, const OrientedBox& b) {
  const double z_overlap =
      std::max(0.0, std::min(a.Top(), b.Top()) - std::max(a.Bottom(), b.Bottom()));
  return z_overlap > 0 ? FootprintIntersection(a, b) * z_overlap : 0.0;
}

double BoxIoU3d(const OrientedBox& a, const OrientedBox& b) {
  const double overlap = BoxIntersection(a, b);
  if (overlap <= 0) return 0;
  const double together = a.Volume() + b.Volume() - overlap;
  return together > 0 ? overlap / together : 0;
}

OrientedBox BoundingBox(const Eigen::Vector3d* points, size_t count, double yaw_rad) {
  OrientedBox box;
  box.yaw_rad = yaw_rad;
  if (count == 0) return box;
  const Eigen::Rotation2Dd to_local(-yaw_rad);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = -low;
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector2d xy = to_local * points[i].head<2>();
    const Eigen::Vector3d local(xy.x(), xy.y(), points[i].z());
    low = low.cwiseMin(local);
    high = high.cwiseMax(local);
  }
  const Eigen::Vector3d middle = (low + high) / 2;
  const Eigen::Vector2d centre_xy = Eigen::Rotation2Dd(yaw_rad) * middle.head<2>();
  box.centre_m = {centre_xy.x(), centre_xy.y(), middle.z()};
  box.size_m = high - low;
  return box;
}

}  // namespace amaius
