// A journal read back: its records applied in order into what the survey had when the journal
// was last written. Reading stops at the first record that is cut short or fails its checksum
// (a torn end after a crash); what comes before it is kept.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "journal/journal_records.h"

namespace amaius::journal {

struct JournalContents {
  std::optional<SurveyRecord> survey;  // the last one (settings reloaded mid-survey)
  std::vector<TelemetrySample> telemetry;
  std::vector<ViewRecord> views;
  std::map<int64_t, std::vector<Detection>> detections;  // by frame index
  // The SLAM's state as of the last state record.
  double state_t_s = 0;
  int32_t map_index = 0;
  bool metric = false;
  std::map<uint64_t, MapPoint> points;
  std::map<double, Eigen::Isometry3d> frames;
  Trajectory keyframes;
  std::vector<ScaleRow> scale;
  SlamCounts counts;
  std::optional<ObjectsRecord> last_objects;  // the live map's, at its last rebuild
  std::optional<EndRecord> end;
  // How the reading went.
  int64_t records = 0, state_records = 0;
  int64_t unknown_records = 0;        // of types this version does not know: skipped
  int64_t undecodable_records = 0;    // checksum right, payload not: skipped
  std::vector<std::string> problems;  // one line each, where and what
  uint64_t valid_bytes = 0, file_bytes = 0;
  std::string stop_reason;  // a torn or damaged record ended the reading; empty if none
};

// Throws JournalFormatError when the bytes are not a journal at all.
JournalContents ReplayJournal(std::span<const uint8_t> file);

// Throws std::runtime_error (JournalFormatError) for a file that cannot be read or is no journal.
JournalContents ReadJournal(const std::filesystem::path& path);

// Cuts a torn end off so that records can be appended after the readable ones.
// Throws std::runtime_error.
void TruncateJournal(const std::filesystem::path& path, uint64_t valid_bytes);

}  // namespace amaius::journal
