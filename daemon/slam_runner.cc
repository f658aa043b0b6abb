#include "daemon/slam_runner.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/tum_trajectory.h"
#include "drivers/recording/recording.h"
#include "drivers/recording/replayer.h"
#include "drivers/video/video_decoder.h"
#include "slam/map_export.h"

namespace amaius {
namespace {

// Feeds frames to the SLAM and collects its outputs.
class Feeder {
 public:
  Feeder(const Settings& settings, const CameraProfile& camera, const SlamRunOptions& options)
      : camera_(camera), options_(options), slam_(settings.slam, camera) {}

  bool Done() const { return options_.max_frames >= 0 && frames_ >= options_.max_frames; }

  void Track(const Frame& frame) {
    if (Done()) return;
    if (frame.gray.cols != camera_.width_px || frame.gray.rows != camera_.height_px)
      throw std::runtime_error(fmt::format("frame {} is {}x{}, the camera {}x{}", frame.index,
                                           frame.gray.cols, frame.gray.rows, camera_.width_px,
                                           camera_.height_px));
    const slam::TrackResult result = slam_.Track(frame);
    ++frames_;
    if (options_.on_frame) options_.on_frame(frame, result, slam_);
  }

  slam::Slam& slam() { return slam_; }

  SlamRun Finish() {
    slam_.Finish();
    return CollectSlamRun(slam_);
  }

 private:
  CameraProfile camera_;
  SlamRunOptions options_;
  slam::Slam slam_;
  int64_t frames_ = 0;
};

constexpr double kOfflineBaMaxS = 10.0;  // the setting's upper bound

Settings ForMode(Settings settings, const SlamRunOptions& options) {
  // Offline, each keyframe is mapped before the next frame: repeatable, and as a live
  // mapper that keeps up would do.
  // The solver's time limit is for keeping up live; offline it would make results depend on
  // the machine's load, so only the iteration count bounds it.
  if (!options.realtime) {
    settings.slam.wait_for_mapping = true;
    settings.slam.local_ba_max_s = kOfflineBaMaxS;
  }
  return settings;
}

}  // namespace

SlamRun CollectSlamRun(const slam::Slam& slam) {
  SlamRun run;
  run.summary = slam.Summary();
  run.snapshot = slam.map_snapshot();
  run.keyframes = run.snapshot.keyframes;
  run.frames = slam.FrameTrajectory();
  return run;
}

std::string RecordingCameraProfile(const std::filesystem::path& dir, const Settings& settings) {
  try {
    const YAML::Node meta = YAML::LoadFile((dir / "meta.yaml").string());
    if (meta["camera_profile"]) return meta["camera_profile"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error((dir / "meta.yaml").string() + ": " + e.what());
  }
  return settings.camera.profile;
}

CameraProfile RecordingCamera(const std::filesystem::path& dir, const Settings& settings,
                              const std::filesystem::path& config_dir) {
  return LoadCameraProfile(
      ResolveCameraProfilePath(RecordingCameraProfile(dir, settings), config_dir));
}

SlamRun RunSlamOnRecording(const std::filesystem::path& dir, const Settings& settings,
                           const CameraProfile& camera, const SlamRunOptions& options) {
  const Recording recording = ReadRecording(dir);
  Feeder feeder(ForMode(settings, options), camera, options);
  VideoDecoderOptions decoder_options = VideoDecoderOptions::From(settings.video);
  decoder_options.want_bgr = false;
  VideoDecoder decoder(decoder_options);
  auto on_frame = [&](Frame&& frame) { feeder.Track(frame); };
  std::atomic<bool> stop{false};
  Replay(recording, !options.realtime,
         {[&](const TelemetrySample& sample) { feeder.slam().AddTelemetry(sample); },
          [&](std::span<const uint8_t> unit, Timestamp t) {
            decoder.Feed(unit, t, on_frame);
            decoder.EndOfAccessUnit(on_frame);
            if (feeder.Done()) stop = true;
          }},
         &stop);
  decoder.Flush(on_frame);
  SlamRun run = feeder.Finish();
  run.input_errors = recording.errors;
  return run;
}

SlamRun RunSlamOnImages(const std::filesystem::path& list, const Settings& settings,
                        const CameraProfile& camera, const SlamRunOptions& options) {
  std::ifstream in(list);
  if (!in) throw std::runtime_error("cannot read " + list.string());
  Feeder feeder(ForMode(settings, options), camera, options);
  std::string line;
  int64_t index = 0;
  for (int n = 1; std::getline(in, line) && !feeder.Done(); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    double t_s = 0;
    std::string path;
    if (!(words >> t_s >> path))
      throw std::runtime_error(fmt::format("{}:{}: expected 'time path'", list.string(), n));
    Frame frame;
    frame.index = index++;
    frame.t = FromSeconds(t_s);
    frame.gray = cv::imread((list.parent_path() / path).string(), cv::IMREAD_GRAYSCALE);
    if (frame.gray.empty())
      throw std::runtime_error(fmt::format("{}:{}: cannot read image {}", list.string(), n, path));
    feeder.Track(frame);
  }
  if (index == 0) throw std::runtime_error(list.string() + ": no images listed");
  return feeder.Finish();
}

std::filesystem::path WriteEurocImageList(const std::filesystem::path& cam_dir,
                                          const std::filesystem::path& out_dir) {
  std::ifstream in(cam_dir / "data.csv");
  if (!in) throw std::runtime_error("cannot read " + (cam_dir / "data.csv").string());
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path list_path = out_dir / "rgb.txt";
  std::ofstream list(list_path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos)
      throw std::runtime_error((cam_dir / "data.csv").string() + ": expected 'ns,file'");
    list << fmt::format("{:.6f} {}\n", std::stod(line.substr(0, comma)) * 1e-9,
                        (cam_dir / "data" / line.substr(comma + 1)).string());
  }
  return list_path;
}

CameraProfile LoadEurocCamera(const std::filesystem::path& cam_dir) {
  const cv::FileStorage sensor((cam_dir / "sensor.yaml").string(), cv::FileStorage::READ);
  if (!sensor.isOpened())
    throw std::runtime_error("cannot read " + (cam_dir / "sensor.yaml").string());
  std::vector<double> intrinsics, distortion;
  std::vector<int> resolution;
  sensor["intrinsics"] >> intrinsics;
  sensor["distortion_coefficients"] >> distortion;
  sensor["resolution"] >> resolution;
  if (intrinsics.size() != 4 || resolution.size() != 2 || distortion.size() < 4)
    throw std::runtime_error((cam_dir / "sensor.yaml").string() +
                             ": expected intrinsics, resolution and distortion");
  CameraProfile camera;
  camera.name = "euroc";
  camera.width_px = resolution[0];
  camera.height_px = resolution[1];
  camera.fx = intrinsics[0];
  camera.fy = intrinsics[1];
  camera.cx = intrinsics[2];
  camera.cy = intrinsics[3];
  for (size_t i = 0; i < 4; ++i) camera.distortion[i] = distortion[i];
  return camera;
}

void WriteSlamOutputs(const SlamRun& run, const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  WriteTumTrajectory(run.keyframes, out / "trajectory_kf.txt");
  WriteTumTrajectory(run.frames, out / "trajectory.txt");
  slam::WritePly(run.snapshot, out / "map.ply");
  slam::WriteScaleHistory(run.summary, out / "scale.csv");
  std::ofstream summary(out / "summary.yaml");
  summary << slam::FormatSummary(run.summary, run.snapshot.metric);
  summary.flush();
  if (!summary) throw std::runtime_error("cannot write " + (out / "summary.yaml").string());
}

}  // namespace amaius
