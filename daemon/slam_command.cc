// amaius slam: the SLAM on a recording or simulator folder, or on an image list, writing the
// trajectories, the map points and a summary.
#include <fmt/format.h>

#include <cstdio>

#include "core/camera_profile.h"
#include "core/config_reader.h"
#include "core/logging.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "daemon/progress_line.h"
#include "daemon/slam_runner.h"
#include "slam/map_export.h"

namespace amaius {
namespace {

CommandLine SlamSpec() {
  CommandLine cli(
      "amaius slam DIR --out OUT [options]\n       amaius slam --images LIST --camera FILE --out "
      "OUT [options]",
      "Monocular SLAM on a recording or simulator folder (video.h264, telemetry.csv,\n"
      "meta.yaml), made metric and gravity-aligned with the telemetry; or on an image list\n"
      "(TUM style: 'time path' per line, paths relative to the list) with no telemetry.\n"
      "Writes trajectory_kf.txt and trajectory.txt (TUM, world_from_cam), map.ply,\n"
      "scale.csv and summary.yaml in OUT.");
  cli.Positionals("DIR", "a recording or simulator folder", 0, 1)
      .Option("out", "OUT", "output folder (created)")
      .Option("images", "LIST", "an image list instead of a recording")
      .Option("camera", "FILE",
              "camera profile (.yaml) or intrinsics text; default: the recording's meta.yaml")
      .Option("scale", "MODE", "window (default), initialisation (the paper's) or none")
      .Option("max-frames", "N", "stop after N frames")
      .Flag("realtime",
            "feed frames at their recorded pace; local mapping runs alongside as live (default: "
            "each keyframe is mapped before the next frame, repeatable)")
      .Flag("quiet", "no progress line");
  AddCommonOptions(cli);
  return cli;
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
  if (cli.Has("images") == !cli.positionals().empty())
    throw UsageError("give either DIR or --images LIST");
  if (cli.Has("images") && !cli.Has("camera")) throw UsageError("--images needs --camera");
  std::vector<std::string> overrides;
  if (cli.Has("scale")) overrides.push_back("slam.scale=" + cli.Get("scale"));
  const CommonSetup setup = LoadCommon(cli, overrides);
  auto log = ModuleLogger("slam");

  SlamRunOptions options;
  options.realtime = cli.Has("realtime");
  options.max_frames = MaxFrames(cli);
  const bool images = cli.Has("images");
  try {
    const CameraProfile camera =
        cli.Has("camera") ? LoadCameraFile(cli.Get("camera"))
                          : RecordingCamera(cli.positionals()[0], setup.settings, setup.config_dir);
    ProgressLine line("slam", 0, !cli.Has("quiet") && ProgressLine::StderrIsTerminal());
    int64_t frames = 0;
    options.on_frame = [&](const Frame& frame, const slam::TrackResult& result,
                           const slam::Slam& slam) {
      log->debug("frame {} t {:.3f} state {} points {} keyframe {} {:.1f} ms{}", frame.index,
                 result.t_s, static_cast<int>(result.state), result.points.size(), result.keyframe,
                 result.tracking_ms,
                 result.state == slam::TrackingState::kNotInitialised
                     ? " (" + slam.last_init_failure() + ")"
                     : "");
      if (result.initialised)
        log->info("initialised at frame {} (t {:.2f} s); {} frames before it placed too, from {}",
                  frame.index, result.t_s, result.earlier.size(),
                  result.earlier.empty() ? frame.index : result.earlier.front().frame_index);
      if (result.relocalised) log->info("relocalised at frame {}", frame.index);
      if (result.new_map)
        log->warn("{}: new map {} at frame {}",
                  result.scale_contradicted ? "the telemetry contradicts the map's scale"
                                            : "lost too long",
                  result.map_index, frame.index);
      line.Update(++frames);
    };
    const SlamRun run =
        images ? RunSlamOnImages(cli.Get("images"), setup.settings, camera, options)
               : RunSlamOnRecording(cli.positionals()[0], setup.settings, camera, options);
    line.Finish();
    for (const std::string& error : run.input_errors) log->warn("{}", error);
    WriteSlamOutputs(run, cli.Get("out"));
    std::fputs(slam::FormatSummary(run.summary, run.snapshot.metric).c_str(), stdout);
    return run.summary.initialised_frame >= 0 ? kExitOk : kExitFailure;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

}  // namespace

int SlamCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius slam", SlamSpec(), Run, args);
}

}  // namespace amaius
