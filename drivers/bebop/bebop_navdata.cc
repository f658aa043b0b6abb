#include "drivers/bebop/bebop_navdata.h"

#include <cmath>

namespace amaius {

FlyingState ToFlyingState(int bebop_flying_state) {
  switch (bebop_flying_state) {
    case 0:
      return FlyingState::kLanded;
    case 1:  // takingoff
    case 6:  // usertakeoff
    case 7:
      return FlyingState::kTakingOff;  // motor_ramping
    case 2:
      return FlyingState::kHovering;
    case 3:
      return FlyingState::kFlying;
    case 4:  // landing
    case 8:
      return FlyingState::kLanding;  // emergency_landing
    case 5:
      return FlyingState::kEmergency;
    default:
      return FlyingState::kUnknown;
  }
}

int ToBebopFlyingState(FlyingState state) {
  switch (state) {
    case FlyingState::kTakingOff:
      return 1;
    case FlyingState::kHovering:
      return 2;
    case FlyingState::kFlying:
      return 3;
    case FlyingState::kLanding:
      return 4;
    case FlyingState::kEmergency:
      return 5;
    case FlyingState::kLanded:
    case FlyingState::kUnknown:
      return 0;
  }
  return 0;
}

TelemetrySample ToTelemetry(const BebopNavdata& navdata, Timestamp arrival) {
  TelemetrySample sample;
  sample.t = arrival;
  const double c = std::cos(navdata.yaw_rad), s = std::sin(navdata.yaw_rad);
  sample.velocity_forward_m_s = c * navdata.speed_north_m_s + s * navdata.speed_east_m_s;
  sample.velocity_left_m_s = s * navdata.speed_north_m_s - c * navdata.speed_east_m_s;
  sample.velocity_up_m_s = -navdata.speed_down_m_s;
  sample.roll_rad = navdata.roll_rad;
  sample.pitch_rad = -navdata.pitch_rad;
  sample.yaw_rad = -navdata.yaw_rad;
  sample.height_m = navdata.altitude_m;
  sample.battery_percent = navdata.battery_percent;
  sample.flying_state = ToFlyingState(navdata.flying_state);
  return sample;
}

BebopNavdata ToBebopNavdata(const TelemetrySample& sample) {
  BebopNavdata navdata;
  navdata.roll_rad = sample.roll_rad;
  navdata.pitch_rad = -sample.pitch_rad;
  navdata.yaw_rad = std::remainder(-sample.yaw_rad, 2 * M_PI);
  const double c = std::cos(navdata.yaw_rad), s = std::sin(navdata.yaw_rad);
  navdata.speed_north_m_s = c * sample.velocity_forward_m_s + s * sample.velocity_left_m_s;
  navdata.speed_east_m_s = s * sample.velocity_forward_m_s - c * sample.velocity_left_m_s;
  navdata.speed_down_m_s = -sample.velocity_up_m_s;
  navdata.altitude_m = sample.height_m;
  navdata.battery_percent = static_cast<int>(std::lround(sample.battery_percent));
  navdata.flying_state = ToBebopFlyingState(sample.flying_state);
  return navdata;
}

bool ApplyNavdata(const ArCommand& command, BebopNavdata& navdata) {
  switch (command.command) {
    case BebopCommand::kSpeedChanged:
      navdata.speed_north_m_s = command.Real(0);
      navdata.speed_east_m_s = command.Real(1);
      navdata.speed_down_m_s = command.Real(2);
      return true;
    case BebopCommand::kAttitudeChanged:
      navdata.roll_rad = command.Real(0);
      navdata.pitch_rad = command.Real(1);
      navdata.yaw_rad = command.Real(2);
      return true;
    case BebopCommand::kAltitudeChanged:
      navdata.altitude_m = command.Real(0);
      return true;
    case BebopCommand::kBatteryStateChanged:
      navdata.battery_percent = static_cast<int>(command.Int(0));
      return true;
    case BebopCommand::kFlyingStateChanged:
      navdata.flying_state = static_cast<int>(command.Int(0));
      return true;
    default:
      return false;
  }
}

}  // namespace amaius
