// amaius sim: the simulator's commands. For now: "stills", a video made from photographs.
#include <fmt/format.h>

#include <cstdio>
#include <optional>
#include <opencv2/imgcodecs.hpp>

#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "drivers/video/video_file_writer.h"
#include "core/camera_profile.h"
#include "daemon/progress_line.h"
#include "sim/scene.h"
#include "sim/still_flyover.h"
#include "sim/survey_render.h"
#include "sim/bebop_emulator.h"
#include "sim/tello_emulator.h"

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
  options.telemetry = TelemetryNoise::From(sim);
  options.effects = ImageEffectsOptions::From(sim);
  if (cli.Has("clean")) options.effects = {0, 0, 0, 0};
  options.oracle = OracleOptions::From(sim);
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

void AddFaultOptions(CommandLine& cli) {
  cli.Option("loss", "PCT", "drop this percentage of the datagrams it sends")
      .Option("duplicate", "PCT", "send this percentage twice")
      .Option("reorder", "PCT", "hold this percentage back and send it after the next")
      .Option("delay", "MS", "add this delay to every datagram")
      .Option("malformed", "N", "garbage datagrams per second")
      .Option("silent-from", "S", "go silent S seconds after the handshake ...")
      .Option("silent-for", "S", "... for S seconds");
}

EmulatorFaults ReadFaults(const CommandLine& cli) {
  EmulatorFaults faults;
  faults.loss_percent = cli.GetInt("loss", 0, 0, 100);
  faults.duplicate_percent = cli.GetInt("duplicate", 0, 0, 100);
  faults.reorder_percent = cli.GetInt("reorder", 0, 0, 100);
  faults.extra_delay_ms = cli.GetInt("delay", 0, 0, 10000);
  faults.malformed_per_s = cli.GetInt("malformed", 0, 0, 1000);
  faults.silent_from_s = cli.Has("silent-from") ? cli.GetInt("silent-from", 0, 0, 86400) : -1;
  faults.silent_for_s = cli.GetInt("silent-for", 0, 0, 86400);
  return faults;
}

CommandLine TelloSpec() {
  CommandLine cli("amaius sim tello [--recording DIR] [--address IP] [options]",
                  "A Tello emulator on the wire: answers the SDK commands, sends state at 10 Hz and,\n"
                  "after streamon, the recording's video in 1460-byte datagrams at its frame rate.\n"
                  "Runs until Ctrl-C or --duration.");
  cli.Option("recording", "DIR", "a recording folder to stream (amaius sim render); default: hover, no video")
      .Option("video", "FILE", "or an H.264 file to stream (.h264, .mp4) ...")
      .Option("trajectory", "TUM", "... with telemetry from its camera's trajectory (TUM, z up)")
      .Option("address", "IP", "address to listen on (default 127.0.0.1; 192.168.10.1 as a real Tello)")
      .Option("port", "N", "command port (default 8889)")
      .Option("state-port", "N", "the controller's state port (default 8890)")
      .Option("video-port", "N", "the controller's video port (default 11111)")
      .Option("duration", "S", "stop after S seconds");
  AddFaultOptions(cli);
  AddCommonOptions(cli);
  return cli;
}

CommandLine BebopSpec() {
  CommandLine cli("amaius sim bebop [--recording DIR] [--address IP] [options]",
                  "A Bebop 2 emulator on the wire: the discovery handshake, ARNetworkAL with\n"
                  "acknowledgements, navdata at 5 Hz and, after VideoEnable, the recording's video as RTP\n"
                  "at its frame rate. Runs until Ctrl-C or --duration.");
  cli.Option("recording", "DIR", "a recording folder to stream (amaius sim render --drone bebop); default: hover")
      .Option("video", "FILE", "or an H.264 file to stream (.h264, .mp4) ...")
      .Option("trajectory", "TUM", "... with telemetry from its camera's trajectory (TUM, z up)")
      .Option("address", "IP", "address to listen on (default 127.0.0.1; 192.168.42.1 as a real Bebop)")
      .Option("port", "N", "discovery port (default 44444)")
      .Option("c2d-port", "N", "the port it takes ARNetwork frames on, told in the handshake (default 54321)")
      .Option("stream-port", "N", "the port its RTP video comes from (default 5004)")
      .Option("duration", "S", "stop after S seconds");
  AddFaultOptions(cli);
  AddCommonOptions(cli);
  return cli;
}

