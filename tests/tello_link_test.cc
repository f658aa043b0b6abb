// The Tello link against the Tello emulator over real UDP sockets (loopback addresses; the
// emulator listens on 127.0.0.1 as the drone would on 192.168.10.1).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/settings.h"
#include "core/telemetry_csv.h"
#include "core/tum_trajectory.h"
#include "drivers/recording/recording.h"
#include "drivers/tello/tello_link.h"
#include "drivers/video/video_decoder.h"
#include "sim/scene.h"
#include "tests/link_test_util.h"
#include "sim/survey_render.h"
#include "sim/tello_emulator.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

// A 2-second simulated survey, rendered once per test process (CTest runs them in parallel).
const fs::path& Recording() {
  static const ProcessTempFolder folder("amaius_tello_link_recording_");
  static const bool rendered = [] {
    const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/narrow_passage.yaml");
    const CameraProfile camera = LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()));
    RenderSurvey(scene, camera, {.duration_s = 2}, folder.path());
    return true;
  }();
  (void)rendered;
  return folder.path();
}

std::vector<std::string> RecordedFrames() {
  std::vector<std::string> frames;
  for (const RecordedUnit& unit : ReadRecording(Recording()).video) frames.emplace_back(unit.bytes.begin(), unit.bytes.end());
  return frames;
}

class TelloLinkTest : public ::testing::Test {
 protected:
  void Start(const EmulatorFaults& faults, bool flight_control, int port_base, bool from_video_file = false) {
    TelloEmulatorOptions emulator_options;
    emulator_options.command_port = port_base;
    emulator_options.controller_state_port = port_base + 1;
    emulator_options.controller_video_port = port_base + 2;
    if (from_video_file) {
      emulator_options.video = Recording() / "video.h264";
      emulator_options.trajectory = Recording() / "groundtruth.txt";
    } else {
      emulator_options.recording = Recording();
    }
    emulator_options.faults = faults;
    emulator_ = std::make_unique<TelloEmulator>(io_, emulator_options);
    TelloSettings settings;
    settings.address = "127.0.0.1";
    settings.command_port = port_base;
    settings.state_port = port_base + 1;
    settings.video_port = port_base + 2;
    settings.reply_timeout_s = 0.3;
    link_ = std::make_unique<TelloLink>(io_, settings, flight_control);
    link_->OnTelemetry([this](const TelemetrySample& sample) {
      std::lock_guard lock(mutex_);
      telemetry_.push_back(sample);
    });
    link_->OnVideo([this](std::span<const uint8_t> bytes, Timestamp arrival) {
      std::lock_guard lock(mutex_);
      units_.emplace_back(bytes.begin(), bytes.end());
      decoder_.Feed(bytes, arrival, [this](Frame&&) { ++frames_; });
    });
    emulator_->Start();
    link_->Connect();
    thread_ = std::thread([this] { io_.run(); });
  }

  void TearDown() override {
    if (link_) link_->Disconnect();
    if (emulator_) emulator_->Stop();
    work_.reset();
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }

  size_t Count(const std::vector<TelemetrySample>& v) {
    std::lock_guard lock(mutex_);
    return v.size();
  }

  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_ = boost::asio::make_work_guard(io_);
  std::unique_ptr<TelloEmulator> emulator_;
  std::unique_ptr<TelloLink> link_;
  std::thread thread_;
  std::mutex mutex_;
  std::vector<TelemetrySample> telemetry_;
  std::vector<std::vector<uint8_t>> units_;
  VideoDecoder decoder_{VideoDecoderOptions{.want_bgr = false}};
  std::atomic<int> frames_{0};
};

TEST_F(TelloLinkTest, HandshakesAndDeliversTelemetryAndEveryFrameExactly) {
  Start({}, false, 28889);
  const std::vector<std::string> recorded = RecordedFrames();
  ASSERT_EQ(recorded.size(), 61u);
  ASSERT_TRUE(WaitFor([&] {
    std::lock_guard lock(mutex_);
    return units_.size() >= recorded.size() && telemetry_.size() >= 10;
  }, 20.0));
  EXPECT_TRUE(link_->health().connected);
  {
    std::lock_guard lock(mutex_);
    for (size_t i = 0; i < recorded.size(); ++i) {
      ASSERT_EQ(std::string(units_[i].begin(), units_[i].end()), recorded[i]) << "frame " << i;
    }
    // SI units at the edge: the recording's heights, in metres, come back.
    const TelemetryCsv csv = ReadTelemetryCsv(Recording() / "telemetry.csv");
    for (const TelemetrySample& sample : telemetry_) {
      EXPECT_GT(sample.height_m, 1.0);
      EXPECT_LT(sample.height_m, 1.5);
      EXPECT_EQ(sample.battery_percent, csv.samples.front().battery_percent);
    }
  }
  EXPECT_GE(frames_.load(), static_cast<int>(recorded.size()) - 1);  // the last waits for its successor
  EXPECT_EQ(link_->health().datagrams_malformed, 0u);
}

