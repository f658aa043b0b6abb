#include "journal/journal_records.h"

#include <fmt/format.h>

#include <limits>

#include "journal/byte_codec.h"

namespace amaius::journal {
namespace {

// Poses and positions to float precision: 3 + 4 floats.
void PutPose(ByteWriter& w, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  for (int i = 0; i < 3; ++i) w.Put(static_cast<float>(pose.translation()[i]));
  for (const double c : {q.w(), q.x(), q.y(), q.z()}) w.Put(static_cast<float>(c));
}
constexpr size_t kPoseBytes = 7 * 4;

Eigen::Isometry3d GetPose(ByteReader& r) {
  Eigen::Vector3d t;
  for (int i = 0; i < 3; ++i) t[i] = r.Get<float>();
  const double qw = r.Get<float>(), qx = r.Get<float>(), qy = r.Get<float>(), qz = r.Get<float>();
  Eigen::Quaterniond q(qw, qx, qy, qz);
  if (!std::isfinite(q.norm()) || q.norm() < 0.5 || q.norm() > 1.5 || !t.allFinite())
    throw JournalFormatError("a pose that is not a rotation and a translation");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = t;
  return pose;
}

void PutVector3f(ByteWriter& w, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) w.Put(static_cast<float>(v[i]));
}
Eigen::Vector3d GetVector3f(ByteReader& r) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = r.Get<float>();
  return v;
}

void PutStrings(ByteWriter& w, const std::vector<std::string>& strings) {
  w.Put(static_cast<uint32_t>(strings.size()));
  for (const std::string& s : strings) w.PutString(s);
}
std::vector<std::string> GetStrings(ByteReader& r) {
  std::vector<std::string> strings(r.GetCount(4));
  for (std::string& s : strings) s = r.GetString();
  return strings;
}

void PutTrajectory(ByteWriter& w, const Trajectory& poses) {
  w.Put(static_cast<uint32_t>(poses.size()));
  for (const StampedPose& p : poses) {
    w.Put(p.t_s);
    PutPose(w, p.world_from_cam);
  }
}
Trajectory GetTrajectory(ByteReader& r) {
  Trajectory poses(r.GetCount(8 + kPoseBytes));
  for (StampedPose& p : poses) {
    p.t_s = r.Get<double>();
    p.world_from_cam = GetPose(r);
  }
  return poses;
}

void Put(ByteWriter& w, const SurveyRecord& s) {
  for (const std::string* text :
       {&s.drone, &s.source, &s.detections, &s.started_utc, &s.settings_yaml, &s.settings_source})
    w.PutString(*text);
  PutStrings(w, s.overrides);
  w.PutString(s.camera_yaml);
  w.PutString(s.camera_source);
}
SurveyRecord GetSurvey(ByteReader& r) {
  SurveyRecord s;
  for (std::string* text :
       {&s.drone, &s.source, &s.detections, &s.started_utc, &s.settings_yaml, &s.settings_source})
    *text = r.GetString();
  s.overrides = GetStrings(r);
  s.camera_yaml = r.GetString();
  s.camera_source = r.GetString();
  return s;
}

void Put(ByteWriter& w, const TelemetrySample& s) {
  w.Put(static_cast<int64_t>(s.t.count()));
  for (const double v : {s.velocity_forward_m_s, s.velocity_left_m_s, s.velocity_up_m_s, s.roll_rad,
                         s.pitch_rad, s.yaw_rad, s.height_m, s.battery_percent})
    w.Put(v);
  w.Put(static_cast<uint8_t>(s.range_m.has_value()));
  w.Put(s.range_m.value_or(0.0));
  w.Put(static_cast<uint8_t>(s.flying_state));
}
TelemetrySample GetTelemetry(ByteReader& r) {
  TelemetrySample s;
  s.t = Timestamp(r.Get<int64_t>());
  for (double* v : {&s.velocity_forward_m_s, &s.velocity_left_m_s, &s.velocity_up_m_s, &s.roll_rad,
                    &s.pitch_rad, &s.yaw_rad, &s.height_m, &s.battery_percent})
    *v = r.Get<double>();
  const bool has_range = r.Get<uint8_t>() != 0;
  const double range_m = r.Get<double>();
  if (has_range) s.range_m = range_m;
  const uint8_t state = r.Get<uint8_t>();
  if (state > static_cast<uint8_t>(FlyingState::kEmergency))
    throw JournalFormatError(fmt::format("flying state {} is not one amaius knows", state));
  s.flying_state = static_cast<FlyingState>(state);
  return s;
}

