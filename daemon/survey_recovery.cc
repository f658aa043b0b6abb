#include "daemon/survey_recovery.h"

#include <fmt/format.h>

#include "core/telemetry_csv.h"
#include "daemon/map_runner.h"
#include "journal/journal_writer.h"

namespace amaius {
namespace {

slam::SlamSummary Summary(const journal::JournalContents& j) {
  slam::SlamSummary s;
  const journal::SlamCounts& c = j.counts;
  s.frames = c.frames;
  s.tracked = c.tracked;
  s.lost = c.lost;
  s.before_initialisation = c.before_initialisation;
  s.relocalisations = c.relocalisations;
  s.initialised_frame = c.initialised_frame;
  s.initialised_t_s = c.initialised_t_s;
  s.maps = c.maps;
  s.keyframes = j.keyframes.size();
  s.points = j.points.size();
  for (const journal::ScaleRow& r : j.scale)
    s.scale.push_back(
        {r.t_s, r.scale, r.scale_sigma, r.rotation_spread_deg, r.keyframes, r.applied});
  return s;
}

}  // namespace

JournalSurvey SurveyFromJournal(const journal::JournalContents& j) {
  if (!j.survey) throw std::runtime_error("the journal does not begin with its survey record");
  const journal::SurveyRecord& survey = *j.survey;
  JournalSurvey s;
  s.settings = ParseSettings(survey.settings_yaml, survey.settings_source, survey.overrides);
  s.camera = ParseCameraProfile(survey.camera_yaml, survey.camera_source);
  s.meta = {survey.source, "slam", survey.detections, NowUtc()};

  s.slam.summary = Summary(j);
  s.slam.snapshot.map_index = j.map_index;
  s.slam.snapshot.metric = j.metric;
  s.slam.snapshot.keyframes = j.keyframes;
  for (const auto& [id, p] : j.points)
    s.slam.snapshot.points.push_back({id, p.position_world, p.observations});
  s.slam.keyframes = j.keyframes;
  std::map<double, Eigen::Isometry3d> frames = j.frames;
  s.views.reserve(j.views.size());
  for (const journal::ViewRecord& v : j.views) {
    // Frames tracked after the last state record keep the pose they were tracked with.
    if (v.t_s > j.state_t_s) frames.emplace(v.t_s, v.world_from_cam);
    s.views.push_back(std::make_shared<const TrackedView>(TrackedView{v.frame_index, v.t_s, v.points}));
  }
  for (const auto& [t_s, pose] : frames) s.slam.frames.push_back({t_s, pose});
  s.detections = j.detections;
  if (j.last_objects) {
    for (const journal::ObjectRow& o : j.last_objects->objects)
      s.reported.push_back({o.class_name, o.centre_world});
  }
  return s;
}

RecoveredSurvey RecoverSurvey(const journal::JournalContents& j) {
  RecoveredSurvey r{SurveyFromJournal(j), {}, 0};
  const JournalSurvey& s = r.survey;
  ViewMapping mapped =
      MapTrackedViews(s.views, s.detections, s.slam.snapshot, s.slam.frames,
                      Eigen::Isometry3d::Identity(), s.camera, s.settings.mapping, {}, s.reported);
  r.map = std::move(mapped.map);
  r.views_skipped = mapped.views_skipped;
  return r;
}

bool NeedsFinalizing(const std::filesystem::path& dir) {
  const auto path = dir / kJournalFile;
  if (!std::filesystem::is_regular_file(path)) return false;
  try {
    return !journal::ReadJournal(path).end;
  } catch (const std::runtime_error&) {
    return false;  // not a journal amaius can read: nothing to finalize
  }
}

FinalizeReport FinalizeSurvey(const std::filesystem::path& dir) {
  const auto path = dir / kJournalFile;
  FinalizeReport report{journal::ReadJournal(path), {}};
  report.survey = RecoverSurvey(report.journal);
  const RecoveredSurvey& r = report.survey;
  WriteSlamOutputs(r.survey.slam, dir);  // first: the survey's map.ply replaces the SLAM's
  WriteSurvey(r.map, r.survey.meta, r.survey.settings.mapping, dir);
  TelemetryCsvWriter telemetry(dir / "telemetry.csv");
  for (const TelemetrySample& sample : report.journal.telemetry) telemetry.Write(sample);
  telemetry.Close();
  if (report.journal.valid_bytes < report.journal.file_bytes)
    journal::TruncateJournal(path, report.journal.valid_bytes);
  journal::JournalWriter writer(path);
  writer.Append(journal::EndRecord{"recovered", NowUtc()});
  if (!writer.Flush())
    throw std::runtime_error(
        fmt::format("cannot append to {}: {}", path.string(), writer.stats().last_error));
  return report;
}

std::string FinalizeSummary(const FinalizeReport& report) {
  const journal::JournalContents& j = report.journal;
  const RecoveredSurvey& r = report.survey;
  std::string text =
      fmt::format("journal: {} records, {} bytes read{}\n", j.records, j.valid_bytes,
                  j.stop_reason.empty() ? std::string()
                                        : fmt::format("; {} torn bytes skipped ({})",
                                                      j.file_bytes - j.valid_bytes, j.stop_reason));
  if (j.unknown_records + j.undecodable_records > 0)
    text += fmt::format("journal: {} records of unknown types and {} undecodable skipped\n",
                        j.unknown_records, j.undecodable_records);
  for (const std::string& problem : j.problems) text += "journal: " + problem + "\n";
  text += fmt::format(
      "recovered up to t = {:.1f} s: {} telemetry samples, {} views ({} not placed), {} frames "
      "with "
      "detections, {} keyframes, {} points\n",
      j.state_t_s, j.telemetry.size(), r.survey.views.size(), r.views_skipped, j.detections.size(),
      j.keyframes.size(), j.points.size());
  if (j.last_objects)
    text += fmt::format("the live map had {} objects at t = {:.1f} s\n",
                        j.last_objects->objects.size(), j.last_objects->t_s);
  return text + MapSummaryText(r.map);
}

}  // namespace amaius
