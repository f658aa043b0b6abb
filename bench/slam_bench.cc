// SLAM figures: tracking time per frame at 960x720 with 1500 features, in the lab and over the
// first 20 s of the other scenes (one core: OpenCV without its own worker threads, and mapping
// waited for, so tracking has the core to itself), local mapping time per keyframe, and the
// keyframe queue over a flight fed at its real pace (mapping alongside, as live).
// Renders the simulator flights first (cached under $TMPDIR/amaius-bench).
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/core/utility.hpp>

#include "bench/sim_flights.h"
#include "core/settings.h"
#include "daemon/slam_runner.h"

namespace {

using namespace amaius;
using bench::BenchDir;
using bench::RenderOnce;

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1,
                    static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
}

}  // namespace

int main() {
  const auto dir = RenderOnce("lab_room", 1, 30);
  Settings settings = LoadSettings(DefaultConfigDir() / "amaius.yaml");
  const CameraProfile camera = RecordingCamera(dir, settings, DefaultConfigDir());
  cv::setNumThreads(1);

  // 1. Offline: every keyframe mapped before the next frame, so tracking runs alone.
  std::vector<double> tracking_ms;
  SlamRunOptions offline;
  offline.on_frame = [&](const Frame&, const slam::TrackResult& result, const slam::Slam&) {
    if (result.state != slam::TrackingState::kNotInitialised)
      tracking_ms.push_back(result.tracking_ms);
  };
  const SlamRun run = RunSlamOnRecording(dir, settings, camera, offline);
  std::printf(
      "slam_tracking_960x720_%dfeatures frames=%zu median_ms=%.2f p95_ms=%.2f (target median <= 20 "
      "ms)\n",
      settings.slam.features, tracking_ms.size(), Percentile(tracking_ms, 0.5),
      Percentile(tracking_ms, 0.95));
  const auto& mapping = run.summary.mapping;
  std::printf(
      "slam_local_mapping keyframes=%zu per_keyframe_median_ms=%.1f p95_ms=%.1f max_ms=%.1f\n",
      mapping.keyframe_ms.size(), Percentile(mapping.keyframe_ms, 0.5),
      Percentile(mapping.keyframe_ms, 0.95), Percentile(mapping.keyframe_ms, 1.0));

  // The same on the other scenes' first 20 s: their walls have denser texture, with more
  // corners to search.
  for (const char* scene : {"office_corridor", "narrow_passage"}) {
    const auto scene_dir = RenderOnce(scene, 1, 60);
    std::vector<double> scene_ms;
    SlamRunOptions first_seconds = offline;
    first_seconds.max_frames = 600;
    first_seconds.on_frame = [&](const Frame&, const slam::TrackResult& result, const slam::Slam&) {
      if (result.state != slam::TrackingState::kNotInitialised)
        scene_ms.push_back(result.tracking_ms);
    };
    RunSlamOnRecording(scene_dir, settings, RecordingCamera(scene_dir, settings, DefaultConfigDir()),
                       first_seconds);
    std::printf("slam_tracking_960x720_%dfeatures scene=%s frames=%zu median_ms=%.2f p95_ms=%.2f\n",
                settings.slam.features, scene, scene_ms.size(), Percentile(scene_ms, 0.5),
                Percentile(scene_ms, 0.95));
  }

  // 2. Live pace: frames at 30 fps, the mapper on its thread; the queue must stay short.
  std::vector<double> queue;
  SlamRunOptions live;
  live.realtime = true;
  const SlamRun paced = RunSlamOnRecording(dir, settings, camera, live);
  const auto& paced_mapping = paced.summary.mapping;
  int queue_max = 0;
  double queue_sum = 0;
  for (int q : paced_mapping.queue_length) {
    queue_max = std::max(queue_max, q);
    queue_sum += q;
  }
  const double after_init =
      static_cast<double>(paced.summary.frames - paced.summary.before_initialisation);
  std::printf(
      "slam_realtime_30fps keyframes=%zu queue_mean=%.2f queue_max=%d per_keyframe_median_ms=%.1f "
      "tracked_after_init=%.3f\n",
      paced_mapping.keyframe_ms.size(),
      paced_mapping.queue_length.empty()
          ? 0.0
          : queue_sum / static_cast<double>(paced_mapping.queue_length.size()),
      queue_max, Percentile(paced_mapping.keyframe_ms, 0.5),
      after_init > 0 ? static_cast<double>(paced.summary.tracked) / after_init : 0.0);
  return 0;
}
