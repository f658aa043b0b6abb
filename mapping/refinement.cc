#include "mapping/refinement.h"

#include <algorithm>

#include "mapping/spatial_grid.h"

namespace amaius {
namespace {

constexpr double kGridCellM = 0.5;

void FootprintBounds(const OrientedBox& box, double margin_m, Eigen::Vector2d& low,
                     Eigen::Vector2d& high) {
  low = Eigen::Vector2d::Constant(1e300);
  high = -low;
  for (const Eigen::Vector2d& c : box.FootprintCorners()) {
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
  low.array() -= margin_m;
  high.array() += margin_m;
}

bool VolumeContains(const ObjectVolume& outer, const ObjectVolume& inner,
                    const MappingSettings& settings) {
  if (outer.class_name != inner.class_name) return false;
  const double big = std::max(outer.box.Volume(), inner.box.Volume());
  const double small = std::min(outer.box.Volume(), inner.box.Volume());
  if (small <= 0 || big / small > settings.paper_max_volume_ratio) return false;
  return outer.box.Contains(inner.box, settings.paper_contain_margin_m);
}

ObjectVolume MergeVolumes(const ObjectVolume& a, const ObjectVolume& b) {
  ObjectVolume merged = a.box.Volume() >= b.box.Volume() ? a : b;
  merged.appearances = a.appearances + b.appearances;
  merged.first_seen_s = std::min(a.first_seen_s, b.first_seen_s);
  merged.last_seen_s = std::max(a.last_seen_s, b.last_seen_s);
  merged.confidence = std::max(a.confidence, b.confidence);
  merged.point_ids.clear();
  std::set_union(a.point_ids.begin(), a.point_ids.end(), b.point_ids.begin(), b.point_ids.end(),
                 std::back_inserter(merged.point_ids));
  return merged;
}

}  // namespace

bool ValidObject(const ObjectVolume& volume, const MappingSettings& settings) {
  const ObjectSizeLimit* limit = settings.SizeLimitOf(volume.class_name);
  const double low = limit ? limit->min_volume_m3 : settings.min_volume_m3;
  const double high = limit ? limit->max_volume_m3 : settings.max_volume_m3;
  const double v = volume.box.Volume();
  return v >= low && v <= high;
}

bool FitsClassLength(const OrientedBox& box, const std::string& class_name,
                     const MappingSettings& settings) {
  const ObjectSizeLimit* limit = settings.SizeLimitOf(class_name);
  return !limit || limit->max_length_m <= 0 ||
         box.size_m.head<2>().maxCoeff() <= limit->max_length_m;
}

bool FitsClassFootprint(const OrientedBox& box, const std::string& class_name,
                        const MappingSettings& settings) {
  const ObjectSizeLimit* limit = settings.SizeLimitOf(class_name);
  return FitsClassLength(box, class_name, settings) &&
         (!limit || box.size_m.head<2>().minCoeff() >= limit->min_width_m);
}

Refinement RefinePaper(const std::vector<ObjectVolume>& volumes, const MappingSettings& settings) {
  Refinement result;
  result.stages.raw = static_cast<int64_t>(volumes.size());
  std::vector<ObjectVolume> v0;
  for (const ObjectVolume& v : volumes) {
    if (ValidObject(v, settings)) v0.push_back(v);
  }
  result.stages.valid = static_cast<int64_t>(v0.size());

  SpatialGrid grid(kGridCellM);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> bounds(v0.size());
  for (size_t i = 0; i < v0.size(); ++i) {
    FootprintBounds(v0[i].box, 0, bounds[i].first, bounds[i].second);
    grid.Insert(static_cast<int>(i), bounds[i].first, bounds[i].second);
  }
  std::vector<char> alive(v0.size(), 1), seen;
  std::vector<int> candidates;
  std::vector<ObjectVolume> v1;
  for (size_t i = 0; i < v0.size(); ++i) {
    if (!alive[i]) continue;
    alive[i] = 0;
    grid.Remove(static_cast<int>(i), bounds[i].first, bounds[i].second);
    ObjectVolume v = v0[i];
    bool merged_any = false;
    // Containment either way needs the footprints to overlap within the margin; when a merge
    // grows the box, the search starts again around the new one.
    for (bool grew = true; grew;) {
      grew = false;
      Eigen::Vector2d low, high;
      FootprintBounds(v.box, settings.paper_contain_margin_m, low, high);
      grid.Query(low, high, candidates, seen);
      std::sort(candidates.begin(), candidates.end());
      for (int j : candidates) {
        const auto uj = static_cast<size_t>(j);
        if (!alive[uj]) continue;
        if (!VolumeContains(v, v0[uj], settings) && !VolumeContains(v0[uj], v, settings)) continue;
        const OrientedBox before = v.box;
        v = MergeVolumes(v, v0[uj]);
        merged_any = true;
        alive[uj] = 0;
        grid.Remove(j, bounds[uj].first, bounds[uj].second);
        if (v.box.Volume() != before.Volume()) {
          grew = true;
          break;
        }
      }
    }
    if (merged_any) v1.push_back(std::move(v));
  }
  result.stages.merged = static_cast<int64_t>(v1.size());
  for (ObjectVolume& v : v1) {
    if (v.appearances >= settings.paper_min_appearances) {
      v.id = static_cast<int>(result.objects.size());
      result.objects.push_back(std::move(v));
    }
  }
  result.stages.reported = static_cast<int64_t>(result.objects.size());
  return result;
}

}  // namespace amaius
