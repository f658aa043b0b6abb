#include "daemon/tracked_views.h"

#include <limits>
#include <unordered_map>

namespace amaius {

std::optional<TrackedView> ViewOf(const slam::TrackResult& result) {
  if (!result.has_pose || result.state != slam::TrackingState::kOk) return std::nullopt;
  TrackedView view{result.frame_index, result.t_s, {}};
  view.points.reserve(result.points.size());
  for (const slam::VisiblePoint& p : result.points) {
    if (p.id <= std::numeric_limits<uint32_t>::max())  // any flight's (journal::ViewPoints)
      view.points.emplace_back(static_cast<uint32_t>(p.id), p.pixel.cast<float>());
  }
  return view;
}

ViewMapping MapTrackedViews(const ViewList& views,
                            const std::map<int64_t, std::vector<Detection>>& detections,
                            const slam::MapSnapshot& snapshot, const Trajectory& frames,
                            const Eigen::Isometry3d& to_world, const CameraProfile& camera,
                            const MappingSettings& settings, const std::vector<Route>& routes,
                            const std::vector<ReportedObject>& reported) {
  std::unordered_map<uint64_t, Eigen::Vector3d> position;
  for (const auto& p : snapshot.points) position[p.id] = p.position_world;
  std::map<double, Eigen::Isometry3d> pose;
  for (const StampedPose& p : frames) pose[p.t_s] = p.world_from_cam;

  // A frame placed again (by a later map, after the one that held it was discarded): as last
  // placed.
  std::unordered_map<int64_t, const TrackedView*> latest;
  for (const auto& shared : views) latest[shared->index] = shared.get();

  ViewMapping result;
  SurveyMapper mapper(camera, settings);
  for (const auto& shared : views) {
    const TrackedView& view = *shared;
    if (latest[view.index] != &view) continue;
    const auto found = pose.find(view.t_s);
    if (found == pose.end()) {
      ++result.views_skipped;
      continue;
    }
    MapObservation observation;
    observation.frame_index = view.index;
    observation.t_s = view.t_s;
    observation.world_from_cam = to_world * found->second;
    for (const auto& [id, pixel] : view.points) {
      if (const auto p = position.find(id); p != position.end())
        observation.points.push_back({id, to_world * p->second, pixel.cast<double>()});
    }
    if (const auto d = detections.find(view.index); d != detections.end())
      observation.detections = d->second;
    mapper.Add(observation);
  }
  std::vector<Eigen::Vector3d> points;
  std::vector<uint64_t> ids;
  for (const auto& p : snapshot.points) {
    points.push_back(to_world * p.position_world);
    ids.push_back(p.id);
  }
  std::vector<ReportedObject> reported_in_map = reported;
  for (ReportedObject& r : reported_in_map) r.centre_m = to_world * r.centre_m;
  result.map = mapper.Finish(points, ids, routes, reported_in_map);
  return result;
}

std::vector<ReportedObject> ReportedObjects(const SurveyMap& map) {
  std::vector<ReportedObject> reported;
  for (const ObjectVolume& o : map.objects().objects)
    reported.push_back({o.class_name, o.box.centre_m});
  return reported;
}

}  // namespace amaius
