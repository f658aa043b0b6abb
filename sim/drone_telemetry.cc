#include "sim/drone_telemetry.h"

#include <cmath>
#include <random>

#include "drivers/tello/tello_state.h"

namespace amaius {

double TelemetryRateHz(Drone drone) { return drone == Drone::kTello ? 10.0 : 5.0; }

std::vector<TelemetrySample> SimulateTelemetry(const Flight& flight, Drone drone,
                                               const TelemetryNoise& noise, double duration_s,
                                               uint64_t seed) {
  return SimulateTelemetry([&](double t_s) { return flight.At(t_s); }, drone, noise, duration_s, seed);
}

std::vector<TelemetrySample> SimulateTelemetry(const std::function<BodyState(double)>& state_at, Drone drone,
                                               const TelemetryNoise& noise, double duration_s,
                                               uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 17);
  std::normal_distribution<double> normal(0, 1);
  std::exponential_distribution<double> delay(noise.stamp_jitter_s > 0 ? 1.0 / noise.stamp_jitter_s : 1e9);
  const Eigen::Vector3d bias = noise.velocity_bias_m_s * Eigen::Vector3d(normal(rng), normal(rng), 0);
  std::vector<TelemetrySample> samples;
  const double period_s = 1.0 / TelemetryRateHz(drone);
  for (int k = 0; k * period_s <= duration_s; ++k) {
    const double t_s = k * period_s;
    const BodyState body = state_at(t_s);
    const Eigen::Matrix3d yaw_frame = Eigen::AngleAxisd(body.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d v = yaw_frame.transpose() * body.velocity_world_m_s + bias;
    TelemetrySample sample;
    sample.t = FromSeconds(t_s + delay(rng));
    sample.velocity_forward_m_s = v.x() + noise.velocity_sigma_m_s * normal(rng);
    sample.velocity_left_m_s = v.y() + noise.velocity_sigma_m_s * normal(rng);
    sample.velocity_up_m_s = v.z() + noise.velocity_sigma_m_s * normal(rng);
    sample.roll_rad = body.roll_rad + noise.attitude_sigma_rad * normal(rng);
    sample.pitch_rad = body.pitch_rad + noise.attitude_sigma_rad * normal(rng);
    sample.yaw_rad = body.yaw_rad + noise.attitude_sigma_rad * normal(rng);
    const double height = body.world_from_body.translation().z();
    sample.height_m = height + noise.height_sigma_m * normal(rng);
    sample.battery_percent = std::round(92.0 - 20.0 * t_s / std::max(duration_s, 600.0));
    sample.flying_state = FlyingState::kFlying;
    if (drone == Drone::kTello) {
      // The time-of-flight sensor looks down the body's z axis at the floor.
      const double cos_tilt = body.world_from_body.linear()(2, 2);
      sample.range_m = height / std::max(cos_tilt, 0.5) + noise.height_sigma_m * normal(rng);
      sample = ToTelemetry(ToTelloState(sample, TelloVelocityUnit::kDecimetresPerSecond), sample.t,
                           TelloVelocityUnit::kDecimetresPerSecond);
    } else {
      // ARSDK3 sends single-precision floats.
      for (double* value : {&sample.velocity_forward_m_s, &sample.velocity_left_m_s, &sample.velocity_up_m_s,
                            &sample.roll_rad, &sample.pitch_rad, &sample.yaw_rad}) {
        *value = static_cast<float>(*value);
      }
    }
    samples.push_back(sample);
  }
  return samples;
}

}  // namespace amaius
