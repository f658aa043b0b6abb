// Telemetry in a recording folder: telemetry.csv, one TelemetrySample per row, header
// "t,vx,vy,vz,roll,pitch,yaw,height,range,battery": t in seconds on the monotonic arrival clock,
// velocities in m/s (x forward, y left, z up in the gravity-aligned body-yaw frame), attitude in
// rad, height and range in m (range empty when the drone measured none), battery in percent.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/csv_file.h"
#include "core/telemetry.h"

namespace amaius {

constexpr const char* kTelemetryCsvHeader = "t,vx,vy,vz,roll,pitch,yaw,height,range,battery";

class TelemetryCsvWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  explicit TelemetryCsvWriter(const std::filesystem::path& path);
  void Write(const TelemetrySample& sample);
  void Flush() { file_.stream().flush(); }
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
