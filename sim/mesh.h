// The renderable world: textured triangles in world coordinates and their materials.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace amaius {

// A texture with its mip levels and how it maps onto surfaces.
struct Material {
  std::vector<cv::Mat> mips;  // CV_8UC3, level 0 first, each half the previous
  bool tiled = true;          // uv repeats (tiled surface) or clamps to [0, 1] (a photo)
  double texels_per_m = 100;  // level-0 texture density on the surface, for mip selection
  float shade = 1.f;          // the surface's brightness factor (lights folded in)
};

// Builds a material from an image: mips down to 8 pixels.
Material MakeMaterial(const cv::Mat& bgr, bool tiled, double texels_per_m, float shade);

struct Triangle {
  Eigen::Vector3d world[3];
  Eigen::Vector2f uv[3];  // texture coordinates: 1 = one texture width
  int material = 0;
  float shade = 1.f;      // per-face lighting, multiplied with the material's
};

struct Mesh {
  std::vector<Triangle> triangles;
  std::vector<Material> materials;

  // Two triangles for the quad a-b-c-d (in order around it) with uv at its corners.
  void AddQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d, const Eigen::Vector2f& uv_a, const Eigen::Vector2f& uv_c,
               int material, float shade);
};

}  // namespace amaius
