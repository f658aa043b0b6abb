// amaius slam: the SLAM on a recording or simulator folder, or on an image list, writing the
// trajectories, the map points and a summary.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/camera_profile.h"
#include "core/logging.h"
#include "core/tum_trajectory.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "daemon/progress_line.h"
#include "drivers/recording/recording.h"
#include "drivers/recording/replayer.h"
#include "drivers/video/video_decoder.h"
#include "slam/map_export.h"
#include "slam/slam.h"

namespace amaius {
namespace {

CommandLine SlamSpec() {
  CommandLine cli("amaius slam DIR --out OUT [options]\n       amaius slam --images LIST --camera FILE --out OUT [options]",
                  "Monocular SLAM on a recording or simulator folder (video.h264, telemetry.csv,\n"
                  "meta.yaml), made metric and gravity-aligned with the telemetry; or on an image list\n"
                  "(TUM style: 'time path' per line, paths relative to the list) with no telemetry.\n"
                  "Writes trajectory_kf.txt and trajectory.txt (TUM, world_from_cam), map.ply,\n"
                  "scale.csv and summary.yaml in OUT.");
  cli.Positionals("DIR", "a recording or simulator folder", 0, 1)
      .Option("out", "OUT", "output folder (created)")
      .Option("images", "LIST", "an image list instead of a recording")
      .Option("camera", "FILE", "camera profile (.yaml) or intrinsics text; default: the recording's meta.yaml")
      .Option("scale", "MODE", "window (default), initialisation (the paper's) or none")
      .Option("max-frames", "N", "stop after N frames")
      .Flag("realtime", "feed frames at their recorded pace; local mapping runs alongside as live (default: "
                        "each keyframe is mapped before the next frame, repeatable)")
      .Flag("quiet", "no progress line");
  AddCommonOptions(cli);
  return cli;
}

CameraProfile RecordingCamera(const std::filesystem::path& dir, const CommonSetup& setup) {
  std::string profile = setup.settings.camera.profile;
  try {
    const YAML::Node meta = YAML::LoadFile((dir / "meta.yaml").string());
    if (meta["camera_profile"]) profile = meta["camera_profile"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw InputError((dir / "meta.yaml").string() + ": " + e.what());
  }
  return LoadCameraProfile(ResolveCameraProfilePath(profile, setup.config_dir));
}

struct ImageEntry {
  double t_s;
  std::filesystem::path path;
};

std::vector<ImageEntry> ReadImageList(const std::filesystem::path& list) {
  std::ifstream in(list);
  if (!in) throw InputError("cannot read " + list.string());
  std::vector<ImageEntry> entries;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    ImageEntry entry;
    std::string path;
    if (!(words >> entry.t_s >> path)) throw InputError(fmt::format("{}:{}: expected 'time path'", list.string(), n));
    entry.path = list.parent_path() / path;
    entries.push_back(entry);
  }
  if (entries.empty()) throw InputError(list.string() + ": no images listed");
  return entries;
}

int64_t MaxFrames(const CommandLine& cli) {
  if (!cli.Has("max-frames")) return -1;
  try {
    return std::stoll(cli.Get("max-frames"));
  } catch (const std::logic_error&) {
    throw UsageError("--max-frames: expected a whole number");
  }
}

int Run(const CommandLine& cli) {
  if (!cli.Has("out")) throw UsageError("--out is required");
  if (cli.Has("images") == !cli.positionals().empty()) throw UsageError("give either DIR or --images LIST");
  if (cli.Has("images") && !cli.Has("camera")) throw UsageError("--images needs --camera");
  std::vector<std::string> overrides;
  if (!cli.Has("realtime")) overrides.push_back("slam.wait_for_mapping=true");
  if (cli.Has("scale")) overrides.push_back("slam.scale=" + cli.Get("scale"));
  const CommonSetup setup = LoadCommon(cli, overrides);
  const std::filesystem::path out = cli.Get("out");
  std::filesystem::create_directories(out);
  const int64_t max_frames = MaxFrames(cli);
  auto log = ModuleLogger("slam");

  CameraProfile camera = cli.Has("camera") ? LoadCameraFile(cli.Get("camera"))
                                           : RecordingCamera(cli.positionals()[0], setup);
  slam::Slam slam(setup.settings.slam, camera);
  int64_t frames = 0;
  auto track = [&](const Frame& frame) {
    if (max_frames >= 0 && frames >= max_frames) return;
    if (frame.gray.cols != camera.width_px || frame.gray.rows != camera.height_px)
      throw InputError(fmt::format("frame {} is {}x{}, the camera {}x{}", frame.index, frame.gray.cols,
                                   frame.gray.rows, camera.width_px, camera.height_px));
    const slam::TrackResult result = slam.Track(frame);
    log->debug("frame {} t {:.3f} state {} points {} keyframe {} {:.1f} ms", frame.index, result.t_s,
               static_cast<int>(result.state), result.points.size(), result.keyframe, result.tracking_ms);
    if (result.initialised) log->info("initialised at frame {} (t {:.2f} s)", frame.index, result.t_s);
    if (result.relocalised) log->info("relocalised at frame {}", frame.index);
    if (result.new_map) log->warn("lost too long: new map {} at frame {}", result.map_index, frame.index);
    ++frames;
  };

  const bool progress = !cli.Has("quiet") && ProgressLine::StderrIsTerminal();
  if (cli.Has("images")) {
    const std::vector<ImageEntry> entries = ReadImageList(cli.Get("images"));
    ProgressLine line("slam", static_cast<int64_t>(entries.size()), progress);
    for (size_t i = 0; i < entries.size(); ++i) {
      Frame frame;
      frame.index = static_cast<int64_t>(i);
      frame.t = FromSeconds(entries[i].t_s);
      frame.gray = cv::imread(entries[i].path.string(), cv::IMREAD_GRAYSCALE);
      if (frame.gray.empty()) throw InputError("cannot read image " + entries[i].path.string());
      track(frame);
      line.Update(frames);
    }
    line.Finish();
  } else {
    Recording recording;
    try {
      recording = ReadRecording(cli.positionals()[0]);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    for (const std::string& error : recording.errors) log->warn("{}", error);
    VideoDecoderOptions options = VideoDecoderOptions::From(setup.settings.video);
    options.want_bgr = false;
    VideoDecoder decoder(options);
    ProgressLine line("slam", static_cast<int64_t>(recording.video.size()), progress);
    auto on_frame = [&](Frame&& frame) {
      track(frame);
      line.Update(frames);
    };
    Replay(recording, !cli.Has("realtime"),
           {[&](const TelemetrySample& sample) { slam.AddTelemetry(sample); },
            [&](std::span<const uint8_t> unit, Timestamp t) {
              decoder.Feed(unit, t, on_frame);
              decoder.EndOfAccessUnit(on_frame);
            }});
    decoder.Flush(on_frame);
    line.Finish();
  }
  slam.Finish();

  const slam::SlamSummary summary = slam.Summary();
  const slam::MapSnapshot snapshot = slam.map_snapshot();
  try {
    WriteTumTrajectory(snapshot.keyframes, out / "trajectory_kf.txt");
    WriteTumTrajectory(slam.FrameTrajectory(), out / "trajectory.txt");
    slam::WritePly(snapshot, out / "map.ply");
    slam::WriteScaleHistory(summary, out / "scale.csv");
    std::ofstream(out / "summary.yaml") << slam::FormatSummary(summary, snapshot.metric);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::fputs(slam::FormatSummary(summary, snapshot.metric).c_str(), stdout);
  return summary.initialised_frame >= 0 ? kExitOk : kExitFailure;
}

}  // namespace

int SlamCommand(const std::vector<std::string>& args) { return RunGuarded("amaius slam", SlamSpec(), Run, args); }

}  // namespace amaius
