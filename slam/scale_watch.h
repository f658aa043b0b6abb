// Watches a metric map's local scale against the telemetry: over the last second or so of
// tracked frames, the camera's path in the map must cover about the distance the drone's own
// sensors measured. A monocular map whose scale runs away (shrinking while the drone turns in
// a narrow space, say) keeps tracking with every point consistent and the camera all but
// standing still; only the telemetry can tell.
#pragma once

#include <Eigen/Core>
#include <deque>

#include "core/umeyama.h"

namespace amaius::slam {

struct ScaleWatchSettings {
  double window_s = 1.0;       // the path compared: the last window_s of tracked frames
  double min_travel_m = 0.25;  // shorter telemetry paths are left unjudged (noise, hover)
  double max_ratio = 2.0;      // the map's path against the telemetry's, either way
};

class ScaleWatch {
 public:
  explicit ScaleWatch(const ScaleWatchSettings& settings = {}) : settings_(settings) {}

  // One tracked frame: its camera centre in the map (metres).
  void Add(double t_s, const Eigen::Vector3d& centre_map);
  // Given the telemetry's displacement from window_start_s() to the last frame: whether the
  // map's path over that window contradicts it.
  bool Contradicted(const Eigen::Vector3d& telemetry_displacement_m) const;
  // The map moved by world_new_from_old (a scale or gravity correction).
  void Transform(const Similarity3& world_new_from_old);
  void Clear() { recent_.clear(); }
  // Where the contradicted stretch began: the oldest frame of the window.
  double window_start_s() const { return recent_.empty() ? 0 : recent_.front().t_s; }

 private:
  struct Sample {
    double t_s;
    Eigen::Vector3d centre_map;
  };
  ScaleWatchSettings settings_;
  std::deque<Sample> recent_;
};

}  // namespace amaius::slam
