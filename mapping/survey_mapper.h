// The mapping of one survey: frames arrive with their pose, visible map points and detections;
// volumes are built, refined both ways (the paper's Algorithm 1 and amaius's object map, on
// the same volumes, so they can be compared), and at the end the chosen objects and the final
// map points give the accessibility map.
#pragma once

#include <unordered_set>
#include <vector>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "mapping/accessibility.h"
#include "mapping/object_map.h"
#include "mapping/refinement.h"
#include "mapping/volume_builder.h"

namespace amaius {

struct SurveyMap {
  Refinement paper, amaius;
  bool paper_chosen = false;
  const Refinement& objects() const { return paper_chosen ? paper : amaius; }
  VolumeStats volumes;
  int64_t frames = 0;
  double duration_s = 0;  // first to last frame
  AccessibilityMap access;
  std::vector<Eigen::Vector3d> points_world;  // the final map points
  std::vector<int> point_objects;             // the object each lies in (-1 none), same order
};

class SurveyMapper {
 public:
  SurveyMapper(const CameraProfile& camera, const MappingSettings& settings);

  void Add(const MapObservation& observation);

  // The final map points (from the SLAM's last snapshot, or the true surfaces) and their ids;
  // the objects an earlier map of this survey reported (ObjectMap::Objects).
  SurveyMap Finish(const std::vector<Eigen::Vector3d>& points_world,
                   const std::vector<uint64_t>& point_ids, const std::vector<Route>& routes,
                   const std::vector<ReportedObject>& reported) const;

  // The ids of every map point a frame has seen.
  const std::unordered_set<uint64_t>& seen_points() const { return seen_; }

 private:
  MappingSettings settings_;
  VolumeBuilder builder_;
  ObjectMap object_map_;
  std::vector<ObjectVolume> raw_;
  std::vector<FloorView> views_;  // thinned in space and in points, for free space
  Eigen::Isometry3d last_view_world_from_cam_ = Eigen::Isometry3d::Identity();
  std::unordered_set<uint64_t> seen_;
  int64_t frames_ = 0;
  double first_t_s_ = 0, last_t_s_ = 0;
  std::vector<ObjectVolume> frame_volumes_;  // scratch
};

}  // namespace amaius
