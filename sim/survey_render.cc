#include "sim/survey_render.h"

#include <fmt/format.h>

#include <chrono>
#include <fstream>

#include "core/detections_csv.h"
#include "core/tum_trajectory.h"
#include "drivers/recording/recording.h"
#include "drivers/video/h264_encoder.h"
#include "sim/distorted_camera.h"
#include "sim/flight.h"
#include "sim/passage_geometry.h"
#include "sim/rasterizer.h"
#include "sim/scene_mesh.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

struct DroneTraits {
  const char* name;
  int bitrate_kbps;
  int keyframe_interval;
};

DroneTraits Traits(Drone drone) {
  // Tello: about 2 Mbit/s at 960x720; Bebop 2: about 1.5 Mbit/s at 856x480.
  return drone == Drone::kTello ? DroneTraits{"tello", 2000, 30} : DroneTraits{"bebop", 1500, 30};
}

std::string Vec(const Eigen::Vector3d& v) { return fmt::format("[{:.4f}, {:.4f}, {:.4f}]", v.x(), v.y(), v.z()); }
std::string Vec(const Eigen::Vector2d& v) { return fmt::format("[{:.4f}, {:.4f}]", v.x(), v.y()); }

void WriteObjectsJson(const Scene& scene, const fs::path& path) {
  std::ofstream file(path);
  file << "{\n  \"schema\": \"amaius.objects/1\",\n  \"scene\": \"" << scene.name << "\",\n  \"objects\": [";
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const Eigen::Vector3d centre(o.position_m.x(), o.position_m.y(), o.bottom_m + o.size_m.z() / 2);
    file << fmt::format("{}\n    {{\"id\": {}, \"class\": \"{}\", \"centre_m\": {}, \"size_m\": {}, \"yaw_rad\": {:.6f}}}",
                        i ? "," : "", i, o.class_name, Vec(centre), Vec(o.size_m), o.yaw_rad);
  }
  file << "\n  ],\n  \"passages\": [";
  for (size_t i = 0; i < scene.passages.size(); ++i) {
    const PassageTruth truth = MeasurePassage(scene, scene.passages[i]);
    file << fmt::format(
        "{}\n    {{\"name\": \"{}\", \"from_m\": {}, \"to_m\": {}, \"length_m\": {:.4f}, "
        "\"clear_width_m\": {:.4f}, \"narrowest_m\": {}, \"limiting_objects\": [{}]}}",
        i ? "," : "", truth.name, Vec(truth.from_m), Vec(truth.to_m), truth.length_m,
        truth.clear_width_m, Vec(truth.narrowest_m), fmt::join(truth.limiting_objects, ", "));
  }
  file << "\n  ]\n}\n";
  if (!file) throw std::runtime_error("writing " + path.string() + " failed");
}

}  // namespace

