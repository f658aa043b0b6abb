// A survey rebuilt from its journal after a crash: the settings and camera it ran with, its
// tracked views placed with the poses and points of the last state record (views after it with
// their own tracked poses), mapped with their detections as the live survey's final map is.
// Used by `amaius finalize DIR` and by amaiusd on start for a survey a crash left unfinished.
#pragma once

#include <filesystem>
#include <string>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "daemon/slam_runner.h"
#include "daemon/tracked_views.h"
#include "journal/journal_replay.h"
#include "mapping/map_exports.h"
#include "mapping/survey_mapper.h"

namespace amaius {

inline constexpr const char* kJournalFile = "journal.amj";

// What a journal holds, as the survey had it: settings, camera, the SLAM's state, the views
// (placed by the state's frame poses) and their detections.
struct JournalSurvey {
  Settings settings;
  CameraProfile camera;
  SurveyMetadata meta;
  SlamRun slam;
  ViewList views;
  std::map<int64_t, std::vector<Detection>> detections;
  std::vector<ReportedObject> reported;  // by the live map at its last rebuild
};

// Throws std::runtime_error (ConfigError) when the journal lacks its survey record or what it
// recorded cannot be read.
JournalSurvey SurveyFromJournal(const journal::JournalContents& journal);

struct RecoveredSurvey {
  JournalSurvey survey;
  SurveyMap map;
  int64_t views_skipped = 0;
};

// The survey mapped as the live survey's final map is. Throws like SurveyFromJournal.
RecoveredSurvey RecoverSurvey(const journal::JournalContents& journal);

// True when dir holds a journal without its end record (a survey that did not finish).
bool NeedsFinalizing(const std::filesystem::path& dir);

struct FinalizeReport {
  journal::JournalContents journal;  // as read
  RecoveredSurvey survey;
};

// Reads dir's journal, writes every export, the trajectories and telemetry.csv into dir, cuts
// off a torn end and appends the end record ("recovered"). Throws std::runtime_error.
FinalizeReport FinalizeSurvey(const std::filesystem::path& dir);

// What finalize found and wrote, for its output and the log.
std::string FinalizeSummary(const FinalizeReport& report);

}  // namespace amaius
