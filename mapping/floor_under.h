// Objects that hide the floor under them: a couch, a bed or a fridge stands closed on the floor,
// so no camera above sees the floor within its footprint. One whose footprint, away from its
// sides, holds floor points the map saw is no such object: a box joined across free floor (a
// table's end and the foot of the wall across a corridor, taken together for a bed).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mapping/refinement.h"

namespace amaius {

// Removes the objects of closed_base_classes with the floor seen under them from `objects`, by
// the map's points (world frame, the floor at z = 0); returns how many it removed.
int64_t RemoveSeenUnder(std::vector<ObjectVolume>& objects,
                        const std::vector<Eigen::Vector3d>& points_world,
                        const std::vector<std::string>& closed_base_classes);

}  // namespace amaius
