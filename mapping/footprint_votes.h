// An object's footprint from its views: each view's box (turned to that camera's heading) votes
// for the floor cells it covers, and the footprint is the rectangle of least area around the
// cells most views agree on. Each box counts as it is, not as its bounding rectangle in some
// other frame, so views at an angle to the object do not widen it, and the footprint takes the
// turn the views agree on.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "mapping/oriented_box.h"

namespace amaius {

struct Footprint {
  Eigen::Vector2d centre_m;
  Eigen::Vector2d size_m;  // along its own x (yawed) and y
  double yaw_rad = 0;
};

class FootprintVotes {
 public:
  // A square of cells around centre_m, reach_m to each side; views beyond it are clipped.
  FootprintVotes(const Eigen::Vector2d& centre_m, double reach_m, double cell_m);

  void Add(const OrientedBox& view);
  int views() const { return views_; }
  // Around the cells covered by at least `share` of the views (or by the most views, when no
  // cell has that many); none before the first view. Given the room's walls' turn, square to
  // them unless that rectangle is much larger than the least one (furniture keeps to the walls;
  // what is turned stays turned).
  std::optional<Footprint> Estimate(double share,
                                    std::optional<double> room_yaw_rad = std::nullopt) const;

 private:
  Eigen::Vector2d origin_m_;  // of cell (0, 0)'s corner
  double cell_m_;
  int side_;  // cells per row
  std::vector<uint16_t> votes_;
  int views_ = 0;
  int low_x_, low_y_, high_x_ = -1, high_y_ = -1;  // cells any view reached
};

}  // namespace amaius
