// Ground-truth map points for mapping without SLAM: points on the scene's surfaces (floor,
// ceiling, walls, furniture) on a regular grid, and for each camera pose the ones it sees
// (in front, in the image, not hidden behind furniture or walls) with their distorted pixel.
// Mapping then runs on the true geometry, apart from the SLAM's errors.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/camera_profile.h"
#include "mapping/observation.h"
#include "mapping/oriented_box.h"
#include "sim/scene.h"

namespace amaius {

class SurfacePoints {
 public:
  SurfacePoints(const Scene& scene, double spacing_m);

  const std::vector<Eigen::Vector3d>& points() const { return points_; }

  // At most max_points of the visible points, spread evenly over the list; ids are indices.
  std::vector<ObservedPoint> Visible(const CameraProfile& camera,
                                     const Eigen::Isometry3d& world_from_cam, size_t max_points,
                                     double max_distance_m = 8.0) const;

 private:
  struct WallQuad {
    Eigen::Vector2d a, b;
    double height_m;
  };
  bool Occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<OrientedBox> boxes_;
  std::vector<WallQuad> walls_;
};

}  // namespace amaius
