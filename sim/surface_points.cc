#include "sim/surface_points.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/scene_mesh.h"

namespace amaius {
namespace {

// Grid points on the parallelogram origin + s u + t v, s, t in [0, 1].
void SampleQuad(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                double spacing_m, std::vector<Eigen::Vector3d>& out) {
  const int nu = std::max(1, static_cast<int>(u.norm() / spacing_m));
  const int nv = std::max(1, static_cast<int>(v.norm() / spacing_m));
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j)
      out.push_back(origin + u * ((i + 0.5) / nu) + v * ((j + 0.5) / nv));
  }
}

}  // namespace

SurfacePoints::SurfacePoints(const Scene& scene, double spacing_m) {
  const auto polygon_points = [&](const std::vector<Eigen::Vector2d>& polygon, double z) {
    Eigen::Vector2d low = polygon.front(), high = polygon.front();
    for (const auto& p : polygon) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    std::vector<cv::Point2f> contour;
    for (const auto& p : polygon)
      contour.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    for (double x = low.x() + spacing_m / 2; x < high.x(); x += spacing_m) {
      for (double y = low.y() + spacing_m / 2; y < high.y(); y += spacing_m) {
        if (cv::pointPolygonTest(contour, cv::Point2f(static_cast<float>(x), static_cast<float>(y)),
                                 false) > 0) {
          points_.emplace_back(x, y, z);
        }
      }
    }
  };
  polygon_points(scene.floor_m, 0.0);
  polygon_points(scene.floor_m, scene.ceiling_height_m);
  for (const Wall& wall : scene.walls) {
    for (size_t i = 0; i + 1 < wall.polyline_m.size(); ++i) {
      const Eigen::Vector2d a = wall.polyline_m[i], b = wall.polyline_m[i + 1];
      walls_.push_back({a, b, wall.height_m});
      SampleQuad({a.x(), a.y(), 0}, {b.x() - a.x(), b.y() - a.y(), 0}, {0, 0, wall.height_m},
                 spacing_m, points_);
    }
  }
  for (const SceneObject& object : scene.objects) {
    OrientedBox box;
    box.centre_m = {object.position_m.x(), object.position_m.y(),
                    object.bottom_m + object.size_m.z() / 2};
    box.size_m = object.size_m;
    box.yaw_rad = object.yaw_rad;
    boxes_.push_back(box);
    const auto corners = Footprint(object);
    const Eigen::Vector3d up(0, 0, object.size_m.z());
    for (size_t k = 0; k < 4; ++k) {
      const Eigen::Vector2d a = corners[k], b = corners[(k + 1) % 4];
      SampleQuad({a.x(), a.y(), object.bottom_m}, {b.x() - a.x(), b.y() - a.y(), 0}, up, spacing_m,
                 points_);
    }
    const Eigen::Vector2d c0 = corners[0];
    const Eigen::Vector2d u = corners[1] - c0, v = corners[3] - c0;
    SampleQuad({c0.x(), c0.y(), object.bottom_m + object.size_m.z()}, {u.x(), u.y(), 0},
               {v.x(), v.y(), 0}, spacing_m, points_);
  }
}

bool SurfacePoints::Occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  // Stop short of the point so the surface it lies on does not hide it.
  const Eigen::Vector3d end = to - (to - from).normalized() * 0.02;
  for (const OrientedBox& box : boxes_) {
    if (std::isfinite(box.RayEntry(from, end - from, 1.0))) return true;
  }
  const Eigen::Vector2d p = from.head<2>(), r = end.head<2>() - p;
  for (const WallQuad& wall : walls_) {
    const Eigen::Vector2d q = wall.a, s = wall.b - wall.a;
    const double denominator = r.x() * s.y() - r.y() * s.x();
    if (std::abs(denominator) < 1e-12) continue;
    const Eigen::Vector2d qp = q - p;
    const double t = (qp.x() * s.y() - qp.y() * s.x()) / denominator;
    const double u = (qp.x() * r.y() - qp.y() * r.x()) / denominator;
    if (t <= 0 || t >= 1 || u < 0 || u > 1) continue;
    const double z = from.z() + t * (end.z() - from.z());
    if (z >= 0 && z <= wall.height_m) return true;
  }
  return false;
}

std::vector<ObservedPoint> SurfacePoints::Visible(const CameraProfile& camera,
                                                  const Eigen::Isometry3d& world_from_cam,
                                                  size_t max_points, double max_distance_m) const {
  const Eigen::Isometry3d cam_from_world = world_from_cam.inverse();
  const Eigen::Vector3d centre = world_from_cam.translation();
  // A margin around the image so that distortion cannot push a point in from outside.
  const double margin = 0.2;
  std::vector<size_t> candidates;
  std::vector<cv::Point3d> cam_points;
  for (size_t i = 0; i < points_.size(); ++i) {
    const Eigen::Vector3d c = cam_from_world * points_[i];
    if (c.z() < 0.1 || c.norm() > max_distance_m) continue;
    const double u = camera.fx * c.x() / c.z() + camera.cx,
                 v = camera.fy * c.y() / c.z() + camera.cy;
    if (u < -margin * camera.width_px || u > (1 + margin) * camera.width_px ||
        v < -margin * camera.height_px || v > (1 + margin) * camera.height_px) {
      continue;
    }
    candidates.push_back(i);
    cam_points.emplace_back(c.x(), c.y(), c.z());
  }
  std::vector<ObservedPoint> visible;
  if (candidates.empty()) return visible;
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(cam_points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera.K(),
                    camera.DistortionCoefficients(), pixels);
  std::vector<size_t> in_image;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (pixels[k].x >= 0 && pixels[k].y >= 0 && pixels[k].x < camera.width_px &&
        pixels[k].y < camera.height_px) {
      in_image.push_back(k);
    }
  }
  const size_t step =
      std::max<size_t>(1, (in_image.size() + max_points - 1) / std::max<size_t>(1, max_points));
  for (size_t n = 0; n < in_image.size(); n += step) {
    const size_t k = in_image[n];
    const Eigen::Vector3d& p = points_[candidates[k]];
    if (Occluded(centre, p)) continue;
    visible.push_back({candidates[k], p, {pixels[k].x, pixels[k].y}});
  }
  return visible;
}

}  // namespace amaius
