// A software rasteriser for the simulator: z-buffered, perspective-correct texture mapping with
// per-pixel mip selection, pixel centres at integer coordinates (OpenCV's convention).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sim/mesh.h"

namespace amaius {

struct PinholeCanvas {
  cv::Size size;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

class Rasterizer {
 public:
  explicit Rasterizer(const PinholeCanvas& canvas, double near_m = 0.05);

  // Renders mesh seen from cam_from_world into bgr (CV_8UC3) and depth_m (CV_32F, 0 where
  // nothing was drawn). background fills the pixels no triangle covers.
  void Render(const Mesh& mesh, const Eigen::Isometry3d& cam_from_world, cv::Mat& bgr,
              cv::Mat& depth_m, const cv::Vec3b& background = {0, 0, 0});

  const PinholeCanvas& canvas() const { return canvas_; }

 private:
  struct Vertex {
    double x, y;            // pixel
    double inv_z;           // 1 / depth
    double u_over_z, v_over_z;
  };
  void DrawTriangle(const Vertex& a, const Vertex& b, const Vertex& c, const Material& material,
                    float shade, cv::Mat& bgr);

  PinholeCanvas canvas_;
  double near_m_;
  cv::Mat inv_depth_;  // CV_32F z-buffer of 1 / depth (0 = empty)
};

}  // namespace amaius
