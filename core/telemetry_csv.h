// Telemetry in a recording folder: telemetry.csv, one TelemetrySample per row in SI units
// (header below); an empty range_m means the drone measured none.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/csv_file.h"
#include "core/telemetry.h"

namespace amaius {

constexpr const char* kTelemetryCsvHeader =
    "t_s,velocity_forward_m_s,velocity_left_m_s,velocity_up_m_s,roll_rad,pitch_rad,yaw_rad,"
    "height_m,range_m,battery_percent,flying_state";

class TelemetryCsvWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  explicit TelemetryCsvWriter(const std::filesystem::path& path);
  void Write(const TelemetrySample& sample);
  // Throws std::runtime_error when the data did not reach the file.
  void Close() { file_.Close(); }

 private:
  CsvFile file_;
};

struct TelemetryCsv {
  std::vector<TelemetrySample> samples;
  std::vector<std::string> errors;  // "FILE:LINE: what" for each rejected row
};

// Throws std::runtime_error when the file cannot be read or has another header.
TelemetryCsv ReadTelemetryCsv(const std::filesystem::path& path);

}  // namespace amaius
