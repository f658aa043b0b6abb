#include "sim/scene_mesh.h"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace amaius {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Lambert shading of a face with outward normal n; both sides are lit alike.
float FaceShade(const Light& light, const Eigen::Vector3d& normal) {
  return static_cast<float>(light.ambient + light.directional * std::abs(normal.normalized().dot(light.direction)));
}

class MeshBuilder {
 public:
  MeshBuilder(const Scene& scene, Mesh& mesh) : scene_(scene), mesh_(mesh) {}

  int TiledMaterial(const SurfaceLook& look) {
    const cv::Mat image = Load(look.texture);
    return Add(MakeMaterial(image, true, image.cols / look.tile_m, static_cast<float>(look.shade)));
  }
  int PhotoMaterial(const cv::Mat& image, double width_m) {
    return Add(MakeMaterial(image, false, image.cols / width_m, 1.f));
  }
  cv::Mat Load(const std::string& name) const {
    const auto path = ResolveSceneImage(scene_, name);
    cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw std::runtime_error("scene " + scene_.source.string() + ": cannot read image " + path.string());
    return image;
  }

  // A vertical quad on the segment a -> b between heights z0 and z1, texture in metres.
  void VerticalQuad(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z0, double z1,
                    int material, const Eigen::Vector2f& uv_a, const Eigen::Vector2f& uv_c) {
    const Eigen::Vector2d along = b - a;
    const Eigen::Vector3d normal(along.y(), -along.x(), 0);
    mesh_.AddQuad({a.x(), a.y(), z1}, {b.x(), b.y(), z1}, {b.x(), b.y(), z0}, {a.x(), a.y(), z0}, uv_a,
                  uv_c, material, FaceShade(scene_.light, normal));
  }

  void HorizontalPolygon(const std::vector<Eigen::Vector2d>& polygon, double z, const SurfaceLook& look) {
    const int material = TiledMaterial(look);
    const float shade = FaceShade(scene_.light, Eigen::Vector3d::UnitZ());
    const std::vector<int> indices = TriangulatePolygon(polygon);
    for (size_t i = 0; i + 2 < indices.size(); i += 3) {
      Triangle triangle;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d& p = polygon[static_cast<size_t>(indices[i + static_cast<size_t>(k)])];
        triangle.world[k] = {p.x(), p.y(), z};
        triangle.uv[k] = (p / look.tile_m).cast<float>();
      }
      triangle.material = material;
      triangle.shade = shade;
      mesh_.triangles.push_back(triangle);
    }
  }

 private:
  int Add(Material material) {
    mesh_.materials.push_back(std::move(material));
    return static_cast<int>(mesh_.materials.size()) - 1;
  }
  const Scene& scene_;
  Mesh& mesh_;
};

}  // namespace

std::vector<int> TriangulatePolygon(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<int> remaining(polygon.size());
  for (size_t i = 0; i < polygon.size(); ++i) remaining[i] = static_cast<int>(i);
  double area = 0;
  for (size_t i = 0; i < polygon.size(); ++i) area += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  if (area < 0) std::reverse(remaining.begin(), remaining.end());  // make it counter-clockwise
  std::vector<int> triangles;
  while (remaining.size() > 3) {
    bool clipped = false;
    const size_t n = remaining.size();
    for (size_t i = 0; i < n && !clipped; ++i) {
      const Eigen::Vector2d& a = polygon[static_cast<size_t>(remaining[(i + n - 1) % n])];
      const Eigen::Vector2d& b = polygon[static_cast<size_t>(remaining[i])];
      const Eigen::Vector2d& c = polygon[static_cast<size_t>(remaining[(i + 1) % n])];
      if (Cross(b - a, c - b) <= 0) continue;  // reflex corner
      bool empty = true;
      for (size_t k = 0; k < n && empty; ++k) {
        const Eigen::Vector2d& p = polygon[static_cast<size_t>(remaining[k])];
        if (&p == &a || &p == &b || &p == &c) continue;
        empty = !(Cross(b - a, p - a) > 0 && Cross(c - b, p - b) > 0 && Cross(a - c, p - c) > 0);
      }
      if (!empty) continue;
      triangles.insert(triangles.end(), {remaining[(i + n - 1) % n], remaining[i], remaining[(i + 1) % n]});
      remaining.erase(remaining.begin() + static_cast<long>(i));
      clipped = true;
    }
    if (!clipped) break;  // not a simple polygon: keep what was found
  }
  if (remaining.size() == 3) triangles.insert(triangles.end(), remaining.begin(), remaining.end());
  return triangles;
}