void Put(ByteWriter& w, const ViewRecord& v) {
  w.Put(v.frame_index);
  w.Put(v.t_s);
  PutPose(w, v.world_from_cam);
  w.Put(static_cast<uint32_t>(v.points.size()));
  for (const auto& [id, pixel] : v.points) {
    w.Put(static_cast<uint64_t>(id));
    w.Put(pixel.x());
    w.Put(pixel.y());
  }
}
ViewRecord GetView(ByteReader& r) {
  ViewRecord v;
  v.frame_index = r.Get<int64_t>();
  v.t_s = r.Get<double>();
  v.world_from_cam = GetPose(r);
  v.points.resize(r.GetCount(16));
  for (auto& [id, pixel] : v.points) {
    const uint64_t id_on_disk = r.Get<uint64_t>();
    if (id_on_disk > std::numeric_limits<uint32_t>::max())
      throw JournalFormatError("a map point id of " + std::to_string(id_on_disk) +
                               " is beyond any flight's");
    id = static_cast<uint32_t>(id_on_disk);
    pixel.x() = r.Get<float>();
    pixel.y() = r.Get<float>();
  }
  return v;
}

void Put(ByteWriter& w, const DetectionsRecord& d) {
  w.Put(d.frame_index);
  w.Put(static_cast<uint32_t>(d.detections.size()));
  for (const Detection& det : d.detections) {
    w.Put(static_cast<int64_t>(det.t.count()));
    w.Put(static_cast<int32_t>(det.class_id));
    w.PutString(det.class_name);
    for (const float v :
         {det.confidence, det.box_px.x, det.box_px.y, det.box_px.width, det.box_px.height})
      w.Put(v);
  }
}
DetectionsRecord GetDetections(ByteReader& r) {
  DetectionsRecord d;
  d.frame_index = r.Get<int64_t>();
  d.detections.resize(r.GetCount(8 + 4 + 4 + 20));
  for (Detection& det : d.detections) {
    det.frame_index = d.frame_index;
    det.t = Timestamp(r.Get<int64_t>());
    det.class_id = r.Get<int32_t>();
    det.class_name = r.GetString();
    for (float* v :
         {&det.confidence, &det.box_px.x, &det.box_px.y, &det.box_px.width, &det.box_px.height})
      *v = r.Get<float>();
  }
  return d;
}

void Put(ByteWriter& w, const Similarity3& s) {
  const Eigen::Quaterniond q(s.rotation);
  for (const double v : {s.scale, q.w(), q.x(), q.y(), q.z(), s.translation.x(), s.translation.y(), s.translation.z()})
    w.Put(v);
}
Similarity3 GetSimilarity(ByteReader& r) {
  Similarity3 s;
  s.scale = r.Get<double>();
  const double qw = r.Get<double>(), qx = r.Get<double>(), qy = r.Get<double>(), qz = r.Get<double>();
  const Eigen::Quaterniond q(qw, qx, qy, qz);
  for (int i = 0; i < 3; ++i) s.translation[i] = r.Get<double>();
  if (!(s.scale > 1e-6 && s.scale < 1e6) || !(q.norm() > 0.5 && q.norm() < 1.5) || !s.translation.allFinite())
    throw JournalFormatError("a correction that is not a similarity");
  s.rotation = q.normalized().toRotationMatrix();
  return s;
}

void Put(ByteWriter& w, const MapStateRecord& m) {
  w.Put(m.t_s);
  w.Put(static_cast<uint8_t>(m.full));
  w.Put(static_cast<uint8_t>(m.correction.has_value()));
  if (m.correction) Put(w, *m.correction);
  w.Put(m.map_index);
  w.Put(static_cast<uint8_t>(m.metric));
  w.Put(static_cast<uint32_t>(m.points_set.size()));
  for (const MapPoint& p : m.points_set) {
    w.Put(p.id);
    PutVector3f(w, p.position_world);
    w.Put(p.observations);
  }
  w.Put(static_cast<uint32_t>(m.points_erased.size()));
  for (const uint64_t id : m.points_erased) w.Put(id);
  PutTrajectory(w, m.frames_set);
  w.Put(static_cast<uint32_t>(m.frames_erased.size()));
  for (const double t : m.frames_erased) w.Put(t);
  PutTrajectory(w, m.keyframes);
  w.Put(static_cast<uint32_t>(m.scale_added.size()));
  for (const ScaleRow& s : m.scale_added) {
    for (const double v : {s.t_s, s.scale, s.scale_sigma, s.rotation_spread_deg}) w.Put(v);
    w.Put(s.keyframes);
    w.Put(static_cast<uint8_t>(s.applied));
  }
  const SlamCounts& c = m.counts;
  for (const int64_t v : {c.frames, c.tracked, c.lost, c.before_initialisation, c.relocalisations,
                          c.initialised_frame})
    w.Put(v);
  w.Put(c.initialised_t_s);
  w.Put(c.maps);
}
MapStateRecord GetMapState(ByteReader& r) {
  MapStateRecord m;
  m.t_s = r.Get<double>();
  m.full = r.Get<uint8_t>() != 0;
  if (r.Get<uint8_t>() != 0) m.correction = GetSimilarity(r);
  m.map_index = r.Get<int32_t>();
  m.metric = r.Get<uint8_t>() != 0;
  m.points_set.resize(r.GetCount(8 + 12 + 4));
  for (MapPoint& p : m.points_set) {
    p.id = r.Get<uint64_t>();
    p.position_world = GetVector3f(r);
    p.observations = r.Get<int32_t>();
  }
  m.points_erased.resize(r.GetCount(8));
  for (uint64_t& id : m.points_erased) id = r.Get<uint64_t>();
  m.frames_set = GetTrajectory(r);
  m.frames_erased.resize(r.GetCount(8));
  for (double& t : m.frames_erased) t = r.Get<double>();
  m.keyframes = GetTrajectory(r);
  m.scale_added.resize(r.GetCount(4 * 8 + 4 + 1));
  for (ScaleRow& s : m.scale_added) {
    for (double* v : {&s.t_s, &s.scale, &s.scale_sigma, &s.rotation_spread_deg})
      *v = r.Get<double>();
    s.keyframes = r.Get<int32_t>();
    s.applied = r.Get<uint8_t>() != 0;
  }
  SlamCounts& c = m.counts;
  for (int64_t* v : {&c.frames, &c.tracked, &c.lost, &c.before_initialisation, &c.relocalisations,
                     &c.initialised_frame})
    *v = r.Get<int64_t>();
  c.initialised_t_s = r.Get<double>();
  c.maps = r.Get<int32_t>();
  return m;
}

