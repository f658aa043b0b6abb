#include "sim/rasterizer.h"

#include <algorithm>
#include <cmath>

namespace amaius {
namespace {

struct CamVertex {
  Eigen::Vector3d p;  // camera frame
  Eigen::Vector2d uv;
};

// Clips a polygon to z >= near (Sutherland-Hodgman against one plane).
int ClipNear(const CamVertex* in, int count, double near, CamVertex* out) {
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const CamVertex& a = in[i];
    const CamVertex& b = in[(i + 1) % count];
    const bool a_in = a.p.z() >= near, b_in = b.p.z() >= near;
    if (a_in) out[n++] = a;
    if (a_in != b_in) {
      const double s = (near - a.p.z()) / (b.p.z() - a.p.z());
      out[n++] = {a.p + s * (b.p - a.p), a.uv + s * (b.uv - a.uv)};
    }
  }
  return n;
}

// floor(log2(x)) for x >= 1 from the float's exponent bits.
inline int FloorLog2(float x) {
  int exponent = 0;
  std::frexp(x, &exponent);
  return exponent - 1;
}

}  // namespace

Rasterizer::Rasterizer(const PinholeCanvas& canvas, double near_m)
    : canvas_(canvas), near_m_(near_m), inv_depth_(canvas.size, CV_32F) {}

void Rasterizer::Render(const Mesh& mesh, const Eigen::Isometry3d& cam_from_world, cv::Mat& bgr,
                        cv::Mat& depth_m, const cv::Vec3b& background) {
  bgr.create(canvas_.size, CV_8UC3);
  bgr.setTo(cv::Scalar(background[0], background[1], background[2]));
  inv_depth_.setTo(0);
  const Eigen::Matrix3d R = cam_from_world.linear();
  const Eigen::Vector3d t = cam_from_world.translation();
  for (const Triangle& triangle : mesh.triangles) {
    CamVertex in[3], clipped[4];
    int behind = 0;
    for (int k = 0; k < 3; ++k) {
      in[k] = {R * triangle.world[k] + t, triangle.uv[k].cast<double>()};
      behind += in[k].p.z() < near_m_ ? 1 : 0;
    }
    if (behind == 3) continue;
    const int count = behind == 0 ? 3 : ClipNear(in, 3, near_m_, clipped);
    const CamVertex* polygon = behind == 0 ? in : clipped;
    Vertex projected[4];
    for (int k = 0; k < count; ++k) {
      const double inv_z = 1.0 / polygon[k].p.z();
      projected[k] = {canvas_.fx * polygon[k].p.x() * inv_z + canvas_.cx,
                      canvas_.fy * polygon[k].p.y() * inv_z + canvas_.cy, inv_z,
                      polygon[k].uv.x() * inv_z, polygon[k].uv.y() * inv_z};
    }
    const Material& material = mesh.materials[static_cast<size_t>(triangle.material)];
    const float shade = triangle.shade * material.shade;
    for (int k = 1; k + 1 < count; ++k) {
      DrawTriangle(projected[0], projected[k], projected[k + 1], material, shade, bgr);
    }
  }
  // Depth where drawn, 0 elsewhere.
  depth_m.create(canvas_.size, CV_32F);
  for (int y = 0; y < canvas_.size.height; ++y) {
    const float* inv = inv_depth_.ptr<float>(y);
    float* depth = depth_m.ptr<float>(y);
    for (int x = 0; x < canvas_.size.width; ++x) depth[x] = inv[x] > 0 ? 1.f / inv[x] : 0.f;
  }
}

