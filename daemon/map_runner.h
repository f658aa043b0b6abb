// Runs mapping over a recording or simulator folder: poses and map points from the ground
// truth (a simulator folder: groundtruth.txt and the scene's surfaces) or from the SLAM;
// detections from the oracle (oracle_detections.csv) or a detections CSV. Shared by
// `amaius map`, the benchmarks and the tests.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "mapping/accessibility.h"
#include "mapping/map_exports.h"
#include "mapping/survey_mapper.h"
#include "sim/map_file.h"

namespace amaius {

struct MapRunOptions {
  std::string poses = "groundtruth";  // groundtruth or slam
  std::string detections = "oracle";  // oracle or a detections CSV
  std::vector<Route> routes;          // passages to measure besides the discovered ones
  // SLAM poses: express the map in the ground truth's frame (rigid fit of the trajectory to
  // groundtruth.txt), so that it can be scored against objects.json.
  bool in_groundtruth_frame = false;
  std::function<void(int64_t frames)> progress;
};

struct MapRun {
  SurveyMap map;
  SurveyMetadata meta;
  std::vector<std::string> warnings;  // rejected input lines, frames without a pose
};

// Throws std::runtime_error naming the input that cannot be read.
MapRun RunMapping(const std::filesystem::path& dir, const Settings& settings,
                  const CameraProfile& camera, const MapRunOptions& options);

// The passages of a map file (objects.json or report.json) as routes to measure.
std::vector<Route> ReadRoutes(const std::filesystem::path& file);

// A simulator folder mapped from its ground truth: true poses, oracle detections and its
// passages as routes (the setting of the mapping acceptance figures).
MapRunOptions GroundTruthOptions(const std::filesystem::path& dir);

// The time now, as the report's created_utc has it.
std::string NowUtc();

// What a map holds, as `amaius map` and `amaius survey` print it: the objects after each
// refinement stage for both modes, the passages with their verdicts, turning spaces, hazards.
std::string MapSummaryText(const SurveyMap& map);

// Objects and passages as the evaluators read them.
MapFile ObjectsAsMapFile(const Refinement& refinement);
MapFile PassagesAsMapFile(const SurveyMap& map);

}  // namespace amaius