void Put(ByteWriter& w, const ObjectsRecord& o) {
  w.Put(o.t_s);
  w.Put(static_cast<uint32_t>(o.objects.size()));
  for (const ObjectRow& row : o.objects) {
    w.Put(row.id);
    w.PutString(row.class_name);
    PutVector3f(w, row.centre_world);
    PutVector3f(w, row.size_m);
    w.Put(row.yaw_rad);
    w.Put(row.confidence);
    w.Put(row.observations);
  }
}
ObjectsRecord GetObjects(ByteReader& r) {
  ObjectsRecord o;
  o.t_s = r.Get<double>();
  o.objects.resize(r.GetCount(8 + 4 + 24 + 16 + 4));
  for (ObjectRow& row : o.objects) {
    row.id = r.Get<int64_t>();
    row.class_name = r.GetString();
    row.centre_world = GetVector3f(r);
    row.size_m = GetVector3f(r);
    row.yaw_rad = r.Get<double>();
    row.confidence = r.Get<double>();
    row.observations = r.Get<int32_t>();
  }
  return o;
}

void Put(ByteWriter& w, const EndRecord& e) {
  w.PutString(e.how);
  w.PutString(e.at_utc);
}
EndRecord GetEnd(ByteReader& r) {
  EndRecord e;
  e.how = r.GetString();
  e.at_utc = r.GetString();
  return e;
}

template <typename T>
Record Finished(ByteReader& reader, T record, RecordType type) {
  if (reader.left() != 0)
    throw JournalFormatError(fmt::format("{} bytes left over in a record of type {}", reader.left(),
                                         static_cast<int>(type)));
  return record;
}

}  // namespace

Eigen::Isometry3d Corrected(const Similarity3& correction, const Eigen::Isometry3d& world_from_cam) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = correction.rotation * world_from_cam.linear();
  pose.translation() = correction * world_from_cam.translation();
  return pose;
}

std::pair<RecordType, std::string> Encode(const Record& record) {
  std::string payload;
  ByteWriter writer(payload);
  std::visit([&](const auto& r) { Put(writer, r); }, record);
  return {static_cast<RecordType>(record.index() + 1), std::move(payload)};
}

std::string Framed(const Record& record) {
  const auto [type, payload] = Encode(record);
  std::string framed;
  AppendRecord(framed, static_cast<uint8_t>(type), payload);
  return framed;
}

std::optional<Record> Decode(const RawRecord& raw) {
  ByteReader r(raw.payload);
  const auto type = static_cast<RecordType>(raw.type);
  switch (type) {
    case RecordType::kSurvey:
      return Finished(r, GetSurvey(r), type);
    case RecordType::kTelemetry:
      return Finished(r, GetTelemetry(r), type);
    case RecordType::kView:
      return Finished(r, GetView(r), type);
    case RecordType::kDetections:
      return Finished(r, GetDetections(r), type);
    case RecordType::kMapState:
      return Finished(r, GetMapState(r), type);
    case RecordType::kObjects:
      return Finished(r, GetObjects(r), type);
    case RecordType::kEnd:
      return Finished(r, GetEnd(r), type);
  }
  return std::nullopt;
}

}  // namespace amaius::journal
