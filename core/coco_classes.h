// The 80 COCO class names in Darknet order (the index is the class id) and the obstacle subset.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace amaius {

const std::vector<std::string>& CocoClassNames();

// COCO index of name, or nullopt when name is not a COCO class.
std::optional<int> CocoClassId(std::string_view name);

// The 16 classes of furniture and movable encumbrances the survey maps by default.
const std::vector<std::string>& DefaultObstacleClasses();

}  // namespace amaius
