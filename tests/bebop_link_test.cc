// The Bebop link against the Bebop emulator over real sockets (loopback addresses; the emulator
// listens on 127.0.0.1 as the drone would on 192.168.42.1): discovery, navdata in SI units and
// amaius frames, RTP video decoded frame for frame, acknowledged commands, and the faults.
#include "drivers/bebop/bebop_link.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <future>
#include <mutex>
#include <thread>

#include "core/settings.h"
#include "core/telemetry_csv.h"
#include "drivers/recording/recording.h"
#include "drivers/video/frame_checksum.h"
#include "drivers/video/video_decoder.h"
#include "sim/bebop_emulator.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "tests/link_test_util.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

// A 2-second simulated Bebop survey (856x480, 5 Hz navdata), rendered once per test process.
const fs::path& Recording() {
  static const ProcessTempFolder folder("amaius_bebop_link_recording_");
  static const bool rendered = [] {
    const Scene scene =
        LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/narrow_passage.yaml");
    const CameraProfile camera =
        LoadCameraProfile(ResolveCameraProfilePath("bebop2", DefaultConfigDir()));
    RenderSurvey(scene, camera, {.drone = Drone::kBebop, .duration_s = 2}, folder.path());
    return true;
  }();
  (void)rendered;
  return folder.path();
}

std::vector<uint64_t> Checksums(const std::vector<std::vector<uint8_t>>& units) {
  VideoDecoder decoder{VideoDecoderOptions{.want_bgr = false}};
  std::vector<uint64_t> sums;
  const auto sink = [&](Frame&& frame) { sums.push_back(GrayChecksum(frame.gray)); };
  for (const auto& unit : units) {
    decoder.Feed(unit, Timestamp{0}, sink);
    decoder.EndOfAccessUnit(sink);
  }
  decoder.Flush(sink);
  return sums;
}

