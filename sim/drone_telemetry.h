// Telemetry as a drone reports a flight: a Tello's 10 Hz state (integer dm/s, degrees, cm)
// or a Bebop 2's 5 Hz navdata (float m/s and rad), with sensor noise, bias and stamp jitter.
#pragma once

#include <cstdint>
#include <vector>

#include "core/telemetry.h"
#include "sim/flight.h"

namespace amaius {

enum class Drone { kTello, kBebop };

struct TelemetryNoise {
  double velocity_sigma_m_s = 0.03;
  double velocity_bias_m_s = 0.01;  // standard deviation of a constant horizontal bias
  double attitude_sigma_rad = 0.005;
  double height_sigma_m = 0.01;
  double stamp_jitter_s = 0.004;  // mean extra delay of a datagram
};

double TelemetryRateHz(Drone drone);

std::vector<TelemetrySample> SimulateTelemetry(const Flight& flight, Drone drone,
                                               const TelemetryNoise& noise, double duration_s,
                                               uint64_t seed);

}  // namespace amaius