// Runs an emulator until Ctrl-C or --duration.
void RunEmulator(const CommandLine& cli, boost::asio::io_context& io) {
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
  boost::asio::steady_timer deadline(io);
  if (const int duration_s = cli.GetInt("duration", 0, 0, 86400); duration_s > 0) {
    deadline.expires_after(std::chrono::seconds(duration_s));
    deadline.async_wait([&](const boost::system::error_code& error) {
      if (!error) io.stop();
    });
  }
  io.run();
}

int Tello(const CommandLine& cli) {
  LoadCommon(cli);
  TelloEmulatorOptions options;
  options.address = cli.Get("address", "127.0.0.1");
  options.command_port = cli.GetInt("port", 8889, 1, 65535);
  options.controller_state_port = cli.GetInt("state-port", 8890, 1, 65535);
  options.controller_video_port = cli.GetInt("video-port", 11111, 1, 65535);
  options.recording = cli.Get("recording");
  options.video = cli.Get("video");
  options.trajectory = cli.Get("trajectory");
  options.faults = ReadFaults(cli);
  boost::asio::io_context io;
  std::optional<TelloEmulator> emulator;
  try {
    emulator.emplace(io, options);
  } catch (const std::exception& e) {
    throw InputError(std::string("tello emulator: ") + e.what());
  }
  emulator->Start();
  std::fprintf(stderr, "tello emulator on %s:%d\n", options.address.c_str(), options.command_port);
  RunEmulator(cli, io);
  const TelloEmulatorStats stats = emulator->stats();
  std::printf("%llu commands, %llu state datagrams, %llu video frames\n",
              static_cast<unsigned long long>(stats.commands), static_cast<unsigned long long>(stats.state_datagrams),
              static_cast<unsigned long long>(stats.video_frames));
  return kExitOk;
}

int Bebop(const CommandLine& cli) {
  LoadCommon(cli);
  BebopEmulatorOptions options;
  options.address = cli.Get("address", "127.0.0.1");
  options.discovery_port = cli.GetInt("port", 44444, 1, 65535);
  options.c2d_port = cli.GetInt("c2d-port", 54321, 1, 65535);
  options.stream_port = cli.GetInt("stream-port", 5004, 1, 65535);
  options.control_port = options.stream_port + 1;
  options.recording = cli.Get("recording");
  options.video = cli.Get("video");
  options.trajectory = cli.Get("trajectory");
  options.faults = ReadFaults(cli);
  boost::asio::io_context io;
  std::optional<BebopEmulator> emulator;
  try {
    emulator.emplace(io, options);
  } catch (const std::exception& e) {
    throw InputError(std::string("bebop emulator: ") + e.what());
  }
  emulator->Start();
  std::fprintf(stderr, "bebop emulator on %s:%d\n", options.address.c_str(), options.discovery_port);
  RunEmulator(cli, io);
  const BebopEmulatorStats stats = emulator->stats();
  std::printf("%llu handshakes, %llu frames received, %llu navdata datagrams, %llu video frames\n",
              static_cast<unsigned long long>(stats.handshakes), static_cast<unsigned long long>(stats.frames_received),
              static_cast<unsigned long long>(stats.navdata_datagrams), static_cast<unsigned long long>(stats.video_frames));
  for (const std::string& command : stats.flight_commands) std::printf("flight command: %s\n", command.c_str());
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
                        {"stills", "a video made from photographs", StillsSpec, Stills},
                        {"tello", "a Tello emulator on the wire, streaming a recording", TelloSpec, Tello},
                        {"bebop", "a Bebop 2 emulator on the wire, streaming a recording", BebopSpec, Bebop}},
                       args);
}

}  // namespace amaius
