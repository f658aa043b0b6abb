// Renders a scene's survey flight into the recording layout: video.h264 (with video_index.csv
// of frame arrival times), telemetry.csv, meta.yaml, and the ground truth groundtruth.txt (TUM,
// world_from_cam), objects.json (objects and passages with their true clear widths),
// visibility.csv (each object's view in each frame) and oracle_detections.csv (an oracle
// detector's boxes in the format of amaius detect).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "core/camera_profile.h"
#include "sim/drone_telemetry.h"
#include "sim/image_effects.h"
#include "sim/oracle_detector.h"
#include "sim/scene.h"

namespace amaius {

struct SurveyRenderOptions {
  Drone drone = Drone::kTello;
  double duration_s = 0;  // 0: the whole flight
  uint64_t seed = 1;
  int fps = 30;
  ImageEffectsOptions effects;
  TelemetryNoise telemetry;
  OracleOptions oracle;
};

struct SurveyRenderStats {
  int64_t frames = 0;
  int64_t telemetry_samples = 0;
  double duration_s = 0;
  double render_s = 0;  // time spent rasterising and applying effects
};

// progress(frames done, frames total) is called after each frame. Throws std::runtime_error
// naming what could not be read or written.
SurveyRenderStats RenderSurvey(const Scene& scene, const CameraProfile& camera,
                               const SurveyRenderOptions& options, const std::filesystem::path& out,
                               const std::function<void(int64_t, int64_t)>& progress = {});

}  // namespace amaius
