// The frames the SLAM tracked, kept so that mapping can place them where the final map has them:
// each view's pose comes from the SLAM's frame trajectory and its points from the map snapshot,
// both after every later correction (scale, gravity, bundle adjustment). Shared by `amaius map`
// and the live survey.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "core/camera_profile.h"
#include "core/detection.h"
#include "core/settings.h"
#include "core/stamped_pose.h"
#include "journal/journal_records.h"
#include "mapping/accessibility.h"
#include "mapping/survey_mapper.h"
#include "slam/slam.h"

namespace amaius {

struct TrackedView {
  int64_t index = 0;
  double t_s = 0;
  journal::ViewPoints points;
};

// Shared, so that a live rebuild takes the views so far without copying them.
using ViewList = std::vector<std::shared_ptr<const TrackedView>>;

// A view of a frame the SLAM tracked well; nothing for a frame without a good pose.
std::optional<TrackedView> ViewOf(const slam::TrackResult& result);

struct ViewMapping {
  SurveyMap map;
  int64_t views_skipped = 0;  // not in the exported maps (another map, or its pose was dropped)
};

// Maps the views with their detections; to_world carries the SLAM's world into the map's.
// `reported`: the objects this survey's last map reported, in the SLAM's world (hysteresis).
ViewMapping MapTrackedViews(const ViewList& views,
                            const std::map<int64_t, std::vector<Detection>>& detections,
                            const slam::MapSnapshot& snapshot, const Trajectory& frames,
                            const Eigen::Isometry3d& to_world, const CameraProfile& camera,
                            const MappingSettings& settings, const std::vector<Route>& routes,
                            const std::vector<ReportedObject>& reported);

// A map's objects as the next map of the same survey takes them.
std::vector<ReportedObject> ReportedObjects(const SurveyMap& map);

}  // namespace amaius
