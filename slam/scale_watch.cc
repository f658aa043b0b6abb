#include "slam/scale_watch.h"

namespace amaius::slam {

void ScaleWatch::Add(double t_s, const Eigen::Vector3d& centre_map) {
  recent_.push_back({t_s, centre_map});
  while (t_s - recent_.front().t_s > settings_.window_s) recent_.pop_front();
}

bool ScaleWatch::Contradicted(const Eigen::Vector3d& telemetry_displacement_m) const {
  if (recent_.empty() || recent_.back().t_s - recent_.front().t_s < 0.9 * settings_.window_s)
    return false;
  const double telemetry_m = telemetry_displacement_m.norm();
  if (telemetry_m < settings_.min_travel_m) return false;
  const double map_m = (recent_.back().centre_map - recent_.front().centre_map).norm();
  return map_m * settings_.max_ratio < telemetry_m || map_m > settings_.max_ratio * telemetry_m;
}

void ScaleWatch::Transform(const Similarity3& world_new_from_old) {
  for (Sample& s : recent_) s.centre_map = world_new_from_old * s.centre_map;
}

}  // namespace amaius::slam
