// A hand-flown mini-drone flight: waypoints flown in straight legs with eased speed, hovers,
// the tilt a quadrotor needs to accelerate, and the wobble of a human pilot. Body frame: x
// forward, y left, z up; the world is z up.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace amaius {

struct Waypoint {
  Eigen::Vector3d position_m{0, 0, 1};
  double yaw_rad = 0;       // heading, counter-clockwise from the world x axis
  double speed_m_s = 0.4;   // average speed of the leg that ends here
  double hover_s = 0;       // time held here before the next leg
};

struct Wobble {
  double position_m = 0.02;  // amplitude of the drift around the path
  double yaw_rad = 0.02;
  double tilt_rad = 0.01;    // extra roll and pitch jitter
};

struct BodyState {
  double t_s = 0;
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_world_m_s = Eigen::Vector3d::Zero();
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;  // as in TelemetrySample
};

class Flight {
 public:
  // Needs at least one waypoint; the flight starts hovering at the first.
  Flight(std::vector<Waypoint> waypoints, const Wobble& wobble, uint64_t seed);

  double duration_s() const { return legs_.empty() ? 0 : legs_.back().end_s; }
  BodyState At(double t_s) const;

 private:
  struct Leg {
    double start_s, move_s, end_s;  // moving from start_s for move_s, then hovering until end_s
    Eigen::Vector3d from, to;
    double yaw_from, yaw_to;
  };
  struct Sway {
    double amplitude, frequency_hz, phase;
  };
  // Smooth position and yaw of the path plus the wobble, without tilt.
  void Path(double t_s, Eigen::Vector3d& position, double& yaw) const;
  double Noise(const std::vector<Sway>& sways, double t_s) const;

  std::vector<Leg> legs_;
  std::vector<Sway> sway_[6];  // x, y, z, yaw, roll, pitch
};

}  // namespace amaius
