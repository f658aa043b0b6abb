// One telemetry sample of a drone, in SI units and amaius frames whatever the drone sent.
//
// Frames: velocity is in the gravity-aligned body-yaw frame (x forward along the drone's
// heading, y left, z up). Attitude is world_from_body as yaw (about world z, counter-clockwise
// from above), then pitch (about the body's y, positive nose down), then roll (about the body's
// x, positive right side down): R = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include <cstdint>
#include <optional>

#include "core/time.h"

namespace amaius {

enum class FlyingState : uint8_t { kUnknown, kLanded, kTakingOff, kHovering, kFlying, kLanding, kEmergency };

struct TelemetrySample {
  Timestamp t{0};  // arrival time
  double velocity_forward_m_s = 0, velocity_left_m_s = 0, velocity_up_m_s = 0;
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  double height_m = 0;               // above take-off
  std::optional<double> range_m;     // time-of-flight distance to the floor, when measured
  double battery_percent = 0;
  FlyingState flying_state = FlyingState::kUnknown;
};

}  // namespace amaius
