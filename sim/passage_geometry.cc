#include "sim/passage_geometry.h"

#include <limits>

#include "sim/scene_mesh.h"

namespace amaius {
namespace {

constexpr double kHeadroomM = 2.03;

struct Segment {
  Eigen::Vector2d a, b;
  int object = -1;  // -1 for walls
};

// Distance along the ray origin + s * direction to the segment, or infinity.
double RayHit(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, const Segment& segment) {
  const Eigen::Vector2d edge = segment.b - segment.a;
  const double denominator = direction.x() * edge.y() - direction.y() * edge.x();
  if (std::abs(denominator) < 1e-12) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d offset = segment.a - origin;
  const double s = (offset.x() * edge.y() - offset.y() * edge.x()) / denominator;
  const double t = (offset.x() * direction.y() - offset.y() * direction.x()) / denominator;
  return s >= 0 && t >= 0 && t <= 1 ? s : std::numeric_limits<double>::infinity();
}

}  // namespace

PassageTruth MeasurePassage(const Scene& scene, const Passage& passage, double max_reach_m) {
  std::vector<Segment> segments;
  for (const Wall& wall : scene.walls) {
    for (size_t i = 0; i + 1 < wall.polyline_m.size(); ++i) {
      segments.push_back({wall.polyline_m[i], wall.polyline_m[i + 1]});
    }
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].bottom_m >= kHeadroomM) continue;
    const auto corners = Footprint(scene.objects[i]);
    for (size_t k = 0; k < 4; ++k) segments.push_back({corners[k], corners[(k + 1) % 4], static_cast<int>(i)});
  }
  PassageTruth truth;
  truth.name = passage.name;
  truth.from_m = passage.from_m;
  truth.to_m = passage.to_m;
  truth.length_m = (passage.to_m - passage.from_m).norm();
  truth.clear_width_m = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d along = (passage.to_m - passage.from_m).normalized();
  const Eigen::Vector2d left(-along.y(), along.x());
  const int steps = std::max(1, static_cast<int>(truth.length_m / 0.01));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = passage.from_m + (passage.to_m - passage.from_m) * (static_cast<double>(i) / steps);
    double reach[2] = {max_reach_m, max_reach_m};
    int by[2] = {-1, -1};
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector2d direction = side == 0 ? left : Eigen::Vector2d(-left);
      for (const Segment& segment : segments) {
        const double hit = RayHit(p, direction, segment);
        if (hit < reach[side]) {
          reach[side] = hit;
          by[side] = segment.object;
        }
      }
    }
    const double width = reach[0] + reach[1];
    if (width < truth.clear_width_m) {
      truth.clear_width_m = width;
      truth.narrowest_m = p;
      truth.limiting_objects.clear();
      for (int object : by) {
        if (object >= 0) truth.limiting_objects.push_back(object);
      }
    }
  }
  return truth;
}

}  // namespace amaius
