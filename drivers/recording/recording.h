// A recording folder as amaius writes it (live links and the simulator alike): video.h264
// (Annex-B access units as received), video_index.csv (frame,t_s,offset_bytes,size_bytes: the
// arrival time of each unit), telemetry.csv (see core/telemetry_csv.h) and meta.yaml.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "core/csv_file.h"
#include "core/telemetry.h"
#include "core/telemetry_csv.h"

namespace amaius {

class RecordingWriter {
 public:
  // Creates dir and the files. Throws std::runtime_error naming what cannot be created.
  explicit RecordingWriter(const std::filesystem::path& dir);

  void AddVideo(std::span<const uint8_t> access_unit, Timestamp arrival);
  void AddTelemetry(const TelemetrySample& sample) { telemetry_.Write(sample); ++telemetry_samples_; }
  // Pushes everything to the disk; call at least once a second so a cut recording is readable.
  // Throws std::runtime_error when the disk refused the data.
  void Flush();
  // Flushes and writes meta.yaml with these fields plus the counts.
  void Close(const std::map<std::string, std::string>& meta);

  int64_t frames() const { return frames_; }
  int64_t telemetry_samples() const { return telemetry_samples_; }

 private:
  std::filesystem::path dir_;
  std::ofstream video_;
  CsvFile index_;
  TelemetryCsvWriter telemetry_;
  int64_t offset_ = 0;
  int64_t frames_ = 0;
  int64_t telemetry_samples_ = 0;
};

struct RecordedUnit {
  Timestamp t{0};
  std::vector<uint8_t> bytes;
};

struct Recording {
  std::vector<RecordedUnit> video;
  std::vector<TelemetrySample> telemetry;
  std::vector<std::string> errors;  // rows that could not be read, with file and line
};

// Reads a recording folder. Throws std::runtime_error when a file is missing or unreadable.
Recording ReadRecording(const std::filesystem::path& dir);

}  // namespace amaius
