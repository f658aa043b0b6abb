// amaius sim: the simulator's commands. For now: "stills", a video made from photographs.
#include <fmt/format.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "drivers/video/video_file_writer.h"
#include "core/camera_profile.h"
#include "daemon/progress_line.h"
#include "sim/scene.h"
#include "sim/still_flyover.h"
#include "sim/survey_render.h"

namespace amaius {
namespace {

CommandLine StillsSpec() {
  CommandLine cli("amaius sim stills IMAGE... --out FILE [options]",
                  "Makes an H.264 video from photographs: the camera drifts and zooms slowly over\n"
                  "each one in turn. Used for the demo and for detector checks on real images.");
  cli.Positionals("IMAGE...", "photographs (.jpg, .png), shown in the order given", 1, -1)
      .Option("out", "FILE", "video to write (.mp4, .mkv or .h264)")
      .Option("size", "WxH", "frame size in pixels (default 960x720, the Tello's)")
      .Option("fps", "N", "frames per second (default 30)")
      .Option("seconds-per-image", "S", "time on each photograph in whole seconds (default 3)");
  AddCommonOptions(cli);
  return cli;
}

cv::Size ParseSize(const std::string& text) {
  int width = 0, height = 0;
  char separator = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &width, &separator, &height) != 3 || separator != 'x' ||
      width < 16 || height < 16 || width > 8192 || height > 8192 || width % 2 || height % 2) {
    throw UsageError(fmt::format("--size: expected WxH with even sizes 16..8192, got '{}'", text));
  }
  return {width, height};
}

CommandLine RenderSpec() {
  CommandLine cli("amaius sim render SCENE.yaml --drone tello|bebop --out DIR [options]",
                  "Flies a scene's survey flight and writes it in the recording layout: video.h264\n"
                  "(with video_index.csv), telemetry.csv as the drone reports it, meta.yaml, and the\n"
                  "ground truth groundtruth.txt (TUM, camera to world) and objects.json.\n"
                  "Built-in scenes are in sim/scenes/.");
  cli.Positionals("SCENE.yaml", "the scene to fly through", 1, 1)
      .Option("drone", "NAME", "tello (960x720, 10 Hz state) or bebop (856x480, 5 Hz navdata)")
      .Option("out", "DIR", "output folder (created)")
      .Option("seed", "N", "seed of the wobble, noise and telemetry (default 1)")
      .Option("duration", "S", "render only the first S seconds (default: the whole flight)")
      .Flag("clean", "no sensor noise, blur, vignetting or exposure drift")
      .Flag("quiet", "no progress line");
  AddCommonOptions(cli);
  return cli;
}

int Render(const CommandLine& cli) {
  if (!cli.Has("out")) throw UsageError("--out DIR is required");
  const std::string drone = cli.Get("drone", "tello");
  if (drone != "tello" && drone != "bebop") throw UsageError("--drone: expected tello or bebop");
  const CommonSetup setup = LoadCommon(cli);
  SurveyRenderOptions options;
  options.drone = drone == "tello" ? Drone::kTello : Drone::kBebop;
  options.seed = static_cast<uint64_t>(cli.GetInt("seed", 1, 0, 1 << 30));
  options.duration_s = cli.GetInt("duration", 0, 0, 24 * 3600);
  const SimSettings& sim = setup.settings.sim;
  options.telemetry = {sim.velocity_noise_m_s, sim.velocity_bias_m_s, sim.attitude_noise_rad,
                       sim.height_noise_m, sim.stamp_jitter_s};
  options.effects = {sim.image_noise_sigma, sim.vignetting, sim.exposure_swing, sim.motion_blur};
  if (cli.Has("clean")) options.effects = {0, 0, 0, 0};
  options.oracle = {sim.oracle_min_visible_fraction, sim.oracle_max_distance_m, sim.oracle_miss_probability,
                    sim.oracle_false_positives_per_frame, sim.oracle_confusion_probability, sim.oracle_box_jitter};
  const Scene scene = LoadScene(cli.positionals()[0]);
  const CameraProfile camera = LoadCameraProfile(
      ResolveCameraProfilePath(drone == "tello" ? "tello" : "bebop2", setup.config_dir));
  ProgressLine progress("frames", 0, !cli.Has("quiet") && ProgressLine::StderrIsTerminal());
  const SurveyRenderStats stats = RenderSurvey(scene, camera, options, cli.Get("out"),
                                               [&](int64_t done, int64_t) { progress.Update(done); });
  progress.Finish();
  std::printf("%s: %lld frames (%.1f s, %.1f frames/s rendered), %lld telemetry samples -> %s\n",
              scene.name.c_str(), static_cast<long long>(stats.frames), stats.duration_s,
              stats.frames / std::max(stats.render_s, 1e-9),
              static_cast<long long>(stats.telemetry_samples), cli.Get("out").c_str());
  return kExitOk;
}

int Stills(const CommandLine& cli) {
  if (!cli.Has("out")) throw UsageError("--out FILE is required");
  LoadCommon(cli);
  const cv::Size size = ParseSize(cli.Get("size", "960x720"));
  const int fps = cli.GetInt("fps", 30, 1, 240);
  const int frames_per_image = fps * cli.GetInt("seconds-per-image", 3, 1, 3600);
  std::vector<cv::Mat> stills;
  for (const auto& path : cli.positionals()) {
    stills.push_back(cv::imread(path));
    if (stills.back().empty()) throw InputError("cannot read image " + path);
  }
  VideoFileWriter writer(cli.Get("out"), size.width, size.height, fps);
  for (const cv::Mat& still : stills) {
    for (int i = 0; i < frames_per_image; ++i) {
      writer.Write(StillFlyoverFrame(still, static_cast<double>(i) / (frames_per_image - 1), size));
    }
  }
  writer.Close();
  std::printf("%zu frames (%dx%d, %d fps) -> %s\n", stills.size() * frames_per_image, size.width,
              size.height, fps, cli.Get("out").c_str());
  return kExitOk;
}

}  // namespace

int SimCommand(const std::vector<std::string>& args) {
  return RunSubcommand("amaius sim",
                       {{"render", "a simulated survey with ground truth, in the recording layout", RenderSpec, Render},
                        {"stills", "a video made from photographs", StillsSpec, Stills}},
                       args);
}

}  // namespace amaius
