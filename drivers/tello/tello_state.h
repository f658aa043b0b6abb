// The Tello SDK 1.3 / 2.0 state string ("key:value;" pairs, about 10 Hz on UDP 8890) and its
// conversion to a TelemetrySample. Wire units: degrees (integer), velocities in dm/s by default
// (the unit is a setting: undocumented by the vendor), cm for h and tof, 0.001 g for agx..agz.
// Wire frames: attitude in the aviation convention (pitch positive nose up, roll positive right
// side down, yaw positive clockwise from above); velocities vgx forward, vgy right, vgz down.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/telemetry.h"

namespace amaius {

struct TelloState {
  int pitch_deg = 0, roll_deg = 0, yaw_deg = 0;
  int vgx = 0, vgy = 0, vgz = 0;  // in the velocity unit
  int templ_c = 0, temph_c = 0;
  int tof_cm = 0;
  int h_cm = 0;
  int battery_percent = 0;
  double baro_m = 0;
  int motor_time_s = 0;
  double agx_mg = 0, agy_mg = 0, agz_mg = 0;
  std::optional<int> mission_pad;  // SDK 2.0 "mid"; -1 when no pad is seen
};

enum class TelloVelocityUnit { kDecimetresPerSecond, kCentimetresPerSecond };

struct TelloParseResult {
  std::optional<TelloState> state;
  std::string error;  // why it was rejected, when state is empty
};

// Tolerant: spaces, a trailing "\r\n", unknown keys and a missing SDK 2.0 prefix are fine;
// a datagram without the core keys (attitude, velocity, height, battery) is rejected.
TelloParseResult ParseTelloState(std::string_view datagram);

// The exact string a Tello sends for state (SDK 2.0 layout when mission_pad is set).
std::string FormatTelloState(const TelloState& state);

// Time-of-flight above this is "out of range" (the Tello reports 6553).
constexpr int kTelloTofOutOfRangeCm = 6000;

TelemetrySample ToTelemetry(const TelloState& state, Timestamp arrival, TelloVelocityUnit unit);
// The state a Tello would send for a sample: rounded as its firmware does.
TelloState ToTelloState(const TelemetrySample& sample, TelloVelocityUnit unit);

}  // namespace amaius
