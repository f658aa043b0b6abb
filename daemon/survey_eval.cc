#include "daemon/survey_eval.h"

#include <fmt/format.h>

#include <cmath>

#include "core/tum_trajectory.h"
#include "daemon/map_runner.h"
#include "daemon/survey_recovery.h"
#include "sim/map_file.h"

namespace amaius {

SurveyEvaluation EvaluateSurvey(const std::filesystem::path& flight,
                                const std::filesystem::path& survey) {
  const JournalSurvey s = SurveyFromJournal(journal::ReadJournal(survey / kJournalFile));
  const Trajectory truth = ReadTumTrajectory(flight / "groundtruth.txt");  // one pose per frame
  std::map<double, Eigen::Isometry3d> pose;
  for (const StampedPose& p : s.slam.frames) pose[p.t_s] = p.world_from_cam;
  Trajectory estimate;  // on the flight's clock
  for (const auto& view : s.views) {
    const auto found = pose.find(view->t_s);
    if (found == pose.end() || view->index < 0 || view->index >= static_cast<int64_t>(truth.size())) continue;
    estimate.push_back({truth[static_cast<size_t>(view->index)].t_s, found->second});
  }
  SurveyEvaluation e;
  e.frames_matched = estimate.size();
  e.sim3 = EvaluateTrajectory(truth, estimate, Alignment::kSim3, 1e-6, 0, {});
  e.se3 = EvaluateTrajectory(truth, estimate, Alignment::kSe3, 1e-6, 0, {});

  Eigen::Isometry3d to_truth = Eigen::Isometry3d::Identity();
  to_truth.linear() = e.se3.ground_truth_from_estimate.rotation;
  to_truth.translation() = e.se3.ground_truth_from_estimate.translation;
  const MapFile truth_map = ReadMapFile(flight / "objects.json");
  const ViewMapping mapped =
      MapTrackedViews(s.views, s.detections, s.slam.snapshot, s.slam.frames, to_truth, s.camera,
                      s.settings.mapping, ReadRoutes(flight / "objects.json"));
  e.objects = EvaluateObjects(truth_map, ObjectsAsMapFile(mapped.map.objects()));
  e.passages = EvaluatePassages(truth_map, PassagesAsMapFile(mapped.map));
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