class BebopLinkTest : public ::testing::Test {
 protected:
  void Start(const EmulatorFaults& faults, bool flight_control, int port_base,
             double lost_after_s = 5.0) {
    BebopEmulatorOptions emulator_options;
    emulator_options.discovery_port = port_base;
    emulator_options.c2d_port = port_base + 1;
    emulator_options.stream_port = port_base + 2;
    emulator_options.control_port = port_base + 3;
    emulator_options.recording = Recording();
    emulator_options.faults = faults;
    emulator_ = std::make_unique<BebopEmulator>(io_, emulator_options);
    settings_.address = "127.0.0.1";
    settings_.discovery_port = port_base;
    settings_.d2c_port = port_base + 4;
    settings_.stream_port = port_base + 5;
    settings_.control_port = port_base + 6;
    settings_.lost_after_s = lost_after_s;
    link_ = std::make_unique<BebopLink>(io_, settings_, flight_control);
    link_->OnTelemetry([this](const TelemetrySample& sample) {
      std::lock_guard lock(mutex_);
      telemetry_.push_back(sample);
    });
    link_->OnVideo([this](std::span<const uint8_t> bytes, Timestamp) {
      std::lock_guard lock(mutex_);
      units_.emplace_back(bytes.begin(), bytes.end());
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

  size_t TelemetryCount() {
    std::lock_guard lock(mutex_);
    return telemetry_.size();
  }
  size_t UnitCount() {
    std::lock_guard lock(mutex_);
    return units_.size();
  }

  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_ =
      boost::asio::make_work_guard(io_);
  BebopSettings settings_;
  std::unique_ptr<BebopEmulator> emulator_;
  std::unique_ptr<BebopLink> link_;
  std::thread thread_;
  std::mutex mutex_;
  std::vector<TelemetrySample> telemetry_;
  std::vector<std::vector<uint8_t>> units_;
};

TEST_F(BebopLinkTest, HandshakesAndDeliversNavdataAndEveryFrame) {
  Start({}, false, 31000);
  std::vector<std::vector<uint8_t>> recorded;
  for (const RecordedUnit& unit : ReadRecording(Recording()).video) recorded.push_back(unit.bytes);
  ASSERT_EQ(recorded.size(), 61u);
  ASSERT_TRUE(
      WaitFor([&] { return UnitCount() >= recorded.size() && TelemetryCount() >= 5; }, 20.0));
  const LinkHealth health = link_->health();
  EXPECT_TRUE(health.connected);
  EXPECT_EQ(health.datagrams_malformed, 0u);
  EXPECT_EQ(health.video_units_dropped, 0u);
  std::vector<std::vector<uint8_t>> received;
  {
    std::lock_guard lock(mutex_);
    received.assign(units_.begin(), units_.begin() + static_cast<long>(recorded.size()));
  }
  // Frame for frame: the same pictures decoded from what RTP carried as from the recording.
  const std::vector<uint64_t> expected = Checksums(recorded);
  ASSERT_EQ(expected.size(), recorded.size());
  EXPECT_EQ(Checksums(received), expected);

  // Navdata in SI units and amaius frames: each sample is a row of the recording (floats on the
  // wire).
  const TelemetryCsv csv = ReadTelemetryCsv(Recording() / "telemetry.csv");
  std::lock_guard lock(mutex_);
  for (const TelemetrySample& sample : telemetry_) {
    const bool matches =
        std::any_of(csv.samples.begin(), csv.samples.end(), [&](const TelemetrySample& row) {
          return std::abs(row.height_m - sample.height_m) < 1e-9 &&
                 std::abs(row.velocity_forward_m_s - sample.velocity_forward_m_s) < 1e-5 &&
                 std::abs(row.velocity_left_m_s - sample.velocity_left_m_s) < 1e-5 &&
                 std::abs(row.velocity_up_m_s - sample.velocity_up_m_s) < 1e-5 &&
                 std::abs(row.pitch_rad - sample.pitch_rad) < 1e-6 &&
                 std::abs(std::remainder(row.yaw_rad - sample.yaw_rad, 2 * M_PI)) < 1e-6;
        });
    EXPECT_TRUE(matches) << "height " << sample.height_m << " yaw " << sample.yaw_rad;
    EXPECT_GT(sample.height_m, 1.0);
    EXPECT_FALSE(sample.range_m);
  }
  EXPECT_EQ(telemetry_.back().battery_percent, csv.samples.front().battery_percent);
  const BebopEmulatorStats stats = emulator_->stats();
  for (const char* name : {"Common.CurrentDate", "Common.CurrentTime", "Settings.AllSettings",
                           "Common.AllStates", "MediaStreaming.VideoEnable"}) {
    EXPECT_NE(std::find(stats.commands.begin(), stats.commands.end(), name), stats.commands.end())
        << name;
  }
  EXPECT_GT(stats.acks_received, 0u);  // our acknowledgements of its events
  EXPECT_TRUE(stats.video_enabled);
  // RTCP receiver reports tell the drone its video arrives whole.
  EXPECT_GE(stats.receiver_reports, 1u);
  EXPECT_EQ(stats.last_report.cumulative_lost, 0);
  EXPECT_GT(stats.last_report.extended_highest_sequence, 0u);
}

TEST_F(BebopLinkTest, StaysPassiveWithoutFlightControl) {
  Start({}, false, 31100);
  ASSERT_TRUE(WaitFor([&] { return TelemetryCount() >= 2; }, 5.0));
  EXPECT_EQ(Await([&](auto done) { link_->SendAcked(BebopCommand::kFlatTrim, {}, done); }).status,
            CommandStatus::kOk);
  EXPECT_EQ(Await([&](auto done) { link_->Takeoff(done); }).status, CommandStatus::kDisabled);
  EXPECT_EQ(Await([&](auto done) { link_->Emergency(done); }).status, CommandStatus::kDisabled);
  EXPECT_EQ(link_->Rc(0, 0.5, 0, 0), CommandStatus::kDisabled);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(emulator_->stats().flight_commands.empty());  // not even a PCMD
}

TEST_F(BebopLinkTest, FlightCommandsReachTheDroneWhenEnabled) {
  Start({}, true, 31200);
  ASSERT_TRUE(WaitFor([&] { return TelemetryCount() >= 1; }, 5.0));
  EXPECT_EQ(Await([&](auto done) { link_->Takeoff(done); }).status, CommandStatus::kOk);
  EXPECT_EQ(link_->Rc(0, 0.5, -1, 0.25), CommandStatus::kOk);
  ASSERT_TRUE(WaitFor(
      [&] {
        const auto commands = emulator_->stats().flight_commands;
        return std::find(commands.begin(), commands.end(), "PCMD 1 0 50 -100 25") != commands.end();
      },
      5.0));
  ASSERT_TRUE(WaitFor(
      [&] {
        std::lock_guard lock(mutex_);
        return telemetry_.back().flying_state == FlyingState::kHovering;
      },
      5.0));
  EXPECT_EQ(Await([&](auto done) { link_->Land(done); }).status, CommandStatus::kOk);
  EXPECT_EQ(Await([&](auto done) { link_->Emergency(done); }).status, CommandStatus::kOk);
  const auto commands = emulator_->stats().flight_commands;
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "Piloting.TakeOff"), 1);
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "Piloting.Landing"), 1);
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "Piloting.Emergency"), 1);
}

