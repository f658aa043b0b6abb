#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <fstream>
#include <functional>
#include <iterator>

#include "journal/byte_codec.h"
#include "journal/journal_replay.h"
#include "journal/journal_writer.h"

namespace amaius::journal {
namespace {

Eigen::Isometry3d Pose(double x, double yaw_rad) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, 2 * x, 1.5);
  return pose;
}

MapStateRecord State(double t_s, bool full, std::vector<MapPoint> points, Trajectory frames) {
  MapStateRecord m;
  m.t_s = t_s;
  m.full = full;
  m.metric = true;
  m.points_set = std::move(points);
  m.frames_set = std::move(frames);
  m.keyframes = {{t_s, Pose(t_s, 0.1)}};
  m.scale_added = {{t_s, 1.02, 0.01, 0.3, 5, true}};
  m.counts.frames = static_cast<int64_t>(t_s * 30);
  return m;
}

std::vector<uint8_t> Bytes(const std::vector<Record>& records) {
  std::string file(kFileMagic);
  for (const Record& r : records) file += Framed(r);
  return {file.begin(), file.end()};
}

std::vector<Record> SampleRecords() {
  SurveyRecord survey{"tello",
                      "tello at 127.0.0.1",
                      "yolo-fastest-1.1",
                      "2026-12-15T20:00:00Z",
                      "survey:\n  map_period_s: 2\n",
                      "config/amaius.yaml",
                      {"log.level=warn"},
                      "name: tello\n",
                      "config/cameras/tello.yaml"};
  TelemetrySample telemetry;
  telemetry.t = Timestamp(123456789);
  telemetry.velocity_forward_m_s = 0.5;
  telemetry.yaw_rad = -1.25;
  telemetry.height_m = 1.2;
  telemetry.range_m = 1.18;
  telemetry.battery_percent = 87;
  telemetry.flying_state = FlyingState::kFlying;
  ViewRecord view{42, 1.4, Pose(0.3, 0.2), {{7, {100.25, 200.5}}, {9, {3.5, 4.75}}}};
  Detection chair;
  chair.frame_index = 42;
  chair.t = Timestamp(1400000000);
  chair.class_id = 56;
  chair.class_name = "chair";
  chair.confidence = 0.8f;
  chair.box_px = {10.5f, 20.f, 30.f, 40.25f};
  ObjectsRecord objects{1.5, {{3, "chair", {1, 2, 0.4}, {0.5, 0.5, 0.9}, 0.3, 0.7, 12}}};
  return {survey,
          telemetry,
          view,
          DetectionsRecord{42, {chair}},
          State(1.0, true, {{7, {1, 2, 3}, 4}, {9, {4, 5, 6}, 2}},
                {{1.0, Pose(0.1, 0)}, {1.4, Pose(0.3, 0.2)}}),
          objects,
          EndRecord{"finished", "2026-12-15T20:01:00Z"}};
}

TEST(Journal, EveryRecordTypeReadsBackAsWritten) {
  const std::vector<Record> written = SampleRecords();
  const JournalContents c = ReplayJournal(Bytes(written));
  EXPECT_EQ(c.records, static_cast<int64_t>(written.size()));
  EXPECT_TRUE(c.stop_reason.empty());
  EXPECT_EQ(c.valid_bytes, c.file_bytes);
  ASSERT_TRUE(c.survey);
  EXPECT_EQ(*c.survey, std::get<SurveyRecord>(written[0]));
  ASSERT_EQ(c.telemetry.size(), 1u);
  EXPECT_EQ(c.telemetry[0].t, Timestamp(123456789));
  EXPECT_EQ(c.telemetry[0].yaw_rad, -1.25);
  ASSERT_TRUE(c.telemetry[0].range_m);
  EXPECT_EQ(*c.telemetry[0].range_m, 1.18);
  EXPECT_EQ(c.telemetry[0].flying_state, FlyingState::kFlying);
  ASSERT_EQ(c.views.size(), 1u);
  EXPECT_EQ(c.views[0].frame_index, 42);
  EXPECT_EQ(c.views[0].t_s, 1.4);
  EXPECT_TRUE(c.views[0].world_from_cam.isApprox(Pose(0.3, 0.2), 1e-6));
  ASSERT_EQ(c.views[0].points.size(), 2u);
  EXPECT_EQ(c.views[0].points[1].first, 9u);
  EXPECT_EQ(c.views[0].points[0].second, Eigen::Vector2f(100.25f, 200.5f));
  ASSERT_EQ(c.detections.count(42), 1u);
  const Detection& chair = c.detections.at(42).at(0);
  EXPECT_EQ(chair.class_name, "chair");
  EXPECT_EQ(chair.class_id, 56);
  EXPECT_EQ(chair.box_px.height, 40.25f);
  EXPECT_EQ(chair.t, Timestamp(1400000000));
  EXPECT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points.at(9).position_world, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(c.frames.size(), 2u);
  EXPECT_TRUE(c.frames.at(1.4).isApprox(Pose(0.3, 0.2), 1e-6));
  EXPECT_EQ(c.scale.size(), 1u);
  EXPECT_TRUE(c.metric);
  EXPECT_EQ(c.counts.frames, 30);
  ASSERT_TRUE(c.last_objects);
  EXPECT_EQ(c.last_objects->objects.at(0).class_name, "chair");
  EXPECT_EQ(c.last_objects->objects.at(0).observations, 12);
  ASSERT_TRUE(c.end);
  EXPECT_EQ(c.end->how, "finished");
}

