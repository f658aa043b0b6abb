// amaius record (a live drone link into a recording folder) and amaius replay (a recording
// re-emitted with its timing: telemetry rows and decoded-frame checksums for now; the full
// pipeline plugs in later).
#include <fmt/format.h>

#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

#include "core/logging.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "drivers/recording/recording.h"
#include "drivers/recording/replayer.h"
#include "daemon/drone_links.h"
#include "drivers/video/frame_checksum.h"
#include "drivers/video/video_decoder.h"

namespace amaius {
namespace {

CommandLine RecordSpec() {
  CommandLine cli("amaius record --drone tello|bebop [--address IP] [--duration S] --out DIR",
                  "Records a live drone link: DIR/video.h264 (Annex-B as received) with\n"
                  "video_index.csv, DIR/telemetry.csv (SI units, t on the monotonic arrival clock)\n"
                  "and DIR/meta.yaml. Flushed every second; stops after --duration or on Ctrl-C.");
  cli.Option("drone", "NAME", "tello (default) or bebop")
      .Option("address", "IP", "the drone's address (default tello.address or bebop.address)")
      .Option("duration", "S", "stop after S seconds (default: until interrupted)")
      .Option("out", "DIR", "recording folder (created)");
  AddCommonOptions(cli);
  return cli;
}

int Record(const CommandLine& cli) {
  if (!cli.Has("out")) throw UsageError("--out DIR is required");
  const std::string drone = cli.Get("drone", "tello");
  CheckDroneName(drone);
  std::vector<std::string> overrides;
  if (cli.Has("address")) overrides.push_back(drone + ".address=" + cli.Get("address"));
  const CommonSetup setup = LoadCommon(cli, overrides);
  const int duration_s = cli.GetInt("duration", 0, 0, 24 * 3600);

  boost::asio::io_context io;
  RecordingWriter recording(cli.Get("out"));
  std::mutex mutex;  // the link's handlers and the flush timer share the writer
  Settings observe_only = setup.settings;
  observe_only.link.flight_control = false;  // recording never flies
  const std::unique_ptr<DroneLink> drone_link = MakeDroneLink(io, drone, observe_only);
  DroneLink& link = *drone_link;
  link.OnTelemetry([&](const TelemetrySample& sample) {
    std::lock_guard lock(mutex);
    recording.AddTelemetry(sample);
  });
  link.OnVideo([&](std::span<const uint8_t> unit, Timestamp arrival) {
    std::lock_guard lock(mutex);
    recording.AddVideo(unit, arrival);
  });
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
  boost::asio::steady_timer flush(io);
  const auto start = std::chrono::steady_clock::now();
  std::function<void()> every_second = [&] {
    flush.expires_after(std::chrono::seconds(1));
    flush.async_wait([&](const boost::system::error_code& error) {
      if (error) return;
      {
        std::lock_guard lock(mutex);
        recording.Flush();
      }
      const LinkHealth health = link.health();
      std::fprintf(stderr, "\r%s  %lld frames  %lld telemetry  %llu foreign  %llu malformed   ",
                   health.connected ? "connected" : "waiting for the drone",
                   static_cast<long long>(recording.frames()), static_cast<long long>(recording.telemetry_samples()),
                   static_cast<unsigned long long>(health.datagrams_foreign),
                   static_cast<unsigned long long>(health.datagrams_malformed));
      if (duration_s > 0 && std::chrono::steady_clock::now() - start >= std::chrono::seconds(duration_s)) {
        io.stop();
        return;
      }
      every_second();
    });
  };
  link.Connect();
  every_second();
  io.run();
  std::fprintf(stderr, "\n");
  const LinkHealth health = link.health();
  recording.Close({{"drone", drone},
                   {"camera_profile", DroneCameraProfile(drone)},
                   {"firmware", "unknown"},
                   {"address", DroneAddress(drone, setup.settings)},
                   {"start_time", fmt::format("{}", std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()))},
                   {"datagrams_received", std::to_string(health.datagrams_received)},
                   {"datagrams_foreign", std::to_string(health.datagrams_foreign)},
                   {"datagrams_malformed", std::to_string(health.datagrams_malformed)},
                   {"velocity_unit", drone == "tello" ? setup.settings.tello.velocity_unit : "m/s"}});
  std::printf("%lld frames, %lld telemetry samples -> %s\n", static_cast<long long>(recording.frames()),
              static_cast<long long>(recording.telemetry_samples()), cli.Get("out").c_str());
  return kExitOk;
}

CommandLine ReplaySpec() {
  CommandLine cli("amaius replay DIR [--fast] [--telemetry-out CSV] [--frames-out CSV]",
                  "Re-emits a recording's telemetry and video with their original timing (or as fast\n"
                  "as possible), decoding the video as a live link would.");
  cli.Positionals("DIR", "a recording folder (amaius record or amaius sim render)", 1, 1)
      .Flag("fast", "as fast as possible instead of the original pace")
      .Option("telemetry-out", "CSV", "write the re-emitted telemetry rows")
      .Option("frames-out", "CSV", "write frame,t_s,checksum of every decoded frame (FNV-1a of the gray image)");
  AddCommonOptions(cli);
  return cli;
}

int Replay(const CommandLine& cli) {
  const CommonSetup setup = LoadCommon(cli);
  Recording recording;
  try {
    recording = ReadRecording(cli.positionals()[0]);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  for (const std::string& error : recording.errors) ModuleLogger("replay")->warn("{}", error);
  std::optional<TelemetryCsvWriter> telemetry_out;
  if (cli.Has("telemetry-out")) telemetry_out.emplace(cli.Get("telemetry-out"));
  std::optional<CsvFile> frames_out;
  if (cli.Has("frames-out")) frames_out.emplace(cli.Get("frames-out"), "frame,t_s,checksum");
  VideoDecoderOptions options = VideoDecoderOptions::From(setup.settings.video);
  options.want_bgr = false;
  VideoDecoder decoder(options);
  int64_t frames = 0;
  auto on_frame = [&](Frame&& frame) {
    ++frames;
    if (frames_out) {
      frames_out->stream() << fmt::format("{},{:.6f},{:016x}\n", frame.index, ToSeconds(frame.t), GrayChecksum(frame.gray));
    }
  };
  std::atomic<bool> stop{false};
  const int64_t events = amaius::Replay(
      recording, cli.Has("fast"),
      {[&](const TelemetrySample& sample) {
         if (telemetry_out) telemetry_out->Write(sample);
       },
       [&](std::span<const uint8_t> unit, Timestamp t) {
         decoder.Feed(unit, t, on_frame);
         decoder.EndOfAccessUnit(on_frame);  // a recording holds whole access units
       }},
      &stop);
  decoder.Flush(on_frame);
  if (telemetry_out) telemetry_out->Close();
  if (frames_out) frames_out->Close();
  std::printf("%lld events: %zu telemetry samples, %zu video units, %lld frames decoded (%llu damaged dropped)\n",
              static_cast<long long>(events), recording.telemetry.size(), recording.video.size(),
              static_cast<long long>(frames), static_cast<unsigned long long>(decoder.stats().frames_dropped));
  return kExitOk;
}

}  // namespace

int RecordCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius record", RecordSpec(), Record, args);
}

int ReplayCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius replay", ReplaySpec(), Replay, args);
}

}  // namespace amaius
