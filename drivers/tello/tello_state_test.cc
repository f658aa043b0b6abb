#include "drivers/tello/tello_state.h"

#include <gtest/gtest.h>

#include <cmath>

namespace amaius {
namespace {

// A real SDK 2.0 datagram (docs/PROTOCOLS.md).
constexpr const char* kRealSdk20 =
    "mid:-1;x:-100;y:-100;z:-100;mpry:-1,-1,-1;pitch:0;roll:-1;yaw:21;vgx:0;vgy:0;vgz:0;"
    "templ:62;temph:65;tof:10;h:0;bat:87;baro:94.48;time:50;agx:-10.00;agy:16.00;agz:-999.00;\r\n";

TEST(TelloState, ParsesARealSdk20Datagram) {
  const auto result = ParseTelloState(kRealSdk20);
  ASSERT_TRUE(result.state) << result.error;
  const TelloState& s = *result.state;
  EXPECT_EQ(s.mission_pad, -1);
  EXPECT_EQ(s.roll_deg, -1);
  EXPECT_EQ(s.yaw_deg, 21);
  EXPECT_EQ(s.tof_cm, 10);
  EXPECT_EQ(s.battery_percent, 87);
  EXPECT_DOUBLE_EQ(s.baro_m, 94.48);
  EXPECT_EQ(s.motor_time_s, 50);
  EXPECT_DOUBLE_EQ(s.agz_mg, -999.0);
}

TEST(TelloState, ParsesSdk13WithoutThePrefixAndWithStraySpaces) {
  const auto result = ParseTelloState(
      "pitch: 3;roll:-2; yaw:-90 ;vgx:5;vgy:-1;vgz:2;templ:60;temph:63;tof:6553;h:120;bat:55;"
      "baro:12.30; time:20;agx:1.00;agy:2.00;agz:-1000.00;\r\n");
  ASSERT_TRUE(result.state) << result.error;
  EXPECT_FALSE(result.state->mission_pad);
  EXPECT_EQ(result.state->pitch_deg, 3);
  EXPECT_EQ(result.state->yaw_deg, -90);
  EXPECT_EQ(result.state->h_cm, 120);
}

TEST(TelloState, RejectsWhatIsNotAState) {
  EXPECT_FALSE(ParseTelloState("ok").state);
  EXPECT_FALSE(ParseTelloState("").state);
  EXPECT_EQ(ParseTelloState("pitch:x;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;h:0;bat:1;").error,
            "'pitch' is not a number: 'x'");
  EXPECT_EQ(ParseTelloState("pitch:0;roll:0;yaw:0;vgx:0;vgy:0;h:0;bat:1;").error, "no 'vgz'");
  EXPECT_FALSE(ParseTelloState(std::string(5000, ';')).state);
}

TEST(TelloState, FormatsWhatItParses) {
  const auto result = ParseTelloState(kRealSdk20);
  ASSERT_TRUE(result.state);
  EXPECT_EQ(FormatTelloState(*result.state), kRealSdk20);
}

TEST(TelloState, ConvertsUnitsAndFramesAtTheEdge) {
  TelloState state;
  state.vgx = 7;   // forward, dm/s
  state.vgy = 2;   // right
  state.vgz = -3;  // down: negative is climbing
  state.pitch_deg = 10;  // nose up
  state.roll_deg = -5;
  state.yaw_deg = 90;    // clockwise from above
  state.h_cm = 153;
  state.tof_cm = 160;
  state.battery_percent = 80;
  const TelemetrySample sample = ToTelemetry(state, Timestamp{42}, TelloVelocityUnit::kDecimetresPerSecond);
  EXPECT_DOUBLE_EQ(sample.velocity_forward_m_s, 0.7);
  EXPECT_DOUBLE_EQ(sample.velocity_left_m_s, -0.2);
  EXPECT_DOUBLE_EQ(sample.velocity_up_m_s, 0.3);
  EXPECT_NEAR(sample.pitch_rad, -10 * M_PI / 180, 1e-12);  // ours: positive nose down
  EXPECT_NEAR(sample.yaw_rad, -M_PI / 2, 1e-12);           // ours: counter-clockwise
  EXPECT_DOUBLE_EQ(sample.height_m, 1.53);
  ASSERT_TRUE(sample.range_m);
  EXPECT_DOUBLE_EQ(*sample.range_m, 1.6);
  EXPECT_EQ(sample.t, Timestamp{42});
  // And back, exactly.
  const TelloState again = ToTelloState(sample, TelloVelocityUnit::kDecimetresPerSecond);
  EXPECT_EQ(again.vgx, 7);
  EXPECT_EQ(again.vgy, 2);
  EXPECT_EQ(again.vgz, -3);
  EXPECT_EQ(again.pitch_deg, 10);
  EXPECT_EQ(again.yaw_deg, 90);
  EXPECT_EQ(again.h_cm, 153);
}

TEST(TelloState, OutOfRangeTimeOfFlightHasNoRange) {
  TelloState state;
  state.tof_cm = 6553;
  EXPECT_FALSE(ToTelemetry(state, Timestamp{0}, TelloVelocityUnit::kDecimetresPerSecond).range_m);
}

}  // namespace
}  // namespace amaius
