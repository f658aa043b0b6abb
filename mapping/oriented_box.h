// A gravity-aligned box: a footprint rectangle turned by yaw about the world z axis, extruded
// between two heights. The shape of obstacles in the map and in the simulator's ground truth.
#pragma once

#include <Eigen/Core>
#include <array>

namespace amaius {

struct OrientedBox {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // along its own x, y (yawed) and z
  double yaw_rad = 0;

  double Volume() const { return size_m.prod(); }
  double Bottom() const { return centre_m.z() - size_m.z() / 2; }
  double Top() const { return centre_m.z() + size_m.z() / 2; }
  // The point in the box's own frame (origin at its centre, axes along its sides).
  Eigen::Vector3d ToLocal(const Eigen::Vector3d& world_m) const;
  // Within margin_m of the box (a negative margin shrinks it).
  bool Contains(const Eigen::Vector3d& world_m, double margin_m = 0) const;
  // Every corner of inner within margin_m of this box.
  bool Contains(const OrientedBox& inner, double margin_m) const;
  // Where the ray from + t * direction, t in [0, max_t], first meets the box (slab test), or
  // infinity; t = 0 when it starts inside.
  double RayEntry(const Eigen::Vector3d& from_m, const Eigen::Vector3d& direction,
                  double max_t) const;
  std::array<Eigen::Vector2d, 4> FootprintCorners() const;  // counter-clockwise
  std::array<Eigen::Vector3d, 8> Corners() const;
};

// Whether points lie within margin_m of a box, its turn computed once: for testing many points.
class BoxMembership {
 public:
  explicit BoxMembership(const OrientedBox& box, double margin_m = 0);
  bool operator()(const Eigen::Vector3d& world_m) const;

 private:
  Eigen::Vector3d centre_m_, half_m_;
  double cos_, sin_;
};

double FootprintIntersection(const OrientedBox& a, const OrientedBox& b);  // m^2
double FootprintIoU(const OrientedBox& a, const OrientedBox& b);
double BoxIntersection(const OrientedBox& a, const OrientedBox& b);  // m^3
double BoxIoU3d(const OrientedBox& a, const OrientedBox& b);

// The smallest box of the given yaw holding all points.
OrientedBox BoundingBox(const Eigen::Vector3d* points, size_t count, double yaw_rad);

}  // namespace amaius
