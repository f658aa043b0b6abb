#include "sim/mesh.h"

#include <opencv2/imgproc.hpp>

namespace amaius {

Material MakeMaterial(const cv::Mat& bgr, bool tiled, double texels_per_m, float shade) {
  Material material;
  material.tiled = tiled;
  material.texels_per_m = texels_per_m;
  material.shade = shade;
  material.mips.push_back(bgr.isContinuous() ? bgr : bgr.clone());
  while (material.mips.back().cols > 8 && material.mips.back().rows > 8) {
    cv::Mat smaller;
    cv::pyrDown(material.mips.back(), smaller);
    material.mips.push_back(smaller);
  }
  return material;
}

void Mesh::AddQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d, const Eigen::Vector2f& uv_a,
                   const Eigen::Vector2f& uv_c, int material, float shade) {
  const Eigen::Vector2f uv_b(uv_c.x(), uv_a.y());
  const Eigen::Vector2f uv_d(uv_a.x(), uv_c.y());
  triangles.push_back({{a, b, c}, {uv_a, uv_b, uv_c}, material, shade});
  triangles.push_back({{a, c, d}, {uv_a, uv_c, uv_d}, material, shade});
}

}  // namespace amaius
