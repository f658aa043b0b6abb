// The records of a survey journal (docs/journal.md) and their payload encodings. The journal
// holds what a survey needs to be rebuilt after a crash: the settings and camera it ran with,
// every telemetry sample, every tracked view (frame time, pose, the map points it saw), the
// detections, the SLAM's poses and points as changes since the previous state record, and the
// live map's objects after each rebuild.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/detection.h"
#include "core/stamped_pose.h"
#include "core/telemetry.h"
#include "core/umeyama.h"
#include "journal/record_file.h"

namespace amaius::journal {

enum class RecordType : uint8_t {
  kSurvey = 1,
  kTelemetry = 2,
  kView = 3,
  kDetections = 4,
  kMapState = 5,
  kObjects = 6,
  kEnd = 7,
};

// What the survey ran with; the first record.
struct SurveyRecord {
  std::string drone;       // tello or bebop
  std::string source;      // e.g. "tello at 192.168.10.1"
  std::string detections;  // the detector model, or "none"
  std::string started_utc;
  std::string settings_yaml;           // the settings file's text (empty: the defaults)
  std::string settings_source;         // where it came from
  std::vector<std::string> overrides;  // SECTION.KEY=VALUE applied after it
  std::string camera_yaml;             // the camera profile's text
  std::string camera_source;
  bool operator==(const SurveyRecord&) const = default;
};

// The map points a tracked frame saw: id, pixel. The SLAM numbers its points from 0 in each run:
// 32 bits hold any flight's (about 25 000 a minute); on disk they take 64.
using ViewPoints = std::vector<std::pair<uint32_t, Eigen::Vector2f>>;

struct ViewRecord {
  int64_t frame_index = 0;
  double t_s = 0;  // the frame's time, as the SLAM's trajectory has it
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();  // as tracked
  ViewPoints points;
};

struct DetectionsRecord {
  int64_t frame_index = 0;
  std::vector<Detection> detections;
};

struct MapPoint {
  uint64_t id = 0;
  Eigen::Vector3d position_world;  // float precision
  int32_t observations = 0;
};

struct ScaleRow {
  double t_s = 0, scale = 1, scale_sigma = 0, rotation_spread_deg = 0;
  int32_t keyframes = 0;
  bool applied = false;
};

struct SlamCounts {
  int64_t frames = 0, tracked = 0, lost = 0, before_initialisation = 0, relocalisations = 0;
  int64_t initialised_frame = -1;
  double initialised_t_s = 0;
  int32_t maps = 1;
};

// The SLAM's state as changes since the previous state record (or all of it when full): first
// the correction (a similarity: the SLAM's scale and gravity corrections move the whole map)
// applied to every point and frame pose held, then the points and poses set and erased.
// Poses and positions are kept to float precision (micrometres over a building).
struct MapStateRecord {
  double t_s = 0;     // the newest frame's time
  bool full = false;  // replaces the state rather than changing it
  std::optional<Similarity3> correction;
  int32_t map_index = 0;
  bool metric = false;
  std::vector<MapPoint> points_set;
  std::vector<uint64_t> points_erased;
  Trajectory frames_set;  // keyed by time
  std::vector<double> frames_erased;
  Trajectory keyframes;               // all of them (few)
  std::vector<ScaleRow> scale_added;  // scale estimates since the previous record
  SlamCounts counts;
};

struct ObjectRow {
  int64_t id = 0;
  std::string class_name;
  Eigen::Vector3d centre_world, size_m;
  double yaw_rad = 0, confidence = 0;
  int32_t observations = 0;
};

// The live map's objects after a rebuild.
struct ObjectsRecord {
  double t_s = 0;
  std::vector<ObjectRow> objects;
};

// The survey's end: "finished" when it stopped cleanly, "recovered" when finalized after a crash.
struct EndRecord {
  std::string how;
  std::string at_utc;
};

// In RecordType order: a record's type is its index + 1.
using Record = std::variant<SurveyRecord, TelemetrySample, ViewRecord, DetectionsRecord,
                            MapStateRecord, ObjectsRecord, EndRecord>;

// The record's type and its payload bytes.
std::pair<RecordType, std::string> Encode(const Record& record);

// A pose moved by a correction.
Eigen::Isometry3d Corrected(const Similarity3& correction, const Eigen::Isometry3d& world_from_cam);

// A record framed with its checksum, ready to append.
std::string Framed(const Record& record);

// Throws JournalFormatError for a payload that does not decode as its type says; nullopt for a
// type this version does not know (skipped, for journals of later versions).
std::optional<Record> Decode(const RawRecord& raw);

}  // namespace amaius::journal
