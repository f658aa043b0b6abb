#include "drivers/recording/recording.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>

#include "drivers/recording/replayer.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

TEST(Recording, WritesAndReadsBackUnitsAndTelemetryInOrder) {
  const fs::path dir = fs::temp_directory_path() / "amaius_recording_test";
  fs::remove_all(dir);
  {
    RecordingWriter writer(dir);
    writer.AddTelemetry({.t = FromSeconds(0.05), .height_m = 1.0});
    writer.AddVideo(std::vector<uint8_t>{0, 0, 0, 1, 0x67, 1, 2}, FromSeconds(0.10));
    writer.AddTelemetry({.t = FromSeconds(0.15), .height_m = 1.1});
    writer.AddVideo(std::vector<uint8_t>{0, 0, 0, 1, 0x41, 9}, FromSeconds(0.133));
    writer.Flush();
    // A cut recording is readable once flushed, before meta.yaml exists.
    const Recording partial = ReadRecording(dir);
    EXPECT_EQ(partial.video.size(), 2u);
    writer.Close({{"drone", "tello"}});
  }
  EXPECT_TRUE(fs::exists(dir / "meta.yaml"));
  const Recording recording = ReadRecording(dir);
  ASSERT_TRUE(recording.errors.empty());
  ASSERT_EQ(recording.video.size(), 2u);
  EXPECT_EQ(recording.video[1].bytes, (std::vector<uint8_t>{0, 0, 0, 1, 0x41, 9}));
  EXPECT_NEAR(ToSeconds(recording.video[1].t), 0.133, 1e-6);
  ASSERT_EQ(recording.telemetry.size(), 2u);

  std::vector<std::string> order;
  ReplayHandlers handlers{[&](const TelemetrySample& s) { order.push_back(fmt::format("t{:.1f}", s.height_m)); },
                          [&](std::span<const uint8_t> bytes, Timestamp) { order.push_back(fmt::format("v{}", bytes.size())); }};
  EXPECT_EQ(Replay(recording, true, handlers), 4);
  EXPECT_EQ(order, (std::vector<std::string>{"t1.0", "v7", "v6", "t1.1"}));
}

TEST(Recording, ReplayKeepsTheOriginalPace) {
  Recording recording;
  recording.telemetry = {{.t = FromSeconds(10.0)}, {.t = FromSeconds(10.3)}};
  std::vector<std::chrono::steady_clock::time_point> when;
  Replay(recording, false, {[&](const TelemetrySample&) { when.push_back(std::chrono::steady_clock::now()); }, {}});
  ASSERT_EQ(when.size(), 2u);
  EXPECT_GE(when[1] - when[0], std::chrono::milliseconds(299));  // never early
}

TEST(Recording, ATruncatedIndexRowIsReportedNotMisread) {
  const fs::path dir = fs::temp_directory_path() / "amaius_recording_cut";
  fs::remove_all(dir);
  {
    RecordingWriter writer(dir);
    writer.AddVideo(std::vector<uint8_t>(100, 7), FromSeconds(0.1));
    writer.Flush();
  }
  std::ofstream(dir / "video_index.csv", std::ios::app) << "1,0.2,100,5000\n";  // bytes never written
  const Recording recording = ReadRecording(dir);
  EXPECT_EQ(recording.video.size(), 1u);
  EXPECT_EQ(recording.errors.size(), 1u);
}

}  // namespace
}  // namespace amaius
