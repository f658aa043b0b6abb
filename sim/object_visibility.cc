#include "sim/object_visibility.h"

#include <opencv2/calib3d.hpp>

#include "sim/scene_mesh.h"

namespace amaius {
namespace {

constexpr int kSamplesPerSide = 8;

// Sample points on the object's faces that look towards the camera, in the world.
std::vector<Eigen::Vector3d> FacingSamples(const SceneObject& object, const Eigen::Vector3d& camera_m) {
  const auto corners = Footprint(object);
  const double z0 = object.bottom_m, z1 = object.bottom_m + object.size_m.z();
  std::vector<Eigen::Vector3d> samples;
  auto grid = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    for (int i = 0; i < kSamplesPerSide; ++i) {
      for (int j = 0; j < kSamplesPerSide; ++j) {
        samples.push_back(origin + (i + 0.5) / kSamplesPerSide * u + (j + 0.5) / kSamplesPerSide * v);
      }
    }
  };
  const Eigen::Vector2d centre = object.position_m;
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = corners[k], b = corners[(k + 1) % 4];
    const Eigen::Vector2d middle = 0.5 * (a + b);
    if ((camera_m.head<2>() - middle).dot(middle - centre) <= 0) continue;  // faces away
    grid({a.x(), a.y(), z0}, {b.x() - a.x(), b.y() - a.y(), 0}, {0, 0, z1 - z0});
  }
  const bool from_above = camera_m.z() > z1, from_below = camera_m.z() < z0;
  if (from_above || from_below) {
    const double z = from_above ? z1 : z0;
    const Eigen::Vector2d u = corners[1] - corners[0], v = corners[3] - corners[0];
    grid({corners[0].x(), corners[0].y(), z}, {u.x(), u.y(), 0}, {v.x(), v.y(), 0});
  }
  return samples;
}

}  // namespace

std::vector<ObjectView> ViewObjects(const Scene& scene, const CameraProfile& camera,
                                    const Eigen::Isometry3d& world_from_cam, const cv::Mat& depth_m) {
  const Eigen::Isometry3d cam_from_world = world_from_cam.inverse();
  const Eigen::Vector3d camera_m = world_from_cam.translation();
  std::vector<ObjectView> views;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& object = scene.objects[i];
    ObjectView view;
    view.object = static_cast<int>(i);
    const Eigen::Vector3d centre(object.position_m.x(), object.position_m.y(),
                                 object.bottom_m + object.size_m.z() / 2);
    view.distance_m = (centre - camera_m).norm();
    std::vector<cv::Point3d> in_front;
    std::vector<double> depths;
    const auto samples = FacingSamples(object, camera_m);
    for (const Eigen::Vector3d& world : samples) {
      const Eigen::Vector3d p = cam_from_world * world;
      if (p.z() <= 0.05) continue;
      in_front.emplace_back(p.x(), p.y(), p.z());
      depths.push_back(p.z());
    }
    int visible = 0;
    cv::Rect2f box;
    if (!in_front.empty()) {
      std::vector<cv::Point2d> pixels;
      cv::projectPoints(in_front, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera.K(),
                        camera.DistortionCoefficients(), pixels);
      float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
      for (size_t k = 0; k < pixels.size(); ++k) {
        const int x = cvRound(pixels[k].x), y = cvRound(pixels[k].y);
        if (x < 0 || y < 0 || x >= depth_m.cols || y >= depth_m.rows) continue;
        const float rendered = depth_m.at<float>(y, x);
        // Unoccluded: the rendered surface there is this one (within 4 % or 5 cm).
        if (rendered <= 0 || rendered < depths[k] - std::max(0.05, 0.04 * depths[k])) continue;
        ++visible;
        x0 = std::min(x0, static_cast<float>(pixels[k].x)), x1 = std::max(x1, static_cast<float>(pixels[k].x));
        y0 = std::min(y0, static_cast<float>(pixels[k].y)), y1 = std::max(y1, static_cast<float>(pixels[k].y));
      }
      if (visible > 0) {
        // Samples sit half a cell inside the faces: widen the box by that much.
        const float pad_x = (x1 - x0) / (2 * kSamplesPerSide - 1), pad_y = (y1 - y0) / (2 * kSamplesPerSide - 1);
        box = cv::Rect2f(cv::Point2f(x0 - pad_x, y0 - pad_y), cv::Point2f(x1 + pad_x, y1 + pad_y)) &
              cv::Rect2f(0, 0, static_cast<float>(depth_m.cols), static_cast<float>(depth_m.rows));
      }
    }
    view.visible_fraction = samples.empty() ? 0.0 : static_cast<double>(visible) / static_cast<double>(samples.size());
    view.box_px = box;
    views.push_back(view);
  }
  return views;
}

}  // namespace amaius
