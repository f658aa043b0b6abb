// Telemetry as a drone reports a flight: a Tello's 10 Hz state (integer dm/s, degrees, cm)
// or a Bebop 2's 5 Hz navdata (float m/s and rad), with sensor noise, bias and stamp jitter.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/settings.h"
#include "core/telemetry.h"
#include "sim/flight.h"

namespace amaius {

enum class Drone { kTello, kBebop };

// Defaults and meanings: SimSettings (config/amaius.yaml, sim section).
struct TelemetryNoise {
  double velocity_sigma_m_s = SimSettings{}.velocity_noise_m_s;
  double velocity_bias_m_s = SimSettings{}.velocity_bias_m_s;  // std. dev. of a constant horizontal bias
  double attitude_sigma_rad = SimSettings{}.attitude_noise_rad;
  double height_sigma_m = SimSettings{}.height_noise_m;
  double stamp_jitter_s = SimSettings{}.stamp_jitter_s;  // mean extra delay of a datagram

  static TelemetryNoise From(const SimSettings& sim) {
    return {sim.velocity_noise_m_s, sim.velocity_bias_m_s, sim.attitude_noise_rad, sim.height_noise_m,
            sim.stamp_jitter_s};
  }
};

double TelemetryRateHz(Drone drone);

std::vector<TelemetrySample> SimulateTelemetry(const Flight& flight, Drone drone,
                                               const TelemetryNoise& noise, double duration_s,
                                               uint64_t seed);
// The same for any motion: state_at(t_s) for t_s in [0, duration_s].
std::vector<TelemetrySample> SimulateTelemetry(const std::function<BodyState(double)>& state_at, Drone drone,
                                               const TelemetryNoise& noise, double duration_s,
                                               uint64_t seed);

}  // namespace amaius
