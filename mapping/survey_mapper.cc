#include "mapping/survey_mapper.h"

#include "mapping/room_axes.h"

namespace amaius {
namespace {

constexpr size_t kPointsPerView = 200;  // rays for free space
// A view adds rays for free space once the camera has moved or turned this much since the last
// one that did (frames a few centimetres apart see the same floor).
constexpr double kRayViewStepM = 0.05, kRayViewTurnRad = 0.05;

bool MovedOn(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  return (from.translation() - to.translation()).norm() >= kRayViewStepM ||
         Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle() >= kRayViewTurnRad;
}

}  // namespace

SurveyMapper::SurveyMapper(const CameraProfile& camera, const MappingSettings& settings)
    : settings_(settings), builder_(camera, settings), object_map_(camera, settings) {}

void SurveyMapper::Add(const MapObservation& observation) {
  if (frames_++ == 0) first_t_s_ = observation.t_s;
  last_t_s_ = observation.t_s;
  frame_volumes_.clear();
  builder_.Build(observation, frame_volumes_);
  for (const ObjectVolume& volume : frame_volumes_) object_map_.Add(volume);
  object_map_.Observe(observation);
  raw_.insert(raw_.end(), frame_volumes_.begin(), frame_volumes_.end());
  for (const ObservedPoint& p : observation.points) seen_.insert(p.id);
  if (frames_ > 1 && !MovedOn(last_view_world_from_cam_, observation.world_from_cam)) return;
  last_view_world_from_cam_ = observation.world_from_cam;
  views_.push_back(FloorViewOf(observation, kPointsPerView));
}

SurveyMap SurveyMapper::Finish(const std::vector<Eigen::Vector3d>& points_world,
                               const std::vector<uint64_t>& point_ids,
                               const std::vector<Route>& routes,
                               const std::vector<ReportedObject>& reported) const {
  SurveyMap map;
  map.frames = frames_;
  map.duration_s = last_t_s_ - first_t_s_;
  map.volumes = builder_.stats();
  map.paper = RefinePaper(raw_, settings_);
  std::unordered_map<uint64_t, Eigen::Vector3d> positions;
  positions.reserve(point_ids.size());
  for (size_t i = 0; i < point_ids.size(); ++i) positions.emplace(point_ids[i], points_world[i]);
  map.amaius = object_map_.Objects(reported, {&points_world, &positions, RoomYaw(points_world)});
  map.paper_chosen = settings_.refine == "paper";
  map.points_world = points_world;

  GridInput input;
  input.points_world = points_world;
  input.point_ids = point_ids;
  input.views = views_;
  input.objects = map.objects().objects;
  input.floor = FitFloor(points_world);
  map.access = AnalyseAccessibility(input, routes, settings_);
  map.point_objects = map.access.grid.point_objects;
  return map;
}

}  // namespace amaius
