// A map point as one frame sees it: what the SLAM reports per frame and mapping consumes.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace amaius {

struct ObservedPoint {
  uint64_t id = 0;
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // in the (distorted) image
};

}  // namespace amaius
