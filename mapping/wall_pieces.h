// Detections of a wall: a picture on it, or a patch of it seen at a grazing angle, taken for an
// object. Such an object's points lie on one vertical plane that the map carries on past both
// of its ends at its heights; a real object's face ends with it (or meets its neighbours', whose
// points inside their boxes are theirs, not a wall's), and a thing standing out from the wall
// has depth.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mapping/refinement.h"

namespace amaius {

// Removes the objects that are pieces of a wall from `objects`, by the map's points (and their
// positions by id, those of the objects' point_ids); returns how many it removed.
int64_t RemoveWallPieces(std::vector<ObjectVolume>& objects,
                         const std::vector<Eigen::Vector3d>& points_world,
                         const std::unordered_map<uint64_t, Eigen::Vector3d>& positions);

}  // namespace amaius
