// The turn of a room's walls in the map: indoors, walls and most furniture keep to two square
// directions. Found as the turn at which the map's points, counted in 5 cm strips along either
// axis, pile up most sharply (walls are thin lines of many points).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace amaius {

// The walls' yaw in [0, pi/2) in the world frame, from the points between the floor and
// head height (the floor at z = 0); none when no turn stands out (no walls seen, or a round
// room).
std::optional<double> RoomYaw(const std::vector<Eigen::Vector3d>& points_world);

}  // namespace amaius
