#include "daemon/survey_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/tum_trajectory.h"
#include "daemon/map_runner.h"
#include "daemon/survey_recovery.h"
#include "mapping/map_exports.h"
#include "sim/map_file.h"

namespace amaius {
namespace {

// The survey stamps frames by its own clock as they arrive, and the emulator streams the
// flight's frames at their pace from the first. Until a frame is lost a view's index is the
// flight's frame: the offset is the median over the first views. After that the index runs
// behind (a link gap, a frame the decoder dropped), the time does not.
std::optional<double> FlightClockOffsetS(const ViewList& views, const Trajectory& truth) {
  constexpr size_t kViews = 15;
  std::vector<double> offsets_s;
  for (const auto& view : views) {
    if (view->index < 0 || view->index >= static_cast<int64_t>(truth.size())) continue;
    offsets_s.push_back(view->t_s - truth[static_cast<size_t>(view->index)].t_s);
    if (offsets_s.size() == kViews) break;
  }
  if (offsets_s.empty()) return std::nullopt;
  std::nth_element(offsets_s.begin(), offsets_s.begin() + static_cast<long>(offsets_s.size() / 2),
                   offsets_s.end());
  return offsets_s[offsets_s.size() / 2];
}

}  // namespace

SurveyEvaluation EvaluateSurvey(const std::filesystem::path& flight,
                                const std::filesystem::path& survey,
                                const std::filesystem::path& map_out,
                                const std::optional<MappingSettings>& mapping) {
  JournalSurvey s = SurveyFromJournal(journal::ReadJournal(survey / kJournalFile));
  if (mapping) s.settings.mapping = *mapping;
  const Trajectory truth = ReadTumTrajectory(flight / "groundtruth.txt");  // one pose per frame
  std::map<double, Eigen::Isometry3d> pose;
  for (const StampedPose& p : s.slam.frames) pose[p.t_s] = p.world_from_cam;
  Trajectory estimate;  // the tracked views, on the survey's clock
  for (const auto& view : s.views)
    if (const auto found = pose.find(view->t_s); found != pose.end())
      estimate.push_back({view->t_s, found->second});
  const std::optional<double> offset_s = FlightClockOffsetS(s.views, truth);
  if (!offset_s || truth.size() < 2)
    throw std::runtime_error(survey.string() + ": no tracked view to tie to the flight's frames");
  // Each view is the flight's frame nearest its time, within half a frame.
  const double half_frame_s = 0.5 * (truth.back().t_s - truth.front().t_s) / (truth.size() - 1);
  SurveyEvaluation e;
  e.sim3 = EvaluateTrajectory(truth, estimate, Alignment::kSim3, half_frame_s, -*offset_s, {});
  e.se3 = EvaluateTrajectory(truth, estimate, Alignment::kSe3, half_frame_s, -*offset_s, {});
  e.frames_matched = e.sim3.pairs;

  Eigen::Isometry3d to_truth = Eigen::Isometry3d::Identity();
  to_truth.linear() = e.se3.ground_truth_from_estimate.rotation;
  to_truth.translation() = e.se3.ground_truth_from_estimate.translation;
  const MapFile truth_map = ReadMapFile(flight / "objects.json");
  const ViewMapping mapped =
      MapTrackedViews(s.views, s.detections, s.slam.snapshot, s.slam.frames, to_truth, s.camera,
                      s.settings.mapping, ReadRoutes(flight / "objects.json"), s.reported);
  e.objects = EvaluateObjects(truth_map, ObjectsAsMapFile(mapped.map.objects()),
                              s.settings.detector.obstacle_classes);
  e.passages = EvaluatePassages(truth_map, PassagesAsMapFile(mapped.map));
  if (!map_out.empty()) {
    std::filesystem::create_directories(map_out);
    WriteSurvey(mapped.map, s.meta, s.settings.mapping, map_out);
  }
  return e;
}

std::string FormatText(const SurveyEvaluation& e) {
  return fmt::format(
             "trajectory ({} frames): ATE after Sim(3) {:.3f} m RMSE, after SE(3) {:.3f} m RMSE, "
             "scale error "
             "{:.1f} %, gravity error {:.2f} deg\n",
             e.frames_matched, e.sim3.ate_m.rmse, e.se3.ate_m.rmse,
             std::abs(e.sim3.ground_truth_from_estimate.scale - 1) * 100, e.se3.gravity_error_deg) +
         FormatText(e.objects) + FormatText(e.passages);
}

std::string FormatJson(const SurveyEvaluation& e) {
  return fmt::format(
      R"({{"schema": "amaius.eval.survey/1", "frames_matched": {}, "trajectory_sim3": {}, "trajectory_se3": {}, "objects": {}, "passages": {}}})",
      e.frames_matched, FormatJson(e.sim3), FormatJson(e.se3), FormatJson(e.objects),
      FormatJson(e.passages));
}

}  // namespace amaius
