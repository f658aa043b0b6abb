#include "sim/flight.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

namespace amaius {
namespace {

constexpr double kGravity = 9.81;

double WrapAngle(double angle) { return std::remainder(angle, 2 * M_PI); }

}  // namespace

Flight::Flight(std::vector<Waypoint> waypoints, const Wobble& wobble, uint64_t seed) {
  if (waypoints.empty()) throw std::invalid_argument("a flight needs a waypoint");
  double t = 0;
  Waypoint previous = waypoints.front();
  for (const Waypoint& next : waypoints) {
    const double distance = (next.position_m - previous.position_m).norm();
    const double turn = std::abs(WrapAngle(next.yaw_rad - previous.yaw_rad));
    // Cosine easing peaks at pi/2 times the average speed; turns take at least 2 s per radian.
    const double move_s = std::max(distance / std::max(next.speed_m_s, 0.05), 2.0 * turn);
    const double yaw_to = previous.yaw_rad + WrapAngle(next.yaw_rad - previous.yaw_rad);
    legs_.push_back({t, move_s, t + move_s + next.hover_s, previous.position_m, next.position_m,
                     previous.yaw_rad, yaw_to});
    t = legs_.back().end_s;
    previous = next;
    previous.yaw_rad = yaw_to;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const double amplitudes[6] = {wobble.position_m, wobble.position_m, wobble.position_m * 0.5,
                                wobble.yaw_rad,    wobble.tilt_rad,   wobble.tilt_rad};
  for (int axis = 0; axis < 6; ++axis) {
    for (int k = 0; k < 3; ++k) {  // slow drift, medium sway, fast shake
      const double frequency = std::array<double, 3>{0.15, 0.5, 1.7}[static_cast<size_t>(k)] * (0.7 + 0.6 * unit(rng));
      sway_[axis].push_back({amplitudes[axis] / (1 << k), frequency, 2 * M_PI * unit(rng)});
    }
  }
}

double Flight::Noise(const std::vector<Sway>& sways, double t_s) const {
  double value = 0;
  for (const Sway& s : sways) value += s.amplitude * std::sin(2 * M_PI * s.frequency_hz * t_s + s.phase);
  return value;
}

void Flight::Path(double t_s, Eigen::Vector3d& position, double& yaw) const {
  // Before the start and after the end the drone hovers; the wobble goes on.
  const double path_t = std::clamp(t_s, 0.0, duration_s());
  const auto leg = std::find_if(legs_.begin(), legs_.end(), [&](const Leg& l) { return path_t <= l.end_s; });
  const Leg& l = leg == legs_.end() ? legs_.back() : *leg;
  const double tau = l.move_s > 0 ? std::clamp((path_t - l.start_s) / l.move_s, 0.0, 1.0) : 1.0;
  const double s = 0.5 * (1 - std::cos(M_PI * tau));  // eased: zero speed at both ends
  position = l.from + s * (l.to - l.from);
  yaw = l.yaw_from + s * (l.yaw_to - l.yaw_from);
  position += Eigen::Vector3d(Noise(sway_[0], t_s), Noise(sway_[1], t_s), Noise(sway_[2], t_s));
  yaw += Noise(sway_[3], t_s);
}

BodyState Flight::At(double t_s) const {
  // Velocity and acceleration by central differences of the smooth path.
  constexpr double h = 1e-3;
  Eigen::Vector3d p, p_before, p_after;
  double yaw = 0, yaw_before = 0, yaw_after = 0;
  Path(t_s, p, yaw);
  Path(t_s - h, p_before, yaw_before);
  Path(t_s + h, p_after, yaw_after);
  BodyState state;
  state.t_s = t_s;
  state.velocity_world_m_s = (p_after - p_before) / (2 * h);
  const Eigen::Vector3d acceleration = (p_after - 2 * p + p_before) / (h * h);
  // A quadrotor tilts its thrust towards the acceleration: nose down to speed up forwards.
  const Eigen::Vector2d forward(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d left(-forward.y(), forward.x());
  const Eigen::Vector2d horizontal = acceleration.head<2>();
  state.yaw_rad = WrapAngle(yaw);
  state.pitch_rad = std::atan2(horizontal.dot(forward), kGravity) + Noise(sway_[5], t_s);
  state.roll_rad = -std::atan2(horizontal.dot(left), kGravity) + Noise(sway_[4], t_s);
  state.world_from_body.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(state.pitch_rad, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(state.roll_rad, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  state.world_from_body.translation() = p;
  return state;
}

}  // namespace amaius
