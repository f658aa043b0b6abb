#include "daemon/survey_pipeline.h"

#include <malloc.h>

#include "core/logging.h"
#include "detect/yolo_detector.h"

namespace amaius {
namespace {

double MsSince(Timestamp start) { return ToSeconds(Clock::Now() - start) * 1e3; }

// A live SLAM keeps up instead of waiting for its mapper.
SlamSettings LiveSlam(SlamSettings slam) {
  slam.wait_for_mapping = false;
  return slam;
}

}  // namespace

SurveyPipeline::SurveyPipeline(const Settings& settings, const CameraProfile& camera,
                               std::optional<ModelFiles> model, SurveyHooks hooks)
    : settings_(settings),
      mapping_(settings.mapping),
      camera_(camera),
      hooks_(std::move(hooks)),
      slam_(LiveSlam(settings.slam), camera),
      detecting_(model.has_value()) {
  decode_thread_ = std::thread([this] { Decode(); });
  track_thread_ = std::thread([this] { Track(); });
  map_thread_ = std::thread([this] { MapLoop(); });
  if (model) {
    const int workers = std::max(1, settings.detector.workers);
    for (int i = 0; i < workers; ++i)
      detect_threads_.emplace_back([this, model] { Detect(*model); });
  }
}

SurveyPipeline::~SurveyPipeline() {
  if (!finishing_) Finish();
}

void SurveyPipeline::AddTelemetry(const TelemetrySample& sample) {
  slam_.AddTelemetry(sample);
  std::lock_guard lock(status_mutex_);
  status_.battery_percent = sample.battery_percent;
  ++status_.telemetry_samples;
}

void SurveyPipeline::AddVideo(std::span<const uint8_t> access_unit, Timestamp arrival) {
  if (finishing_) return;
  if (units_.PushDropOldest({{access_unit.begin(), access_unit.end()}, arrival}))
    decode_meter_.Dropped();
}

void SurveyPipeline::Decode() {
  VideoDecoderOptions options = VideoDecoderOptions::From(settings_.video);
  options.want_bgr = detecting_;
  VideoDecoder decoder(options);
  int64_t decoded = 0;
  const auto on_frame = [&](Frame&& frame) {
    ++decoded;
    if (frames_.PushDropOldest(std::move(frame))) track_meter_.Dropped();
  };
  while (std::optional<Unit> unit = units_.Pop()) {
    const Timestamp start = Clock::Now();
    decoder.Feed(unit->bytes, unit->arrival, on_frame);
    decoder.EndOfAccessUnit(on_frame);  // links deliver whole access units
    decode_meter_.Done(MsSince(start));
    std::lock_guard lock(status_mutex_);
    status_.frames_decoded = decoded;
  }
  decoder.Flush(on_frame);
  video_stats_ = decoder.stats();  // read after the thread is joined
  frames_.Close();
}

void SurveyPipeline::Track() {
  const Timestamp map_period = FromSeconds(settings_.survey.map_period_s);
  const Timestamp state_period = FromSeconds(hooks_.state_period_s);
  Timestamp last_map = Clock::Now(), last_state = Clock::Now();
  while (std::optional<Frame> frame = frames_.Pop()) {
    if (frame->gray.cols != camera_.width_px || frame->gray.rows != camera_.height_px) {
      // Not this camera's frames: counted as dropped, said once.
      if (wrong_size_frames_++ == 0) {
        ModuleLogger("survey")->warn("frame {} is {}x{}, the camera profile {}x{}: not tracked",
                                     frame->index, frame->gray.cols, frame->gray.rows,
                                     camera_.width_px, camera_.height_px);
      }
      track_meter_.Dropped();
      continue;
    }
    const Timestamp start = Clock::Now();
    const slam::TrackResult result = slam_.Track(*frame);
    track_meter_.Done(MsSince(start));
    for (const slam::TrackResult& earlier : result.earlier) Keep(earlier);
    const bool tracked = Keep(result);
    {
      std::lock_guard lock(status_mutex_);
      status_.tracking = result.state == slam::TrackingState::kOk     ? "tracking"
                         : result.state == slam::TrackingState::kLost ? "lost"
                                                                      : "initialising";
      status_.metric = result.metric;
      const double window_s = ToSeconds(Clock::Now() - fps_window_start_);
      if (window_s >= 1.0) {  // tracked frames per second over about the last second
        status_.tracked_fps =
            static_cast<double>(status_.frames_tracked - tracked_at_fps_window_) / window_s;
        tracked_at_fps_window_ = status_.frames_tracked;
        fps_window_start_ = Clock::Now();
      }
    }
    // Frames waiting for the initialisation are detected too: the map may take them later.
    const bool may_be_mapped = tracked || result.state == slam::TrackingState::kNotInitialised;
    if (detecting_ && may_be_mapped && detect_.PushDropOldest(std::move(*frame)))
      detect_meter_.Dropped();
    if (hooks_.on_state && Clock::Now() - last_state >= state_period) {
      last_state = Clock::Now();
      hooks_.on_state(slam_.map_snapshot(), slam_.FrameTrajectory(), slam_.Summary());
    }
    if (Clock::Now() - last_map >= map_period) {
      last_map = Clock::Now();
      const slam::SlamSummary summary = slam_.Summary();
      {
        std::lock_guard lock(status_mutex_);
        status_.scale = summary.scale.empty() ? 1.0 : summary.scale.back().scale;
      }
      // Read here, between frames: the SLAM's state is only consistent on its own thread.
      if (map_inputs_.PushDropOldest({slam_.map_snapshot(), slam_.FrameTrajectory()}))
        map_meter_.Dropped();
    }
  }
  detect_.Close();
  map_inputs_.Close();
}

bool SurveyPipeline::Keep(const slam::TrackResult& result) {
  std::optional<TrackedView> view = ViewOf(result);
  if (!view) return false;
  if (hooks_.on_view) hooks_.on_view(*view, result.world_from_cam);
  {
    std::lock_guard lock(status_mutex_);
    ++status_.frames_tracked;
  }
  std::lock_guard lock(views_mutex_);
  views_.push_back(std::make_shared<const TrackedView>(std::move(*view)));
  return true;
}

void SurveyPipeline::Detect(const ModelFiles& model) {
  YoloDetector detector(model, YoloOptions::From(settings_.detector, &camera_));
  while (std::optional<Frame> frame = detect_.Pop()) {
    const Timestamp start = Clock::Now();
    std::vector<Detection> detections = detector.Detect(*frame);
    detect_meter_.Done(MsSince(start));
    if (hooks_.on_detections) hooks_.on_detections(frame->index, detections);
    std::lock_guard lock(views_mutex_);
    detections_[frame->index] = std::move(detections);
  }
}

void SurveyPipeline::MapLoop() {
  while (std::optional<MapInput> input = map_inputs_.Pop()) Rebuild(*input);
}

void SurveyPipeline::Rebuild(const MapInput& input) {
  const Timestamp start = Clock::Now();
  ViewList views;  // pointers: the views themselves are shared
  std::map<int64_t, std::vector<Detection>> detections;
  {
    std::lock_guard lock(views_mutex_);
    views = views_;
    detections = detections_;
  }
  auto map = std::make_shared<SurveyMap>(
      MapTrackedViews(views, detections, input.snapshot, input.frames,
                      Eigen::Isometry3d::Identity(), camera_, Mapping(), {}, LastReported())
          .map);
  malloc_trim(0);  // a rebuild's working memory goes back to the system, not to this thread's arena
  map_meter_.Done(MsSince(start));
  if (hooks_.on_map) hooks_.on_map(map);
  std::lock_guard lock(status_mutex_);
  status_.objects = map->objects().objects.size();
  status_.passages = map->access.passages.size();
  map_ = std::move(map);
}

void SurveyPipeline::SetMappingSettings(const MappingSettings& mapping) {
  std::lock_guard lock(mapping_mutex_);
  mapping_ = mapping;
}

MappingSettings SurveyPipeline::Mapping() const {
  std::lock_guard lock(mapping_mutex_);
  return mapping_;
}

SurveyStatus SurveyPipeline::Peek() const {
  std::lock_guard lock(status_mutex_);
  return status_;
}

SurveyStatus SurveyPipeline::status() {
  SurveyStatus status = Peek();
  status.stages = {decode_meter_.Take(units_.Size()), track_meter_.Take(frames_.Size()),
                   detect_meter_.Take(detect_.Size()), map_meter_.Take(map_inputs_.Size())};
  return status;
}

std::vector<ReportedObject> SurveyPipeline::LastReported() const {
  const std::shared_ptr<const SurveyMap> last = map();
  return last ? ReportedObjects(*last) : std::vector<ReportedObject>{};
}

std::shared_ptr<const SurveyMap> SurveyPipeline::map() const {
  std::lock_guard lock(status_mutex_);
  return map_;
}

SurveyResult SurveyPipeline::Finish() {
  finishing_ = true;
  units_.Close();
  decode_thread_.join();
  track_thread_.join();  // it closes the detector and mapper queues when done
  for (std::thread& thread : detect_threads_) thread.join();
  map_thread_.join();
  slam_.Finish();
  SurveyResult result;
  result.slam = CollectSlamRun(slam_);
  result.video = video_stats_;
  const std::vector<ReportedObject> reported = LastReported();
  std::lock_guard lock(views_mutex_);
  ViewMapping mapped =
      MapTrackedViews(views_, detections_, result.slam.snapshot, result.slam.frames,
                      Eigen::Isometry3d::Identity(), camera_, Mapping(), {}, reported);
  result.map = std::move(mapped.map);
  result.views = static_cast<int64_t>(views_.size());
  result.views_skipped = mapped.views_skipped;
  return result;
}

}  // namespace amaius