TEST_F(TelloLinkTest, StreamsAnH264FileWithTelemetryFromItsTrajectory) {
  Start({}, false, 29489, /*from_video_file=*/true);
  const std::vector<std::string> recorded = RecordedFrames();
  ASSERT_TRUE(WaitFor([&] {
    std::lock_guard lock(mutex_);
    return units_.size() >= recorded.size() && telemetry_.size() >= 10;
  }, 20.0));
  std::lock_guard lock(mutex_);
  for (size_t i = 0; i < recorded.size(); ++i) {
    ASSERT_EQ(std::string(units_[i].begin(), units_[i].end()), recorded[i]) << "access unit " << i;
  }
  // The telemetry follows the camera's true path: its heights are the trajectory's.
  const Trajectory truth = ReadTumTrajectory(Recording() / "groundtruth.txt");
  double low = 1e9, high = -1e9;
  for (const StampedPose& pose : truth) {
    low = std::min(low, pose.world_from_cam.translation().z());
    high = std::max(high, pose.world_from_cam.translation().z());
  }
  for (const TelemetrySample& sample : telemetry_) {
    EXPECT_GT(sample.height_m, low - 0.1);  // the body sits a few centimetres from the camera
    EXPECT_LT(sample.height_m, high + 0.1);
  }
}

TEST_F(TelloLinkTest, AnswersCommandsWithTypedResults) {
  Start({}, false, 28989);
  ASSERT_TRUE(WaitFor([&] { return Count(telemetry_) >= 1; }, 5.0));
  const double battery = [&] {
    std::lock_guard lock(mutex_);
    return telemetry_.back().battery_percent;
  }();
  EXPECT_EQ(Await([&](auto done) { link_->Send("battery?", done); }).reply, fmt::format("{:.0f}", battery));
  EXPECT_EQ(Await([&](auto done) { link_->Send("flip x", done); }).status, CommandStatus::kRefused);
  // Flight control is off: nothing is sent.
  EXPECT_EQ(Await([&](auto done) { link_->Takeoff(done); }).status, CommandStatus::kDisabled);
  EXPECT_EQ(link_->Rc(0, 0.5, 0, 0), CommandStatus::kDisabled);
  EXPECT_TRUE(emulator_->stats().flight_commands.empty());
}

TEST_F(TelloLinkTest, FlightCommandsReachTheDroneWhenEnabled) {
  Start({}, true, 29089);
  EXPECT_EQ(Await([&](auto done) { link_->Takeoff(done); }).status, CommandStatus::kOk);
  EXPECT_EQ(link_->Rc(0, 0.5, -1, 0.25), CommandStatus::kOk);
  EXPECT_EQ(Await([&](auto done) { link_->Land(done); }).status, CommandStatus::kOk);
  ASSERT_TRUE(WaitFor([&] { return emulator_->stats().flight_commands.size() >= 3; }, 5.0));
  const auto commands = emulator_->stats().flight_commands;
  EXPECT_EQ(commands[0], "takeoff");
  EXPECT_EQ(commands[1], "rc 0 50 25 -100");
  EXPECT_EQ(commands[2], "land");
}

TEST_F(TelloLinkTest, SurvivesLossDuplicationReorderingAndMalformedState) {
  Start({.loss_percent = 10, .duplicate_percent = 10, .reorder_percent = 10, .malformed_per_s = 5}, false, 29189);
  ASSERT_TRUE(WaitFor([&] { return Count(telemetry_) >= 30 && frames_.load() >= 60; }, 30.0));
  const LinkHealth health = link_->health();
  EXPECT_TRUE(health.connected);
  EXPECT_GT(health.datagrams_malformed, 0u);
  std::lock_guard lock(mutex_);
  EXPECT_GE(decoder_.stats().frames_decoded, 60u);  // the decoder keeps recovering
  EXPECT_GT(decoder_.stats().frames_dropped + decoder_.stats().decode_errors, 0u);  // losses did hurt
}

TEST_F(TelloLinkTest, ReportsASilentGapAndReconnects) {
  Start({.silent_from_s = 1.0, .silent_for_s = 3.0}, false, 29289);
  ASSERT_TRUE(WaitFor([&] { return link_->health().connected; }, 5.0));
  ASSERT_TRUE(WaitFor([&] { return !link_->health().connected; }, 5.0));
  ASSERT_TRUE(WaitFor([&] { return link_->health().connected; }, 8.0));
  EXPECT_GE(link_->health().reconnects, 1u);
}

TEST_F(TelloLinkTest, DropsDatagramsFromOtherAddresses) {
  Start({}, false, 29389);
  ASSERT_TRUE(WaitFor([&] { return Count(telemetry_) >= 2; }, 5.0));
  boost::asio::io_context other;
  boost::asio::ip::udp::socket intruder(other, {boost::asio::ip::make_address("127.0.0.2"), 0});
  const std::string fake = "pitch:0;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;h:900;bat:1;\r\n";
  for (int i = 0; i < 5; ++i) intruder.send_to(boost::asio::buffer(fake), {boost::asio::ip::make_address("127.0.0.1"), 29390});
  ASSERT_TRUE(WaitFor([&] { return link_->health().datagrams_foreign >= 5; }, 5.0));
  std::lock_guard lock(mutex_);
  for (const TelemetrySample& sample : telemetry_) EXPECT_LT(sample.height_m, 5.0);
}

}  // namespace
}  // namespace amaius