SurveyRenderStats RenderSurvey(const Scene& scene, const CameraProfile& camera_profile,
                               const SurveyRenderOptions& options, const fs::path& out,
                               const std::function<void(int64_t, int64_t)>& progress) {
  fs::create_directories(out);
  const DroneTraits traits = Traits(options.drone);
  const ObjectPhotos photos(DataDir() / "detection");
  const Mesh mesh = BuildSceneMesh(scene, photos);
  const Flight flight(scene.flight, scene.wobble, options.seed);
  const double duration_s = options.duration_s > 0 ? std::min(options.duration_s, flight.duration_s())
                                                   : flight.duration_s();
  const DistortedCamera camera(camera_profile);
  Rasterizer rasterizer(camera.canvas());
  ImageEffects effects(cv::Size(camera_profile.width_px, camera_profile.height_px), options.effects,
                       options.seed);
  H264Encoder encoder({.width_px = camera_profile.width_px, .height_px = camera_profile.height_px,
                       .fps = options.fps, .keyframe_interval = traits.keyframe_interval,
                       .bitrate_kbps = traits.bitrate_kbps});

  RecordingWriter recording(out);
  int64_t frame = 0;
  auto write_packets = [&](const std::vector<EncodedPacket>& packets) {
    for (const EncodedPacket& packet : packets) {
      recording.AddVideo(packet.bytes, FromSeconds(static_cast<double>(packet.pts) / options.fps));
    }
  };

  std::ofstream visibility(out / "visibility.csv");
  visibility << "frame,object,visible_fraction,distance_m,x,y,w,h\n";
  DetectionsCsvWriter oracle_csv(out / "oracle_detections.csv");
  OracleDetector oracle(options.oracle, options.seed);
  const cv::Size image_size(camera_profile.width_px, camera_profile.height_px);

  SurveyRenderStats stats;
  Trajectory truth;
  const int64_t total = static_cast<int64_t>(duration_s * options.fps) + 1;
  cv::Mat canvas_bgr, canvas_depth, bgr, depth;
  constexpr double kExposureS = 0.008;
  for (; frame < total; ++frame) {
    const double t_s = static_cast<double>(frame) / options.fps;
    const auto world_from_cam = [&](double t) { return flight.At(t).world_from_body * camera_profile.body_from_cam; };
    const Eigen::Isometry3d pose = world_from_cam(t_s);
    const auto start = std::chrono::steady_clock::now();
    rasterizer.Render(mesh, pose.inverse(), canvas_bgr, canvas_depth, {40, 40, 40});
    camera.Distort(canvas_bgr, bgr);
    // Image motion of a point 3 m ahead during the exposure.
    const Eigen::Vector3d ahead = (world_from_cam(t_s + kExposureS).inverse() * pose) * Eigen::Vector3d(0, 0, 3);
    const cv::Point2d blur(camera_profile.fx * ahead.x() / ahead.z(), camera_profile.fy * ahead.y() / ahead.z());
    effects.Apply(t_s, blur, bgr);
    stats.render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_packets(encoder.Encode(bgr));
    truth.push_back({t_s, pose});
    camera.DistortDepth(canvas_depth, depth);
    const std::vector<ObjectView> views = ViewObjects(scene, camera_profile, pose, depth);
    for (const ObjectView& view : views) {
      if (view.visible_fraction <= 0) continue;
      visibility << fmt::format("{},{},{:.3f},{:.3f},{:.1f},{:.1f},{:.1f},{:.1f}\n", frame, view.object,
                                view.visible_fraction, view.distance_m, view.box_px.x, view.box_px.y,
                                view.box_px.width, view.box_px.height);
    }
    for (const Detection& d : oracle.Detect(scene, views, frame, FromSeconds(t_s), image_size)) {
      oracle_csv.Write(d);
    }
    if (progress) progress(frame + 1, total);
  }
  write_packets(encoder.Flush());
  visibility.flush();
  if (!visibility) throw std::runtime_error("writing visibility.csv in " + out.string() + " failed");
  oracle_csv.Close();
  WriteTumTrajectory(truth, out / "groundtruth.txt");

  for (const TelemetrySample& sample :
       SimulateTelemetry(flight, options.drone, options.telemetry, duration_s, options.seed)) {
    recording.AddTelemetry(sample);
    ++stats.telemetry_samples;
  }
  WriteObjectsJson(scene, out / "objects.json");
  recording.Close({{"drone", traits.name},
                   {"camera_profile", camera_profile.name},
                   {"firmware", "simulated"},
                   {"start_time", "0"},
                   {"scene", scene.name},
                   {"scene_file", scene.source.string()},
                   {"seed", std::to_string(options.seed)},
                   {"fps", std::to_string(options.fps)},
                   {"duration_s", fmt::format("{:.3f}", duration_s)},
                   {"telemetry_hz", fmt::format("{}", TelemetryRateHz(options.drone))},
                   {"velocity_unit", "dm/s"}});
  stats.frames = frame;
  stats.duration_s = duration_s;
  return stats;
}

}  // namespace amaius