TEST(Journal, StateRecordsApplyAsChanges) {
  MapStateRecord second =
      State(2.0, false, {{9, {4, 5, 7}, 3}, {11, {0, 0, 1}, 2}}, {{2.0, Pose(0.5, 0)}});
  second.points_erased = {7};
  second.frames_erased = {1.0};
  const JournalContents c =
      ReplayJournal(Bytes({State(1.0, true, {{7, {1, 2, 3}, 4}, {9, {4, 5, 6}, 2}},
                                 {{1.0, Pose(0.1, 0)}, {1.4, Pose(0.3, 0)}}),
                           second}));
  EXPECT_EQ(c.state_records, 2);
  EXPECT_EQ(c.points.count(7), 0u);
  EXPECT_EQ(c.points.at(9).position_world, Eigen::Vector3d(4, 5, 7));
  EXPECT_EQ(c.points.count(11), 1u);
  EXPECT_EQ(c.frames.count(1.0), 0u);
  EXPECT_EQ(c.frames.count(1.4), 1u);
  EXPECT_EQ(c.frames.count(2.0), 1u);
  EXPECT_EQ(c.scale.size(), 2u);  // appended
  EXPECT_EQ(c.state_t_s, 2.0);

  // A full state replaces what came before.
  const JournalContents replaced =
      ReplayJournal(Bytes({State(1.0, true, {{7, {1, 2, 3}, 4}}, {{1.0, Pose(0.1, 0)}}),
                           State(2.0, true, {{8, {1, 1, 1}, 2}}, {{2.0, Pose(0.2, 0)}})}));
  EXPECT_EQ(replaced.points.size(), 1u);
  EXPECT_EQ(replaced.points.count(8), 1u);
  EXPECT_EQ(replaced.frames.size(), 1u);
}

TEST(Journal, ATornLastRecordIsSkippedNeverMisread) {
  const std::vector<Record> records = SampleRecords();
  const std::vector<uint8_t> whole = Bytes(records);
  const size_t last_size = Framed(records.back()).size();
  const size_t last_start = whole.size() - last_size;
  for (size_t cut = last_start + 1; cut < whole.size(); ++cut) {
    const JournalContents c = ReplayJournal(std::span(whole).first(cut));
    EXPECT_EQ(c.records, static_cast<int64_t>(records.size()) - 1) << "cut at " << cut;
    EXPECT_FALSE(c.end) << "cut at " << cut;
    EXPECT_EQ(c.valid_bytes, last_start);
    EXPECT_FALSE(c.stop_reason.empty());
    EXPECT_TRUE(c.last_objects);
  }
  // Damaged bytes anywhere in the last record: its checksum refuses it.
  for (size_t at = last_start; at < whole.size(); ++at) {
    std::vector<uint8_t> damaged = whole;
    damaged[at] ^= 0x40;
    const JournalContents c = ReplayJournal(damaged);
    EXPECT_FALSE(c.end) << "damage at " << at;
    EXPECT_EQ(c.valid_bytes, last_start);
  }
}

TEST(Journal, ReadingStopsAtADamagedRecordInTheMiddle) {
  const std::vector<Record> records = SampleRecords();
  std::vector<uint8_t> bytes = Bytes(records);
  const size_t view_at = kFileMagic.size() + Framed(records[0]).size() + Framed(records[1]).size();
  bytes[view_at + kRecordHeaderBytes + 3] ^= 1;
  const JournalContents c = ReplayJournal(bytes);
  EXPECT_EQ(c.records, 2);
  EXPECT_TRUE(c.views.empty());
  EXPECT_FALSE(c.end);
  EXPECT_NE(c.stop_reason.find("checksum"), std::string::npos) << c.stop_reason;
}

