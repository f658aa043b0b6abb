// The live survey: what a drone link delivers goes through decoding, SLAM tracking (with its own
// local-mapping thread), a pool of detectors and the mapper, each on its own thread, joined by
// bounded queues. Video frames are latest-wins where a stage is behind (the drop is counted);
// telemetry is never dropped. The same wiring serves live links and replayed recordings.
//
// The map is rebuilt from the tracked views every mapping period with the SLAM's latest poses
// and points, so corrections of scale and gravity reach objects already mapped; Finish builds
// the final map the same way from every view, as `amaius map` does offline.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "core/bounded_queue.h"
#include "core/camera_profile.h"
#include "core/settings.h"
#include "daemon/slam_runner.h"
#include "daemon/stage_meter.h"
#include "daemon/tracked_views.h"
#include "detect/model_files.h"
#include "drivers/video/video_decoder.h"
#include "slam/slam.h"

namespace amaius {

struct SurveyStatus {
  int64_t frames_decoded = 0, frames_tracked = 0;
  double tracked_fps = 0;            // over the last status period
  std::string tracking = "waiting";  // waiting, initialising, tracking, lost
  bool metric = false;
  double scale = 1;                  // the SLAM's scale correction so far
  size_t objects = 0, passages = 0;  // in the latest map
  double battery_percent = -1;       // -1 before the first telemetry
  int64_t telemetry_samples = 0;
  std::vector<StageStats> stages;
};

struct SurveyResult {
  SlamRun slam;
  SurveyMap map;
  VideoDecoderStats video;
  int64_t views = 0, views_skipped = 0;
};

// Called as the survey goes, from the pipeline's threads.
struct SurveyHooks {
  std::function<void(std::shared_ptr<const SurveyMap>)> on_map;  // each rebuild
  // Each tracked frame: its view and pose.
  std::function<void(const TrackedView&, const Eigen::Isometry3d& world_from_cam)> on_view;
  std::function<void(int64_t frame_index, const std::vector<Detection>&)> on_detections;
  // The SLAM's state every state_period_s, read between frames.
  std::function<void(slam::MapSnapshot, Trajectory frames, const slam::SlamSummary&)> on_state;
  double state_period_s = 1.0;
};

class SurveyPipeline {
 public:
  // model: the detector's files, or empty to map without detections. Throws like YoloDetector.
  SurveyPipeline(const Settings& settings, const CameraProfile& camera,
                 std::optional<ModelFiles> model, SurveyHooks hooks = {});
  ~SurveyPipeline();
  SurveyPipeline(const SurveyPipeline&) = delete;
  SurveyPipeline& operator=(const SurveyPipeline&) = delete;

  // Inputs, from any thread; neither blocks.
  void AddTelemetry(const TelemetrySample& sample);
  void AddVideo(std::span<const uint8_t> access_unit, Timestamp arrival);

  // The status with the stages' figures since the previous call (for the one status reporter).
  SurveyStatus status();
  // The status without the stages, for any number of readers.
  SurveyStatus Peek() const;
  // Settings for the rebuilds from now on (a reload).
  void SetMappingSettings(const MappingSettings& mapping);

  // The latest map (empty before the first rebuild).
  std::shared_ptr<const SurveyMap> map() const;

  // Stops taking input, lets every stage finish what it holds, and builds the final map.
  SurveyResult Finish();

  static constexpr size_t kUnitQueue = 120;  // access units waiting to be decoded (4 s)
  static constexpr size_t kFrameQueue = 2;   // decoded frames waiting for tracking
  static constexpr size_t kDetectQueue = 2;  // tracked frames waiting for a detector

 private:
  // The last live map's objects, which the next map keeps down to mapping.keep_confidence.
  std::vector<ReportedObject> LastReported() const;

  struct Unit {
    std::vector<uint8_t> bytes;
    Timestamp arrival;
  };
  // What tracking hands the mapper: the SLAM's poses and points as they are now.
  struct MapInput {
    slam::MapSnapshot snapshot;
    Trajectory frames;
  };
  void Decode();
  void Track();
  bool Keep(const slam::TrackResult& result);  // its view, where it tracked well
  void Detect(const ModelFiles& model);
  void MapLoop();
  void Rebuild(const MapInput& input);
  MappingSettings Mapping() const;

  Settings settings_;
  mutable std::mutex mapping_mutex_;
  MappingSettings mapping_;  // may change during the survey
  CameraProfile camera_;
  SurveyHooks hooks_;
  slam::Slam slam_;
  BoundedQueue<Unit> units_{kUnitQueue};
  BoundedQueue<Frame> frames_{kFrameQueue};
  BoundedQueue<Frame> detect_{kDetectQueue};
  BoundedQueue<MapInput> map_inputs_{1};
  StageMeter decode_meter_{"decode"}, track_meter_{"track"}, detect_meter_{"detect"},
      map_meter_{"map"};
  bool detecting_ = false;
  int64_t wrong_size_frames_ = 0;  // frames not of the camera's size (tracking thread)
  VideoDecoderStats video_stats_;  // the decoder's, once it is done

  mutable std::mutex views_mutex_;  // views_, detections_
  ViewList views_;
  std::map<int64_t, std::vector<Detection>> detections_;

  mutable std::mutex status_mutex_;
  SurveyStatus status_;
  std::shared_ptr<const SurveyMap> map_;
  int64_t tracked_at_fps_window_ = 0;
  Timestamp fps_window_start_{0};

  std::atomic<bool> finishing_{false};
  std::thread decode_thread_, track_thread_, map_thread_;
  std::vector<std::thread> detect_threads_;
};

}  // namespace amaius
