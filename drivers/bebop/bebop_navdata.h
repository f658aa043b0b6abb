// The Bebop's navdata in its own frames and its conversion to a TelemetrySample.
// Wire frames: SpeedChanged is the velocity in the world NED frame (north, east, down; m/s);
// AttitudeChanged is roll, pitch, yaw in the aviation convention (NED world, forward-right-down
// body: pitch positive nose up, yaw clockwise from north; rad). In amaius frames (z up, body x
// forward, y left) that is yaw = -yaw_ned, pitch = -pitch_ned, roll = roll_ned.
#pragma once

#include "core/telemetry.h"
#include "drivers/bebop/arcommands.h"

namespace amaius {

struct BebopNavdata {
  double speed_north_m_s = 0, speed_east_m_s = 0, speed_down_m_s = 0;
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;  // NED convention
  double altitude_m = 0;                            // above take-off
  int battery_percent = 0;
  int flying_state = 0;  // FlyingStateChanged's enum
};

FlyingState ToFlyingState(int bebop_flying_state);
int ToBebopFlyingState(FlyingState state);

TelemetrySample ToTelemetry(const BebopNavdata& navdata, Timestamp arrival);
BebopNavdata ToBebopNavdata(const TelemetrySample& sample);

// Updates navdata from a decoded state command; false when the command is not navdata.
bool ApplyNavdata(const ArCommand& command, BebopNavdata& navdata);

}  // namespace amaius