TEST(Journal, UnknownAndUndecodableRecordsAreSkippedAndCounted) {
  std::string file(kFileMagic);
  AppendRecord(file, 200, "from a later version");
  AppendRecord(file, static_cast<uint8_t>(RecordType::kView),
               "short");  // checksum right, payload not
  file += Framed(EndRecord{"finished", "now"});
  const JournalContents c =
      ReplayJournal(std::span(reinterpret_cast<const uint8_t*>(file.data()), file.size()));
  EXPECT_EQ(c.unknown_records, 1);
  EXPECT_EQ(c.undecodable_records, 1);
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_TRUE(c.views.empty());
  EXPECT_TRUE(c.end);
}

// A journal made from the format's description alone (docs/journal.md; zlib's CRC-32): one
// view and the end record.
TEST(Journal, ReadsAJournalWrittenFromTheFormatDescription) {
  const char bytes[] =
      "\x41\x4d\x41\x49\x55\x53\x4a\x01\x40\x00\x00\x00\x03\x56\x9f\x4d\x18\x04\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\xe0\x3f\xcd\xcc\xcc\x3d\xcd\xcc\x4c\x3e\x9a\x99\x99\x3e\x00"
      "\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x07\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x28\x41\x00\x00\xa2\x41\x24\x00\x00\x00\x07\x47\xb5\xe3\x51\x08\x00"
      "\x00\x00\x66\x69\x6e\x69\x73\x68\x65\x64\x14\x00\x00\x00\x32\x30\x32\x36\x2d\x31\x32\x2d\x31"
      "\x35\x54\x32\x30\x3a\x30\x30\x3a\x30\x30\x5a";
  const std::string file(bytes, sizeof(bytes) - 1);
  const JournalContents c =
      ReplayJournal(std::span(reinterpret_cast<const uint8_t*>(file.data()), file.size()));
  EXPECT_TRUE(c.stop_reason.empty()) << c.stop_reason;
  ASSERT_EQ(c.views.size(), 1u);
  EXPECT_EQ(c.views[0].frame_index, 4);
  EXPECT_EQ(c.views[0].t_s, 0.5);
  EXPECT_NEAR(c.views[0].world_from_cam.translation().z(), 0.3, 1e-6);
  ASSERT_EQ(c.views[0].points.size(), 1u);
  EXPECT_EQ(c.views[0].points[0].first, 7u);
  EXPECT_EQ(c.views[0].points[0].second, Eigen::Vector2f(10.5f, 20.25f));
  ASSERT_TRUE(c.end);
  EXPECT_EQ(c.end->at_utc, "2026-12-15T20:00:00Z");
}

TEST(Journal, AFileThatIsNoJournalIsRefused) {
  const std::string text = "survey:\n  drone: tello\n";
  EXPECT_THROW(ReplayJournal(std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size())),
               JournalFormatError);
  EXPECT_THROW(ReplayJournal({}), JournalFormatError);
}

// A journal of one view record, its points' part written by `points`.
JournalContents ReplayOneView(const std::function<void(ByteWriter&)>& points) {
  std::string payload;
  ByteWriter w(payload);
  w.Put(int64_t{1});
  w.Put(1.0);
  for (int i = 0; i < 7; ++i) w.Put(0.5f);
  points(w);
  std::string file(kFileMagic);
  AppendRecord(file, static_cast<uint8_t>(RecordType::kView), payload);
  return ReplayJournal(std::span(reinterpret_cast<const uint8_t*>(file.data()), file.size()));
}

TEST(Journal, CountsLargerThanTheRecordAreRefused) {
  const JournalContents c = ReplayOneView([](ByteWriter& w) { w.Put(uint32_t{0xFFFFFFFF}); });
  EXPECT_EQ(c.undecodable_records, 1);
  EXPECT_TRUE(c.views.empty());
}

TEST(Journal, AMapPointIdBeyondAnyFlightsIsRefused) {
  const JournalContents c = ReplayOneView([](ByteWriter& w) {
    w.Put(uint32_t{1});
    w.Put(uint64_t{1} << 32);
    w.Put(10.f);
    w.Put(20.f);
  });
  EXPECT_EQ(c.undecodable_records, 1);
  EXPECT_TRUE(c.views.empty());
}

std::filesystem::path TempJournal(const std::string& name) {
  const auto path =
      std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".amj");
  std::filesystem::remove(path);
  return path;
}

