// The true clear width of a scene's passages: along the walking line, the narrowest gap between
// the walls and furniture on either side (obstacles whose underside is below the 2.03 m
// headroom of ADA 307.4).
#pragma once

#include <string>
#include <vector>

#include "sim/scene.h"

namespace amaius {

struct PassageTruth {
  std::string name;
  Eigen::Vector2d from_m{0, 0}, to_m{0, 0};
  double length_m = 0;
  double clear_width_m = 0;           // the narrowest gap
  Eigen::Vector2d narrowest_m{0, 0};  // where it is, on the walking line
  std::vector<int> limiting_objects;  // scene object indices bounding the narrowest gap
};

// Widths are measured perpendicular to the walking line every 1 cm, out to max_reach_m.
PassageTruth MeasurePassage(const Scene& scene, const Passage& passage, double max_reach_m = 10.0);

}  // namespace amaius