TEST_F(BebopLinkTest, SurvivesLossDuplicationReorderingAndGarbage) {
  Start({.loss_percent = 10, .duplicate_percent = 10, .reorder_percent = 10, .malformed_per_s = 5},
        false, 31300);
  ASSERT_TRUE(WaitFor([&] { return TelemetryCount() >= 20 && UnitCount() >= 60; }, 30.0));
  // Acknowledged commands get through by their retries.
  EXPECT_EQ(Await([&](auto done) { link_->SendAcked(BebopCommand::kFlatTrim, {}, done); }).status,
            CommandStatus::kOk);
  const LinkHealth health = link_->health();
  EXPECT_TRUE(health.connected);
  EXPECT_GT(health.datagrams_malformed, 0u);
  EXPECT_GT(health.video_units_dropped, 0u);  // losses did hurt ...
  // RTCP reports keep coming. (Their cumulative loss is RFC 3550's expected minus received, and
  // duplicates count as received: with as many copies as losses it hovers near zero, so the
  // loss counts are checked in the unit tests, not here.)
  ASSERT_TRUE(WaitFor([&] { return emulator_->stats().receiver_reports >= 2; }, 5.0));
  EXPECT_GT(emulator_->stats().last_report.extended_highest_sequence, 100u);
  const RtpStats video = link_->video_stats();
  EXPECT_GT(video.reordered, 0u);  // put back in order ...
  EXPECT_GT(video.late, 0u);       // ... duplicates dropped
  std::vector<std::vector<uint8_t>> received;
  {
    std::lock_guard lock(mutex_);
    received = units_;
  }
  // The decoder carries on through the damage: a keyframe cut by a loss costs the frames up to
  // the next whole one (every 30 frames), so at 10 % packet loss a good part still decodes.
  EXPECT_GT(video.units, 0u);
  EXPECT_GT(Checksums(received).size(), received.size() / 5);
}

TEST_F(BebopLinkTest, ReportsASilentGapAndReconnects) {
  Start({.silent_from_s = 1.0, .silent_for_s = 3.0}, false, 31400, /*lost_after_s=*/1.0);
  ASSERT_TRUE(WaitFor([&] { return link_->health().connected; }, 5.0));
  ASSERT_TRUE(WaitFor([&] { return !link_->health().connected; }, 5.0));
  const size_t units_in_gap = UnitCount();
  ASSERT_TRUE(WaitFor([&] { return link_->health().connected; }, 8.0));
  EXPECT_GE(link_->health().reconnects, 1u);
  EXPECT_TRUE(WaitFor([&] { return UnitCount() > units_in_gap + 10; }, 5.0));  // video resumed
}

TEST_F(BebopLinkTest, WaitsForADroneThatIsNotThereYet) {
  BebopSettings settings;
  settings.address = "127.0.0.1";
  settings.discovery_port = 31500;  // nothing listens there
  settings.d2c_port = 31504;
  settings.stream_port = 31505;
  link_ = std::make_unique<BebopLink>(io_, settings, false);
  link_->Connect();
  thread_ = std::thread([this] { io_.run(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_FALSE(link_->health().connected);
  EXPECT_EQ(Await([&](auto done) { link_->SendAcked(BebopCommand::kFlatTrim, {}, done); }).status,
            CommandStatus::kNotConnected);
  BebopEmulatorOptions options;
  options.discovery_port = 31500;
  options.c2d_port = 31501;
  options.stream_port = 31502;
  options.control_port = 31503;
  emulator_ = std::make_unique<BebopEmulator>(io_, options);
  emulator_->Start();
  EXPECT_TRUE(WaitFor([&] { return link_->health().connected; }, 5.0));
}

TEST_F(BebopLinkTest, DropsDatagramsFromOtherAddresses) {
  Start({}, false, 31600);
  ASSERT_TRUE(WaitFor([&] { return TelemetryCount() >= 2; }, 5.0));
  boost::asio::io_context other;
  boost::asio::ip::udp::socket intruder(other, {boost::asio::ip::make_address("127.0.0.2"), 0});
  std::vector<uint8_t> fake;
  AppendFrame(fake, FrameType::kData, bebop_buffer::kNavdata, 200,
              EncodeCommand(BebopCommand::kAltitudeChanged, {900.0}));
  for (int i = 0; i < 5; ++i) {
    intruder.send_to(boost::asio::buffer(fake),
                     {boost::asio::ip::make_address("127.0.0.1"), 31604});
    intruder.send_to(boost::asio::buffer(fake),
                     {boost::asio::ip::make_address("127.0.0.1"), 31605});  // the video port too
  }
  ASSERT_TRUE(WaitFor([&] { return link_->health().datagrams_foreign >= 10; }, 5.0));
  std::lock_guard lock(mutex_);
  for (const TelemetrySample& sample : telemetry_) EXPECT_LT(sample.height_m, 5.0);
}

}  // namespace
}  // namespace amaius