std::array<Eigen::Vector2d, 4> Footprint(const SceneObject& object) {
  const Eigen::Rotation2Dd yaw(object.yaw_rad);
  const double hw = object.size_m.x() / 2, hd = object.size_m.y() / 2;
  return {object.position_m + yaw * Eigen::Vector2d(-hw, -hd), object.position_m + yaw * Eigen::Vector2d(hw, -hd),
          object.position_m + yaw * Eigen::Vector2d(hw, hd), object.position_m + yaw * Eigen::Vector2d(-hw, hd)};
}

Mesh BuildSceneMesh(const Scene& scene, const ObjectPhotos& photos) {
  Mesh mesh;
  MeshBuilder builder(scene, mesh);
  builder.HorizontalPolygon(scene.floor_m, 0.0, scene.floor_look);
  builder.HorizontalPolygon(scene.floor_m, scene.ceiling_height_m, scene.ceiling_look);
  for (const Wall& wall : scene.walls) {
    const int material = builder.TiledMaterial(wall.look);
    double run_m = 0;
    for (size_t i = 0; i + 1 < wall.polyline_m.size(); ++i) {
      const Eigen::Vector2d& a = wall.polyline_m[i];
      const Eigen::Vector2d& b = wall.polyline_m[i + 1];
      const double length = (b - a).norm();
      const auto tile = static_cast<float>(wall.look.tile_m);
      builder.VerticalQuad(a, b, 0, wall.height_m, material,
                           {static_cast<float>(run_m) / tile, 0},
                           {static_cast<float>(run_m + length) / tile, static_cast<float>(wall.height_m) / tile});
      run_m += length;
    }
  }
  for (const Poster& poster : scene.posters) {
    const cv::Mat image = builder.Load(poster.image);
    const int material = builder.PhotoMaterial(image, (poster.to_m - poster.from_m).norm());
    builder.VerticalQuad(poster.from_m, poster.to_m, poster.bottom_m, poster.bottom_m + poster.height_m,
                         material, {0, 0}, {1, 1});
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& object = scene.objects[i];
    cv::Mat photo = !object.photo.empty()      ? builder.Load(object.photo)
                    : !object.photo_of.empty() ? photos.CropOf(object.class_name, object.photo_of)
                                               : photos.Crop(object.class_name, i);
    if (photo.empty() && !object.photo_of.empty()) {
      throw std::runtime_error("scene " + scene.source.string() + ": no labelled " +
                               object.class_name + " in a detection photo named " +
                               object.photo_of);
    }
    if (photo.empty()) photo = cv::Mat(8, 8, CV_8UC3, cv::Scalar(90, 110, 130));
    const int sides = builder.PhotoMaterial(photo, std::max(object.size_m.x(), object.size_m.y()));
    const cv::Scalar mean = cv::mean(photo);
    const int top = builder.PhotoMaterial(cv::Mat(8, 8, CV_8UC3, mean), object.size_m.x());
    const auto corners = Footprint(object);
    const double z0 = object.bottom_m, z1 = object.bottom_m + object.size_m.z();
    for (size_t k = 0; k < 4; ++k) {
      builder.VerticalQuad(corners[k], corners[(k + 1) % 4], z0, z1, sides, {0, 0}, {1, 1});
    }
    const float shade = static_cast<float>(scene.light.ambient + scene.light.directional);
    for (double z : {z0, z1}) {
      mesh.AddQuad({corners[0].x(), corners[0].y(), z}, {corners[1].x(), corners[1].y(), z},
                   {corners[2].x(), corners[2].y(), z}, {corners[3].x(), corners[3].y(), z}, {0, 0},
                   {1, 1}, top, shade);
    }
  }
  return mesh;
}

}  // namespace amaius
