// An emulated flight's telemetry on the video's clock: a sample is reported from its stamp on,
// never before it, and the next one is due at its own stamp, loop after loop.
#include "sim/emulated_flight.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "drivers/recording/recording.h"

namespace amaius {
namespace {

class EmulatedFlightTest : public ::testing::Test {
 protected:
  // Ten frames at 30 fps (a loop of 1/3 s) and samples at 0.05, 0.15 and 0.25 s, their heights
  // 1, 2 and 3 m; the recording's clock starts at 100 s.
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / "amaius_emulated_flight_test";
    std::filesystem::remove_all(dir_);
    RecordingWriter writer(dir_);
    const std::vector<uint8_t> unit = {0, 0, 0, 1, 0x65, 0x88};
    for (int i = 0; i < 10; ++i) writer.AddVideo(unit, FromSeconds(100 + i / 30.0));
    for (int i = 0; i < 3; ++i) {
      TelemetrySample sample;
      sample.t = FromSeconds(100.05 + 0.1 * i);
      sample.height_m = i + 1;
      writer.AddTelemetry(sample);
    }
    writer.Close({});
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(EmulatedFlightTest, ReportsEachSampleFromItsStampOnNeverAhead) {
  const EmulatedFlight flight(dir_);
  EXPECT_DOUBLE_EQ(flight.SampleAt(-1).height_m, 1);    // before the flight: where it starts
  EXPECT_DOUBLE_EQ(flight.SampleAt(0.01).height_m, 1);  // before the first sample
  EXPECT_DOUBLE_EQ(flight.SampleAt(0.149).height_m, 1);
  EXPECT_DOUBLE_EQ(flight.SampleAt(0.151).height_m, 2);
  EXPECT_DOUBLE_EQ(flight.SampleAt(0.30).height_m, 3);
  // The second loop starts at 1/3 s: before its first sample, the last one still holds.
  EXPECT_DOUBLE_EQ(flight.SampleAt(0.34).height_m, 3);
  EXPECT_DOUBLE_EQ(flight.SampleAt(0.40).height_m, 1);
}

TEST_F(EmulatedFlightTest, TheNextSampleIsDueAtItsStampLoopAfterLoop) {
  const EmulatedFlight flight(dir_);
  EXPECT_NEAR(*flight.NextSampleDue(-1), 0.05, 1e-9);
  EXPECT_NEAR(*flight.NextSampleDue(0.05), 0.15, 1e-9);
  EXPECT_NEAR(*flight.NextSampleDue(0.2), 0.25, 1e-9);
  EXPECT_NEAR(*flight.NextSampleDue(0.25), 1 / 3.0 + 0.05, 1e-9);
  EXPECT_NEAR(*flight.NextSampleDue(1 / 3.0 + 0.06), 1 / 3.0 + 0.15, 1e-9);
  EXPECT_FALSE(EmulatedFlight().NextSampleDue(0));
}

}  // namespace
}  // namespace amaius
