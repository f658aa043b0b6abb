#include "daemon/map_runner.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <map>
#include <unordered_map>

#include "core/detections_csv.h"
#include "core/tum_trajectory.h"
#include "core/umeyama.h"
#include "daemon/slam_runner.h"
#include "daemon/tracked_views.h"
#include "sim/map_file.h"
#include "sim/scene.h"
#include "sim/surface_points.h"

namespace amaius {
namespace {

constexpr double kSurfaceSpacingM = 0.05;
constexpr size_t kTruePointsPerFrame = 2000;

std::map<int64_t, std::vector<Detection>> ReadDetections(const std::filesystem::path& dir,
                                                         const MapRunOptions& options,
                                                         std::vector<std::string>& warnings) {
  const std::filesystem::path file = options.detections == "oracle"
                                         ? dir / "oracle_detections.csv"
                                         : std::filesystem::path(options.detections);
  DetectionsCsv csv = ReadDetectionsCsv(file);
  warnings.insert(warnings.end(), csv.errors.begin(), csv.errors.end());
  std::map<int64_t, std::vector<Detection>> by_frame;
  for (Detection& d : csv.detections) by_frame[d.frame_index].push_back(std::move(d));
  return by_frame;
}


std::filesystem::path SceneFile(const std::filesystem::path& dir) {
  try {
    const YAML::Node meta = YAML::LoadFile((dir / "meta.yaml").string());
    if (meta["scene_file"]) return meta["scene_file"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error((dir / "meta.yaml").string() + ": " + e.what());
  }
  throw std::runtime_error((dir / "meta.yaml").string() +
                           ": no scene_file: ground-truth poses need a simulator folder");
}

SurveyMap MapWithGroundTruth(const std::filesystem::path& dir, const Settings& settings,
                             const CameraProfile& camera, const MapRunOptions& options,
                             const std::map<int64_t, std::vector<Detection>>& detections) {
  const Trajectory truth = ReadTumTrajectory(dir / "groundtruth.txt");
  const Scene scene = LoadScene(SceneFile(dir));
  const SurfacePoints surfaces(scene, kSurfaceSpacingM);
  SurveyMapper mapper(camera, settings.mapping);
  for (size_t i = 0; i < truth.size(); ++i) {
    MapObservation observation;
    observation.frame_index = static_cast<int64_t>(i);
    observation.t_s = truth[i].t_s;
    observation.world_from_cam = truth[i].world_from_cam;
    observation.points = surfaces.Visible(camera, truth[i].world_from_cam, kTruePointsPerFrame);
    if (const auto found = detections.find(observation.frame_index); found != detections.end()) {
      observation.detections = found->second;
    }
    mapper.Add(observation);
    if (options.progress) options.progress(observation.frame_index + 1);
  }
  std::vector<Eigen::Vector3d> seen;
  std::vector<uint64_t> ids;
  for (size_t id = 0; id < surfaces.points().size(); ++id) {
    if (!mapper.seen_points().count(id)) continue;
    seen.push_back(surfaces.points()[id]);
    ids.push_back(id);
  }
  return mapper.Finish(seen, ids, options.routes, {});
}

SurveyMap MapWithSlam(const std::filesystem::path& dir, const Settings& settings,
                      const CameraProfile& camera, const MapRunOptions& options,
                      const std::map<int64_t, std::vector<Detection>>& detections,
                      std::vector<std::string>& warnings) {
  ViewList tracked;
  SlamRunOptions slam_options;
  slam_options.on_frame = [&](const Frame& frame, const slam::TrackResult& result,
                              const slam::Slam&) {
    if (options.progress) options.progress(frame.index + 1);
    const auto keep = [&](const slam::TrackResult& r) {
      if (auto view = ViewOf(r))
        tracked.push_back(std::make_shared<const TrackedView>(std::move(*view)));
    };
    for (const slam::TrackResult& earlier : result.earlier) keep(earlier);
    keep(result);
  };
  const SlamRun run = RunSlamOnRecording(dir, settings, camera, slam_options);
  warnings.insert(warnings.end(), run.input_errors.begin(), run.input_errors.end());
  std::map<double, Eigen::Isometry3d> pose;
  for (const StampedPose& p : run.frames) pose[p.t_s] = p.world_from_cam;

  Eigen::Isometry3d to_truth = Eigen::Isometry3d::Identity();
  if (options.in_groundtruth_frame) {
    const Trajectory truth = ReadTumTrajectory(dir / "groundtruth.txt");
    std::vector<Eigen::Vector3d> source, target;
    for (const StampedPose& t : truth) {
      const auto found = pose.lower_bound(t.t_s - 0.005);
      if (found == pose.end() || std::abs(found->first - t.t_s) > 0.005) continue;
      source.push_back(found->second.translation());
      target.push_back(t.world_from_cam.translation());
    }
    const auto fit = AlignUmeyama(source, target, false);
    if (!fit)
      throw std::runtime_error("cannot align the SLAM trajectory with " +
                               (dir / "groundtruth.txt").string());
    to_truth.linear() = fit->rotation;
    to_truth.translation() = fit->translation;
  }
  ViewMapping mapped = MapTrackedViews(tracked, detections, run.snapshot, run.frames, to_truth,
                                       camera, settings.mapping, options.routes, {});
  if (mapped.views_skipped > 0)
    warnings.push_back(fmt::format("{} tracked frames not in the exported map", mapped.views_skipped));
  return std::move(mapped.map);
}

}  // namespace

std::vector<Route> ReadRoutes(const std::filesystem::path& file) {
  std::vector<Route> routes;
  for (const MapPassage& p : ReadMapFile(file).passages)
    routes.push_back({p.name, p.from_m, p.to_m});
  return routes;
}

MapRunOptions GroundTruthOptions(const std::filesystem::path& dir) {
  MapRunOptions options;
  options.poses = "groundtruth";
  options.detections = "oracle";
  options.routes = ReadRoutes(dir / "objects.json");
  return options;
}

MapFile ObjectsAsMapFile(const Refinement& refinement) {
  MapFile file;
  for (const ObjectVolume& o : refinement.objects) {
    file.objects.push_back({o.class_name, o.box.centre_m, o.box.size_m, o.box.yaw_rad});
  }
  return file;
}

MapFile PassagesAsMapFile(const SurveyMap& map) {
  MapFile file;
  for (const PassageReport& p : map.access.passages)
    file.passages.push_back({p.name, p.from_m, p.to_m, p.clear_width_m});
  return file;
}

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string MapSummaryText(const SurveyMap& map) {
  const auto stages = [](const char* name, const RefinementStages& s) {
    return fmt::format("{:<7} raw {:>6}  valid {:>6}  merged {:>5}  reported {:>4}\n", name, s.raw, s.valid, s.merged,
                       s.reported);
  };
  std::string text =
      fmt::format("frames {}  volumes {}  detections without map points {}  on the floor {}\n",
                  map.frames, map.volumes.volumes, map.volumes.without_points, map.volumes.on_floor);
  text += stages("paper", map.paper.stages) + stages("amaius", map.amaius.stages);
  for (const PassageReport& p : map.access.passages) {
    text += fmt::format("passage {:<26} clear width {:.3f} m  {}\n", p.name, p.clear_width_m,
                        p.verdicts.empty() ? "" : VerdictName(p.verdicts.front().verdict));
  }
  text += fmt::format("turning spaces {}  hazards {}\n", map.access.turning_spaces.size(), map.access.hazards.size());
  return text;
}

MapRun RunMapping(const std::filesystem::path& dir, const Settings& settings,
                  const CameraProfile& camera, const MapRunOptions& options) {
  if (options.poses != "groundtruth" && options.poses != "slam") {
    throw std::invalid_argument("poses: expected groundtruth or slam, got '" + options.poses + "'");
  }
  MapRun run;
  const auto detections = ReadDetections(dir, options, run.warnings);
  run.map = options.poses == "groundtruth"
                ? MapWithGroundTruth(dir, settings, camera, options, detections)
                : MapWithSlam(dir, settings, camera, options, detections, run.warnings);
  run.meta.source = dir.string();
  run.meta.poses = options.poses;
  run.meta.detections = options.detections;
  run.meta.created_utc = NowUtc();
  return run;
}

}  // namespace amaius
