// A 20 s flight of each drone's emulator recorded with amaius record, then replayed: the same
// telemetry rows come back, and every decoded frame has the checksum of the frame the emulator
// streamed.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "core/settings.h"
#include "drivers/recording/recording.h"
#include "drivers/video/frame_checksum.h"
#include "drivers/video/video_decoder.h"
#include "sim/scene.h"
#include "sim/survey_render.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

std::string Lines(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

struct DroneCase {
  std::string drone;
  Drone sim_drone;
  std::string camera;
  std::string emulator_ports;  // amaius sim DRONE options
  std::string link_ports;      // the matching settings of amaius record
  size_t min_telemetry;        // in 20 s
};

class RecordReplay : public ::testing::TestWithParam<DroneCase> {};

TEST_P(RecordReplay, ReplayGivesTheRecordedTelemetryAndTheStreamedFrames) {
  const DroneCase& drone = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("amaius_record_replay_" + drone.drone);
  fs::remove_all(dir);
  const fs::path source = dir / "source", recorded = dir / "recorded";
  const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/office_corridor.yaml");
  RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath(drone.camera, DefaultConfigDir())),
               {.drone = drone.sim_drone, .duration_s = 4}, source);

  // The checksum of each streamed frame, by its place in the source recording.
  std::vector<uint64_t> source_checksums;
  {
    VideoDecoder decoder(VideoDecoderOptions{.want_bgr = false});
    for (const RecordedUnit& unit : ReadRecording(source).video) {
      decoder.Feed(unit.bytes, unit.t, [&](Frame&& f) { source_checksums.push_back(GrayChecksum(f.gray)); });
    }
    decoder.Flush([&](Frame&& f) { source_checksums.push_back(GrayChecksum(f.gray)); });
  }
  ASSERT_EQ(source_checksums.size(), 121u);

  const std::string amaius = AMAIUS_BINARY;
  FILE* emulator = popen((amaius + " sim " + drone.drone + " --recording " + source.string() + " " +
                          drone.emulator_ports + " --duration 24 --log-level warn 2>&1").c_str(), "r");
  ASSERT_NE(emulator, nullptr);
  const int recorded_status = std::system((amaius + " record --drone " + drone.drone + " --duration 20 --out " +
                                           recorded.string() + " " + drone.link_ports + " --log-level warn > /dev/null 2>&1").c_str());
  pclose(emulator);
  ASSERT_EQ(recorded_status, 0);

  const Recording recording = ReadRecording(recorded);
  EXPECT_TRUE(recording.errors.empty());
  EXPECT_GT(recording.telemetry.size(), drone.min_telemetry);
  EXPECT_GT(recording.video.size(), 500u);      // 30 fps for 20 s

  ASSERT_EQ(std::system((amaius + " replay " + recorded.string() + " --fast --telemetry-out " +
                         (dir / "replayed.csv").string() + " --frames-out " + (dir / "frames.csv").string() +
                         " > /dev/null 2>&1").c_str()), 0);
  EXPECT_EQ(Lines(dir / "replayed.csv"), Lines(recorded / "telemetry.csv"));

  // The emulator loops the source, which starts with a keyframe: replayed frame k is source
  // frame k mod 121 (the first frame after a loop decodes from its own keyframe).
  std::ifstream frames(dir / "frames.csv");
  std::string line;
  std::getline(frames, line);
  int checked = 0;
  while (std::getline(frames, line)) {
    long long frame = 0;
    double t = 0;
    unsigned long long checksum = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%lf,%llx", &frame, &t, &checksum), 3) << line;
    EXPECT_EQ(checksum, source_checksums[static_cast<size_t>(frame) % source_checksums.size()]) << "frame " << frame;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(recording.video.size()));
}

// A short reply timeout for the Tello: the emulator may still be starting when the first command
// goes out (the Bebop link repeats its handshake until the drone answers).
INSTANTIATE_TEST_SUITE_P(
    Drones, RecordReplay,
    ::testing::Values(DroneCase{"tello", Drone::kTello, "tello", "--port 30889 --state-port 30890 --video-port 30891",
                                "--set tello.address=127.0.0.1 --set tello.command_port=30889 --set tello.state_port=30890 "
                                "--set tello.video_port=30891 --set tello.reply_timeout_s=0.3",
                                150},  // 10 Hz
                      DroneCase{"bebop", Drone::kBebop, "bebop2", "--port 30944 --c2d-port 30945 --stream-port 30946",
                                "--set bebop.address=127.0.0.1 --set bebop.discovery_port=30944 --set bebop.d2c_port=30948 "
                                "--set bebop.stream_port=30949 --set bebop.control_port=30950",
                                75}),  // 5 Hz
    [](const ::testing::TestParamInfo<DroneCase>& param) { return param.param.drone; });

}  // namespace
}  // namespace amaius
