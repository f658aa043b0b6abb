// Turning the raw volumes of a flight into objects. Two modes on the same input:
// - paper: the seed paper's Algorithm 1 (ValidObject, VolumeContains, MergeVolumes, app_min);
// - amaius: ObjectMap (object_map.h), incremental and robust.
#pragma once

#include <cstdint>
#include <vector>

#include "core/settings.h"
#include "mapping/object_volume.h"

namespace amaius {

// Objects after each stage, as in the paper's Table I: 0 raw, 1 valid, 2 merged, 3 reported.
struct RefinementStages {
  int64_t raw = 0, valid = 0, merged = 0, reported = 0;
};

struct Refinement {
  std::vector<ObjectVolume> objects;
  RefinementStages stages;
};

// The volume lies within the class's limits (settings.size_limits, else min/max_volume_m3).
bool ValidObject(const ObjectVolume& volume, const MappingSettings& settings);
// The box's footprint keeps to the class's max_length_m and min_width_m.
bool FitsClassFootprint(const OrientedBox& box, const std::string& class_name,
                        const MappingSettings& settings);
// Its length alone (a piece of a thing may be narrower than the whole, never longer).
bool FitsClassLength(const OrientedBox& box, const std::string& class_name,
                     const MappingSettings& settings);

// Algorithm 1. Read as: each valid volume in turn absorbs every later-or-earlier volume still
// unmerged that it contains or that contains it (same class, within the margin, volume ratio
// under the limit); the merged volume adds appearances and keeps the bigger one's box; a
// volume that absorbed at least one other is kept (V1); those with app_min appearances are
// reported (V2). Candidate pairs come from a spatial grid, which finds every pair that can
// contain one another, so the result is that of the all-pairs loop.
Refinement RefinePaper(const std::vector<ObjectVolume>& volumes, const MappingSettings& settings);

}  // namespace amaius