TEST(JournalWriter, WritesOnFlushAndAppendsWhenReopened) {
  const auto path = TempJournal("writer");
  {
    JournalWriter writer(path);
    for (const Record& r : SampleRecords()) writer.Append(r);
    EXPECT_EQ(std::filesystem::file_size(path), kFileMagic.size());  // nothing before the flush
    EXPECT_TRUE(writer.Flush());
    EXPECT_EQ(writer.stats().records, SampleRecords().size());
  }
  {
    JournalWriter writer(path);
    writer.Append(EndRecord{"recovered", "later"});
  }  // the destructor flushes
  const JournalContents c = ReadJournal(path);
  EXPECT_EQ(c.records, static_cast<int64_t>(SampleRecords().size()) + 1);
  EXPECT_TRUE(c.stop_reason.empty());
  ASSERT_TRUE(c.end);
  EXPECT_EQ(c.end->how, "recovered");
  std::filesystem::remove(path);
}

TEST(JournalWriter, TruncatingATornEndLetsRecordsFollow) {
  const auto path = TempJournal("torn");
  {
    JournalWriter writer(path);
    for (const Record& r : SampleRecords()) writer.Append(r);
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 3);
  JournalContents c = ReadJournal(path);
  ASSERT_FALSE(c.stop_reason.empty());
  TruncateJournal(path, c.valid_bytes);
  { JournalWriter(path).Append(EndRecord{"recovered", "later"}); }
  c = ReadJournal(path);
  EXPECT_TRUE(c.stop_reason.empty());
  ASSERT_TRUE(c.end);
  EXPECT_EQ(c.end->how, "recovered");
  std::filesystem::remove(path);
}

// A full disk, as a file size limit makes it: the write fails part way, the file is cut back to
// its last whole record, the records stay buffered and reach the file once there is room.
TEST(JournalWriter, AFullDiskLosesNothingThatCanBeKept) {
  const auto path = TempJournal("full");
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  JournalWriter writer(path);
  writer.Append(EndRecord{"first", "x"});
  ASSERT_TRUE(writer.Flush());
  const auto size_before = std::filesystem::file_size(path);
  rlimit tight = saved;
  tight.rlim_cur = size_before + 100;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &tight), 0);
  ViewRecord big{1, 1.0, Pose(0, 0), {}};
  for (uint64_t i = 0; i < 50; ++i) big.points.emplace_back(i, Eigen::Vector2f(1, 2));
  writer.Append(big);
  writer.Append(big);
  EXPECT_FALSE(writer.Flush());
  EXPECT_EQ(std::filesystem::file_size(path), size_before);  // the part written was cut off
  EXPECT_EQ(writer.stats().failed_flushes, 1u);
  EXPECT_FALSE(writer.stats().last_error.empty());
  EXPECT_EQ(ReadJournal(path).records, 1);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);
  writer.Append(EndRecord{"last", "y"});
  EXPECT_TRUE(writer.Flush());
  const JournalContents c = ReadJournal(path);
  EXPECT_EQ(c.records, 4);
  EXPECT_EQ(c.views.size(), 2u);
  ASSERT_TRUE(c.end);
  EXPECT_EQ(c.end->how, "last");  // in the order appended
  EXPECT_EQ(writer.drops(), 0u);
  std::filesystem::remove(path);
}

TEST(JournalWriter, PastItsLimitTheBufferIsDroppedAndCounted) {
  const auto path = TempJournal("drop");
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  JournalWriter writer(path, {.sync = false, .max_buffered_bytes = 1000});
  rlimit none = saved;
  none.rlim_cur = kFileMagic.size();
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &none), 0);
  ViewRecord big{1, 1.0, Pose(0, 0), {}};
  for (uint64_t i = 0; i < 100; ++i) big.points.emplace_back(i, Eigen::Vector2f(1, 2));
  writer.Append(big);
  EXPECT_FALSE(writer.Flush());
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);
  EXPECT_EQ(writer.drops(), 1u);
  EXPECT_EQ(writer.stats().records_dropped, 1u);
  EXPECT_TRUE(writer.Flush());
  EXPECT_EQ(ReadJournal(path).records, 0);
  std::filesystem::remove(path);
}

TEST(JournalWriter, AFolderThatCannotBeWrittenIsSaidAtOnce) {
  EXPECT_THROW(JournalWriter("/nonexistent-folder/journal.amj"), std::runtime_error);
}

}  // namespace
}  // namespace amaius::journal