void Rasterizer::DrawTriangle(const Vertex& a, const Vertex& b, const Vertex& c,
                              const Material& material, float shade, cv::Mat& bgr) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::abs(area) < 1e-12) return;
  const int x_min = std::max(0, static_cast<int>(std::ceil(std::min({a.x, b.x, c.x}))));
  const int x_max = std::min(canvas_.size.width - 1, static_cast<int>(std::floor(std::max({a.x, b.x, c.x}))));
  const int y_min = std::max(0, static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}))));
  const int y_max = std::min(canvas_.size.height - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}))));
  if (x_min > x_max || y_min > y_max) return;

  // Barycentric weights as affine functions of the pixel: w_i = A_i x + B_i y + C_i.
  const double inv_area = 1.0 / area;
  const double A0 = (b.y - c.y) * inv_area, B0 = (c.x - b.x) * inv_area;
  const double A1 = (c.y - a.y) * inv_area, B1 = (a.x - c.x) * inv_area;
  const double C0 = (b.x * c.y - c.x * b.y) * inv_area;
  const double C1 = (c.x * a.y - a.x * c.y) * inv_area;
  // Attributes that are affine in screen space: 1/z, u/z, v/z.
  auto plane = [&](double fa, double fb, double fc, double& dx, double& dy, double& f0) {
    dx = A0 * (fa - fc) + A1 * (fb - fc);
    dy = B0 * (fa - fc) + B1 * (fb - fc);
    f0 = C0 * (fa - fc) + C1 * (fb - fc) + fc;
  };
  double iz_dx, iz_dy, iz_0, uz_dx, uz_dy, uz_0, vz_dx, vz_dy, vz_0;
  plane(a.inv_z, b.inv_z, c.inv_z, iz_dx, iz_dy, iz_0);
  plane(a.u_over_z, b.u_over_z, c.u_over_z, uz_dx, uz_dy, uz_0);
  plane(a.v_over_z, b.v_over_z, c.v_over_z, vz_dx, vz_dy, vz_0);

  const int levels = static_cast<int>(material.mips.size());
  // Texels per pixel at depth z is z * texels_per_m / f (frontal surface).
  const float lod_scale = static_cast<float>(material.texels_per_m / std::min(canvas_.fx, canvas_.fy));
  const float shade_fixed = shade;
  constexpr double kEdge = -1e-9;  // pixels exactly on a shared edge belong to both triangles
  for (int y = y_min; y <= y_max; ++y) {
    float* inv_depth = inv_depth_.ptr<float>(y);
    cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = x_min; x <= x_max; ++x) {
      const double w0 = A0 * x + B0 * y + C0;
      const double w1 = A1 * x + B1 * y + C1;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < kEdge || w1 < kEdge || w2 < kEdge) continue;
      const double inv_z = iz_dx * x + iz_dy * y + iz_0;
      if (inv_z <= inv_depth[x]) continue;
      inv_depth[x] = static_cast<float>(inv_z);
      const double z = 1.0 / inv_z;
      double u = (uz_dx * x + uz_dy * y + uz_0) * z;
      double v = (vz_dx * x + vz_dy * y + vz_0) * z;
      const float texels_per_pixel = static_cast<float>(z) * lod_scale;
      const int level = texels_per_pixel <= 1.f ? 0 : std::min(levels - 1, FloorLog2(texels_per_pixel) + 1);
      const cv::Mat& texture = material.mips[static_cast<size_t>(level)];
      if (material.tiled) {
        u -= std::floor(u);
        v -= std::floor(v);
      } else {
        u = std::clamp(u, 0.0, 1.0);
        v = std::clamp(v, 0.0, 1.0);
      }
      const int tx = std::min(texture.cols - 1, static_cast<int>(u * texture.cols));
      const int ty = std::min(texture.rows - 1, static_cast<int>(v * texture.rows));
      const cv::Vec3b texel = texture.ptr<cv::Vec3b>(ty)[tx];
      row[x] = cv::Vec3b(cv::saturate_cast<uint8_t>(texel[0] * shade_fixed),
                         cv::saturate_cast<uint8_t>(texel[1] * shade_fixed),
                         cv::saturate_cast<uint8_t>(texel[2] * shade_fixed));
    }
  }
}

}  // namespace amaius
