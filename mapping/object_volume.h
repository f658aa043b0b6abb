// A 3D bounding volume: one detection lifted into the map (raw), or an object refined from
// many of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mapping/oriented_box.h"

namespace amaius {

struct ObjectVolume {
  int id = -1;
  std::string class_name;
  OrientedBox box;
  double confidence = 0;  // detector's for raw volumes; the object's belief once refined
  int appearances = 1;    // detections merged into it
  double first_seen_s = 0, last_seen_s = 0;
  int64_t frame_index = 0;  // of a raw volume
  double range_m = 0;       // of a raw volume: its front's depth in the view (0: not known)
  // Sides of its detection box on the image border, where the object may go on beyond.
  enum Cut : uint8_t { kLeft = 1, kRight = 2, kTop = 4, kBottom = 8 };
  uint8_t cut_sides = 0;
  std::vector<uint64_t> point_ids;  // enclosed map points, sorted
};

}  // namespace amaius
