// The paper's detections CSV: header "frame,t,class,confidence,x,y,w,h", t in seconds, the
// class by COCO name, the box in pixels (top-left corner, width, height).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/csv_file.h"
#include "core/detection.h"

namespace amaius {

class DetectionsCsvWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  explicit DetectionsCsvWriter(const std::filesystem::path& path);
  void Write(const Detection& detection);
  // Flushes; throws std::runtime_error when the data did not reach the file (disk full).
  void Close() { file_.Close(); }

 private:
  CsvFile file_;
};

struct DetectionsCsv {
  std::vector<Detection> detections;
  std::vector<std::string> errors;  // "FILE:LINE: what", one per rejected line
};

// Reads a detections CSV; malformed lines are reported and skipped. Throws std::runtime_error
// when the file cannot be read or lacks the header.
DetectionsCsv ReadDetectionsCsv(const std::filesystem::path& path);

}  // namespace amaius
