// Local mapping (ORB-SLAM §VI), run on its own thread: for each new keyframe, the points'
// appearance, culling of recent points, new points triangulated with the covisible keyframes,
// fusion of duplicates, local bundle adjustment, redundant keyframe culling, and then the
// caller's hook (the metric scale and gravity alignment).
#pragma once

#include <spdlog/spdlog.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <initializer_list>
#include <list>
#include <mutex>
#include <vector>

#include "core/settings.h"
#include "slam/bundle_adjustment.h"
#include "slam/map.h"
#include "slam/pinhole.h"

namespace amaius::slam {

struct LocalMappingStats {
  std::vector<double> keyframe_ms;  // processing time per keyframe
  std::vector<int> queue_length;    // the queue when each keyframe was taken
  int points_created = 0, points_culled = 0, keyframes_culled = 0, points_fused = 0;
};

class LocalMapper {
 public:
  using AfterKeyFrame = std::function<void(Map&, KeyFrame*)>;

  LocalMapper(const SlamSettings& settings, const Pinhole& camera, const OrbExtractor& orb,
              AfterKeyFrame after_keyframe, TelemetryTerms telemetry = {});

  // Runs until Stop(); the thread that calls it is the mapping thread.
  void Run();
  void Stop();

  void SetMap(Map* map);  // only while idle
  // Keyframes enqueued together are all queued before the first is processed.
  void Enqueue(std::initializer_list<KeyFrame*> keyframes);
  bool Idle() const;
  void WaitIdle();
  void InterruptBundleAdjustment() { abort_ba_ = true; }
  size_t QueueLength() const;
  LocalMappingStats Stats() const;

 private:
  void Process(KeyFrame* keyframe);
  void CullRecentPoints(KeyFrame* keyframe);
  void CreateNewPoints(KeyFrame* keyframe);
  void FuseWithNeighbours(KeyFrame* keyframe);
  void CullKeyFrames(KeyFrame* keyframe);

  SlamSettings settings_;
  Pinhole camera_;
  const OrbExtractor& orb_;
  AfterKeyFrame after_keyframe_;
  TelemetryTerms telemetry_;
  Map* map_ = nullptr;

  mutable std::mutex queue_mutex_;
  std::condition_variable queue_changed_;
  std::deque<KeyFrame*> queue_;
  bool busy_ = false;
  bool stop_ = false;
  std::atomic<bool> abort_ba_{false};
  std::list<MapPoint*> recent_points_;
  LocalMappingStats stats_;
  std::shared_ptr<spdlog::logger> log_;
};

}  // namespace amaius::slam
