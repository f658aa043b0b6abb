#include "core/detections_csv.h"

#include <fmt/format.h>

#include <charconv>
#include <sstream>

#include "core/coco_classes.h"

namespace amaius {
namespace {

constexpr std::string_view kHeader = "frame,t,class,confidence,x,y,w,h";

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  return fields;
}

template <typename T>
bool ParseNumber(const std::string& text, T& out) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, out);
  return result.ec == std::errc() && result.ptr == end;
}

}  // namespace

DetectionsCsvWriter::DetectionsCsvWriter(const std::filesystem::path& path) : file_(path, kHeader) {}

void DetectionsCsvWriter::Write(const Detection& d) {
  file_.stream() << fmt::format("{},{:.6f},{},{:.4f},{:.1f},{:.1f},{:.1f},{:.1f}\n", d.frame_index,
                       ToSeconds(d.t), d.class_name, d.confidence, d.box_px.x, d.box_px.y,
                       d.box_px.width, d.box_px.height);
}

DetectionsCsv ReadDetectionsCsv(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path.string());
  std::string line;
  if (!std::getline(file, line) || line.rfind(kHeader, 0) != 0) {
    throw std::runtime_error(fmt::format("{}:1: expected the header '{}'", path.string(), kHeader));
  }
  DetectionsCsv csv;
  for (int number = 2; std::getline(file, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto fields = SplitCommas(line);
    Detection d;
    double t_s = 0;
    const auto class_id = fields.size() == 8 ? CocoClassId(fields[2]) : std::nullopt;
    if (fields.size() != 8 || !ParseNumber(fields[0], d.frame_index) ||
        !ParseNumber(fields[1], t_s) || !class_id || !ParseNumber(fields[3], d.confidence) ||
        !ParseNumber(fields[4], d.box_px.x) || !ParseNumber(fields[5], d.box_px.y) ||
        !ParseNumber(fields[6], d.box_px.width) || !ParseNumber(fields[7], d.box_px.height) ||
        d.box_px.width < 0 || d.box_px.height < 0) {
      csv.errors.push_back(fmt::format("{}:{}: expected {} with a COCO class, got '{}'",
                                       path.string(), number, kHeader, line));
      continue;
    }
    d.t = FromSeconds(t_s);
    d.class_id = *class_id;
    d.class_name = CocoClassNames()[static_cast<size_t>(*class_id)];
    csv.detections.push_back(std::move(d));
  }
  return csv;
}

}  // namespace amaius
