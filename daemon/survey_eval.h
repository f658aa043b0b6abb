// A live survey of a simulator flight scored against the flight's ground truth. The survey's
// journal ties each tracked frame to the flight's frame (the emulator streams the flight's frames
// at their pace from the first: the first views fix the clocks' offset, then each view is the
// frame at its time, so lost frames and link gaps do not shift the rest), which gives the
// trajectory's ATE (Sim(3) and SE(3)), scale and gravity errors; the survey's map, built again in
// the ground truth's frame (the SE(3) fit), is scored against objects.json: objects and the
// flight's passages.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/settings.h"
#include "sim/map_metrics.h"
#include "sim/trajectory_metrics.h"

namespace amaius {

struct SurveyEvaluation {
  size_t frames_matched = 0;
  TrajectoryEvaluation sim3, se3;
  ObjectMetrics objects;
  PassageMetrics passages;
};

// Throws std::runtime_error naming what cannot be read or aligned. With map_out, the map it
// scores (in the ground truth's frame) is written there too, with every export. With mapping,
// the map is built with those settings instead of the ones the survey recorded.
SurveyEvaluation EvaluateSurvey(const std::filesystem::path& flight,
                                const std::filesystem::path& survey,
                                const std::filesystem::path& map_out = {},
                                const std::optional<MappingSettings>& mapping = std::nullopt);

std::string FormatText(const SurveyEvaluation& evaluation);
std::string FormatJson(const SurveyEvaluation& evaluation);

}  // namespace amaius
