#include "journal/journal_replay.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>

#include "journal/byte_codec.h"

namespace amaius::journal {
namespace {

void Apply(JournalContents& c, MapStateRecord&& m) {
  ++c.state_records;
  if (m.full) {
    c.points.clear();
    c.frames.clear();
  }
  if (m.correction) {
    for (auto& [id, p] : c.points) p.position_world = *m.correction * p.position_world;
    for (auto& [t_s, pose] : c.frames) pose = Corrected(*m.correction, pose);
  }
  c.state_t_s = m.t_s;
  c.map_index = m.map_index;
  c.metric = m.metric;
  for (const uint64_t id : m.points_erased) c.points.erase(id);
  for (const MapPoint& p : m.points_set) c.points[p.id] = p;
  for (const double t : m.frames_erased) c.frames.erase(t);
  for (const StampedPose& p : m.frames_set) c.frames[p.t_s] = p.world_from_cam;
  c.keyframes = std::move(m.keyframes);
  c.scale.insert(c.scale.end(), m.scale_added.begin(), m.scale_added.end());
  c.counts = m.counts;
}

void Apply(JournalContents& c, Record&& record) {
  std::visit(
      [&c](auto&& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, SurveyRecord>) {
          if (c.survey) r.started_utc = c.survey->started_utc;  // settings reloaded mid-survey
          c.survey = std::move(r);
        } else if constexpr (std::is_same_v<T, TelemetrySample>) {
          c.telemetry.push_back(r);
        } else if constexpr (std::is_same_v<T, ViewRecord>) {
          c.views.push_back(std::move(r));
        } else if constexpr (std::is_same_v<T, DetectionsRecord>) {
          c.detections[r.frame_index] = std::move(r.detections);
        } else if constexpr (std::is_same_v<T, MapStateRecord>) {
          Apply(c, std::move(r));
        } else if constexpr (std::is_same_v<T, ObjectsRecord>) {
          c.last_objects = std::move(r);
        } else {
          c.end = std::move(r);
        }
      },
      std::move(record));
}

}  // namespace

JournalContents ReplayJournal(std::span<const uint8_t> file) {
  RecordScan scan = ScanRecords(file);
  JournalContents c;
  c.file_bytes = file.size();
  c.valid_bytes = scan.valid_bytes;
  c.stop_reason = scan.stop_reason;
  for (const RawRecord& raw : scan.records) {
    ++c.records;
    try {
      std::optional<Record> record = Decode(raw);
      if (!record) {
        ++c.unknown_records;
        continue;
      }
      Apply(c, std::move(*record));
    } catch (const JournalFormatError& e) {
      ++c.undecodable_records;
      c.problems.push_back(
          fmt::format("record at byte {} (type {}): {}", raw.offset, raw.type, e.what()));
    }
  }
  return c;
}

JournalContents ReadJournal(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot open the journal {}", path.string()));
  const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
  try {
    return ReplayJournal(bytes);
  } catch (const JournalFormatError& e) {
    throw JournalFormatError(fmt::format("{}: {}", path.string(), e.what()));
  }
}

void TruncateJournal(const std::filesystem::path& path, uint64_t valid_bytes) {
  std::error_code error;
  std::filesystem::resize_file(path, valid_bytes, error);
  if (error)
    throw std::runtime_error(
        fmt::format("cannot cut the torn end off {}: {}", path.string(), error.message()));
}

}  // namespace amaius::journal
