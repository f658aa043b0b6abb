#include "core/telemetry_csv.h"

#include <fmt/format.h>

#include <charconv>
#include <sstream>

namespace amaius {

TelemetryCsvWriter::TelemetryCsvWriter(const std::filesystem::path& path)
    : file_(path, kTelemetryCsvHeader) {}

void TelemetryCsvWriter::Write(const TelemetrySample& s) {
  file_.stream() << fmt::format("{:.6f},{:.4f},{:.4f},{:.4f},{:.6f},{:.6f},{:.6f},{:.3f},{},{:.0f}\n",
                                ToSeconds(s.t), s.velocity_forward_m_s, s.velocity_left_m_s,
                                s.velocity_up_m_s, s.roll_rad, s.pitch_rad, s.yaw_rad, s.height_m,
                                s.range_m ? fmt::format("{:.3f}", *s.range_m) : "", s.battery_percent);
}

TelemetryCsv ReadTelemetryCsv(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path.string());
  std::string line;
  if (!std::getline(file, line) || line != kTelemetryCsvHeader) {
    throw std::runtime_error(fmt::format("{}:1: expected the header '{}'", path.string(), kTelemetryCsvHeader));
  }
  TelemetryCsv csv;
  for (int number = 2; std::getline(file, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    if (line.back() == ',') fields.emplace_back();
    double values[10] = {};
    bool ok = fields.size() == 10;
    for (size_t i = 0; ok && i < 10; ++i) {
      if (i == 8 && fields[i].empty()) continue;
      const auto result = std::from_chars(fields[i].data(), fields[i].data() + fields[i].size(), values[i]);
      ok = result.ec == std::errc() && result.ptr == fields[i].data() + fields[i].size();
    }
    if (!ok) {
      csv.errors.push_back(fmt::format("{}:{}: malformed row '{}'", path.string(), number, line));
      continue;
    }
    TelemetrySample s;
    s.t = FromSeconds(values[0]);
    s.velocity_forward_m_s = values[1];
    s.velocity_left_m_s = values[2];
    s.velocity_up_m_s = values[3];
    s.roll_rad = values[4];
    s.pitch_rad = values[5];
    s.yaw_rad = values[6];
    s.height_m = values[7];
    if (!fields[8].empty()) s.range_m = values[8];
    s.battery_percent = values[9];
    csv.samples.push_back(s);
  }
  return csv;
}

}  // namespace amaius
