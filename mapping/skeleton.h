// The medial axis of free space, and the branches of it that lead only into a corner.
#pragma once

#include <opencv2/core.hpp>

namespace amaius {

// The medial axis of a binary mask (Zhang-Suen thinning): 255 on the axis.
cv::Mat1b Skeleton(const cv::Mat1b& mask);

// Removes, tip by tip until none is left, each branch of the axis from a tip to its first fork
// along which the clearance (metres to the nearest obstacle, per cell) rises at least
// wedge_slope per metre walked from the tip: a spur into a corner, where the walls meet (a
// right angle's bisector rises 0.71), or against a bump in a wall. A way whose width holds or
// narrows to its end (a dead-end corridor) is kept.
void PruneSpurs(cv::Mat1b& axis, const cv::Mat1f& clearance_m, double cell_m, double wedge_slope);

}  // namespace amaius
