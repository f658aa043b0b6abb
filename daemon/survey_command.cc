// amaius survey: a live survey in the foreground. The drone's link feeds the pipeline (decoding,
// SLAM, detectors, mapper); a status line says how it goes; on Ctrl-C, SIGTERM or --duration
// the final map and every export are written.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

#include "core/logging.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "daemon/drone_links.h"
#include "daemon/map_runner.h"
#include "daemon/map_server.h"
#include "daemon/progress_line.h"
#include "daemon/sd_notify.h"
#include "daemon/slam_runner.h"
#include "daemon/survey_journal.h"
#include "daemon/survey_pipeline.h"
#include "daemon/survey_recovery.h"
#include "daemon/survey_run.h"
#include "daemon/telemetry_sender.h"
#include "detect/model_files.h"

namespace amaius {
namespace {

CommandLine SurveySpec() {
  CommandLine cli(
      "amaius survey --drone tello|bebop [--address IP] --out DIR [options]",
      "Surveys live from a drone: its video and telemetry go through the SLAM, the\n"
      "obstacle detector and the mapper as they arrive, with a status line (link,\n"
      "battery, tracked frames per second, tracking state, scale, objects, passages).\n"
      "On Ctrl-C, SIGTERM or --duration it writes the final map's exports (report.json,\n"
      "floorplan.svg/png, occupancy.pgm/yaml, map.ply, map.geojson) and the SLAM's\n"
      "trajectories into DIR. Clients follow the map live on the map-update server\n"
      "(server.port, docs/protocol.md). SIGHUP reloads the logging and mapping settings.\n"
      "amaius only observes unless link.flight_control is on.");
  cli.Option("drone", "NAME", "tello (default) or bebop")
      .Option("address", "IP", "the drone's address (default tello.address or bebop.address)")
      .Option("out", "DIR", "output folder (created)")
      .Option("duration", "S", "stop after S seconds (default: until interrupted)")
      .Flag("no-detector", "map without obstacle detection (free space and passages only)");
  AddCommonOptions(cli);
  return cli;
}

std::string StatusLine(const LinkHealth& link, const SurveyStatus& status) {
  std::string stages;
  for (const StageStats& stage : status.stages) {
    if (stage.dropped > 0) stages += fmt::format("  {} dropped {}", stage.name, stage.dropped);
  }
  return fmt::format("{}  battery {}  {:.1f} fps  {}  scale {:.3f}{}  {} objects  {} passages{}",
                     link.connected ? "connected" : "waiting for the drone",
                     status.battery_percent < 0 ? std::string("?")
                                                : fmt::format("{:.0f}%", status.battery_percent),
                     status.tracked_fps, status.tracking, status.scale,
                     status.metric ? " metric" : "", status.objects, status.passages, stages);
}

std::string StatusJson(const LinkHealth& link, const SurveyStatus& status) {
  std::vector<std::string> stages;
  for (const StageStats& s : status.stages) {
    stages.push_back(fmt::format(
        R"({{"name": "{}", "queue": {}, "done": {}, "dropped": {}, "mean_ms": {:.2f}, "max_ms": {:.2f}}})",
        s.name, s.queue_depth, s.done, s.dropped, s.mean_ms, s.max_ms));
  }
  return fmt::format(
      R"({{"link": {{"connected": {}, "last_packet_age_s": {:.2f}, "datagrams": {}, "malformed": {}, "foreign": {}, "video_units": {}, "video_dropped": {}}}, )"
      R"("battery_percent": {:.0f}, "tracked_fps": {:.1f}, "tracking": "{}", "metric": {}, "scale": {:.4f}, "objects": {}, "passages": {}, "stages": [{}]}})",
      link.connected, link.last_packet_age_s, link.datagrams_received, link.datagrams_malformed,
      link.datagrams_foreign, link.video_units, link.video_units_dropped, status.battery_percent,
      status.tracked_fps, status.tracking, status.metric, status.scale, status.objects,
      status.passages, fmt::join(stages, ", "));
}

std::string FileText(const std::filesystem::path& path) {
  if (path.empty()) return "";
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read it for the journal");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// What the journal's first record holds: enough to rebuild the survey without this process.
journal::SurveyRecord JournalHeader(const CommonSetup& setup, const std::string& drone,
                                    const std::filesystem::path& camera_file, const SurveyMetadata& meta) {
  return {drone,
          meta.source,
          meta.detections,
          NowUtc(),
          FileText(setup.config_file),
          setup.config_file.empty() ? std::string("defaults") : setup.config_file.string(),
          setup.overrides,
          FileText(camera_file),
          camera_file.string()};
}

}  // namespace

int RunSurvey(const CommonSetup& setup, const SurveyRun& run) {
  const std::string& drone = run.drone;
  CheckDroneName(drone);
  const std::filesystem::path& out = run.out;
  const int duration_s = run.duration_s;
  auto log = ModuleLogger("survey");

  std::optional<ModelFiles> model;
  CameraProfile camera;
  const std::filesystem::path camera_file =
      ResolveCameraProfilePath(DroneCameraProfile(drone), setup.config_dir);
  SurveyMetadata meta;
  meta.source = fmt::format("{} at {}", drone, DroneAddress(drone, setup.settings));
  meta.poses = "slam";
  std::unique_ptr<SurveyJournal> journal;
  try {
    if (run.detector)
      model = FindModel(setup.settings.detector.model, setup.settings.detector.model_dir);
    meta.detections = model ? setup.settings.detector.model : "none";
    camera = LoadCameraProfile(camera_file);
    std::filesystem::create_directories(out);
    if (setup.settings.survey.journal) {
      if (NeedsFinalizing(out))
        throw InputError(fmt::format("{} holds the journal of a survey that did not finish: amaius finalize {} "
                                     "writes its exports; survey into another folder",
                                     out.string(), out.string()));
      std::filesystem::remove(out / kJournalFile);  // a finished survey's, its exports written
      journal = std::make_unique<SurveyJournal>(out / kJournalFile, setup.settings.survey,
                                                JournalHeader(setup, drone, camera_file, meta));
    }
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }

  boost::asio::io_context io;
  std::optional<MapServer> server;
  if (setup.settings.server.enabled) {
    try {
      server.emplace(io, setup.settings.server);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  std::mutex pose_mutex;
  TelemetryReport latest;  // the pose part, kept by the tracking thread
  SurveyHooks hooks;
  hooks.on_map = [&](std::shared_ptr<const SurveyMap> map) {
    if (journal) {
      std::lock_guard lock(pose_mutex);
      journal->Objects(*map, latest.t_s);
    }
    if (server) server->PublishMap(std::move(map));
  };
  hooks.on_view = [&](const TrackedView& view, const Eigen::Isometry3d& pose) {
    if (journal) journal->View(view, pose);
    if (server) server->PublishPose(view.t_s, pose);
    std::lock_guard lock(pose_mutex);
    latest.t_s = view.t_s;
    latest.position_m = pose.translation();
    latest.yaw_rad = HeadingRad(pose);
  };
  if (journal) {
    hooks.on_detections = [&](int64_t frame, const std::vector<Detection>& detections) {
      journal->Detections(frame, detections);
    };
    hooks.on_state = [&](slam::MapSnapshot snapshot, Trajectory frames, const slam::SlamSummary& summary) {
      journal->MapState(std::move(snapshot), std::move(frames), summary);
    };
    hooks.state_period_s = setup.settings.survey.journal_state_s;
  }
  SurveyPipeline pipeline(setup.settings, camera, model, hooks);
  MappingSettings mapping = setup.settings.mapping;  // reloads change it (the io thread's)
  if (server) {
    server->SetReport([&]() -> std::string {
      const auto map = pipeline.map();
      if (!map) return "";
      meta.created_utc = NowUtc();
      return ReportJson(*map, meta, mapping);
    });
    server->Start();
  }
  const std::unique_ptr<DroneLink> link = MakeDroneLink(io, drone, setup.settings);
  std::optional<TelemetrySender> telemetry;
  if (!setup.settings.server.telemetry_to.empty()) {
    try {
      telemetry.emplace(io, setup.settings.server.telemetry_to,
                        setup.settings.server.telemetry_rate_hz, [&] {
                          TelemetryReport report;
                          {
                            std::lock_guard lock(pose_mutex);
                            report = latest;
                          }
                          const SurveyStatus status = pipeline.Peek();
                          report.tracking = status.tracking;
                          report.link = link->health();
                          report.battery_percent = status.battery_percent;
                          report.objects = status.objects;
                          report.passages = status.passages;
                          report.frames_tracked = status.frames_tracked;
                          return report;
                        });
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    telemetry->Start();
  }
  link->OnTelemetry([&](const TelemetrySample& sample) {
    if (journal) journal->Telemetry(sample);
    pipeline.AddTelemetry(sample);
  });
  link->OnVideo(
      [&](std::span<const uint8_t> unit, Timestamp arrival) { pipeline.AddVideo(unit, arrival); });
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
  boost::asio::signal_set hangup(io, SIGHUP);
  std::function<void()> await_hangup = [&] {
    hangup.async_wait([&](const boost::system::error_code& error, int) {
      if (error) return;
      if (run.reload) {
        try {
          const CommonSetup reloaded = run.reload();  // logging is applied as it loads
          mapping = reloaded.settings.mapping;
          pipeline.SetMappingSettings(mapping);
          if (journal) journal->Settings(JournalHeader(reloaded, drone, camera_file, meta));
          log->info("settings reloaded: logging and mapping apply now, the rest at the next start");
        } catch (const std::exception& e) {
          log->error("reload refused, the running settings stay: {}", e.what());
        }
      }
      await_hangup();
    });
  };
  await_hangup();
  boost::asio::steady_timer watchdog(io);
  std::function<void()> feed_watchdog = [&] {
    const auto period = WatchdogPeriod();
    if (!run.service || !period) return;
    SdNotify("WATCHDOG=1");
    watchdog.expires_after(*period);
    watchdog.async_wait([&](const boost::system::error_code& error) {
      if (!error) feed_watchdog();
    });
  };
  const bool terminal = !run.service && ProgressLine::StderrIsTerminal();
  boost::asio::steady_timer tick(io);
  const auto start = std::chrono::steady_clock::now();
  int64_t seconds = 0;
  std::function<void()> every_second = [&] {
    tick.expires_after(std::chrono::seconds(1));
    tick.async_wait([&](const boost::system::error_code& error) {
      if (error) return;
      ++seconds;
      const LinkHealth health = link->health();
      const SurveyStatus status = pipeline.status();
      if (server) server->PublishStatus(StatusJson(health, status));
      const std::string line = StatusLine(health, status);
      if (run.service) SdNotify("STATUS=" + line);
      if (terminal) {
        std::fprintf(stderr, "\r%s\033[K", line.c_str());
      } else if (seconds % 5 == 0) {
        log->info("{}", line);
      }
      if (duration_s > 0 &&
          std::chrono::steady_clock::now() - start >= std::chrono::seconds(duration_s)) {
        io.stop();
        return;
      }
      every_second();
    });
  };
  log->info("surveying from the {} at {}; results in {}", drone,
            DroneAddress(drone, setup.settings), out.string());
  link->Connect();
  every_second();
  if (run.service) SdNotify("READY=1\nSTATUS=waiting for the drone");
  feed_watchdog();
  io.run();
  if (run.service) SdNotify("STOPPING=1\nSTATUS=writing the final map");
  if (terminal) std::fputc('\n', stderr);
  const LinkHealth health = link->health();

  log->info("stopping: building the final map");
  if (server) server->Stop();
  if (telemetry) telemetry->Stop();
  const SurveyResult result = pipeline.Finish();
  if (journal) journal->MapState(result.slam.snapshot, result.slam.frames, result.slam.summary);
  meta.created_utc = NowUtc();
  try {
    // The SLAM's own outputs first: the survey's map.ply, its points with their objects, is kept.
    WriteSlamOutputs(result.slam, out);
    WriteSurvey(result.map, meta, mapping, out);
  } catch (const std::runtime_error& e) {
    // A full disk or a folder that cannot be written: the journal stays for amaius finalize.
    throw InputError(e.what());
  }
  if (journal) {
    journal->End("finished");
    const journal::JournalStats stats = journal->stats();
    std::printf("journal: %llu records, %llu bytes, %llu writes (%llu failed), %.1f ms per write at most\n",
                static_cast<unsigned long long>(stats.records),
                static_cast<unsigned long long>(stats.bytes_written),
                static_cast<unsigned long long>(stats.flushes),
                static_cast<unsigned long long>(stats.failed_flushes), stats.flush_ms_max);
  }
  std::printf(
      "link: %llu datagrams, %llu foreign, %llu malformed, %llu video units (%llu damaged or "
      "dropped)\n",
      static_cast<unsigned long long>(health.datagrams_received),
      static_cast<unsigned long long>(health.datagrams_foreign),
      static_cast<unsigned long long>(health.datagrams_malformed),
      static_cast<unsigned long long>(health.video_units),
      static_cast<unsigned long long>(health.video_units_dropped));
  std::printf("video: %llu frames decoded, %llu dropped for concealed errors, %llu decode errors\n",
              static_cast<unsigned long long>(result.video.frames_decoded),
              static_cast<unsigned long long>(result.video.frames_dropped),
              static_cast<unsigned long long>(result.video.decode_errors));
  std::printf("slam: %lld frames, %lld tracked, %zu keyframes, %zu points, %d maps\n",
              static_cast<long long>(result.slam.summary.frames),
              static_cast<long long>(result.slam.summary.tracked), result.slam.summary.keyframes,
              result.slam.summary.points, result.slam.summary.maps);
  std::fputs(MapSummaryText(result.map).c_str(), stdout);
  std::printf("-> %s\n", out.string().c_str());
  return kExitOk;
}

namespace {

int Survey(const CommandLine& cli) {
  if (!cli.Has("out")) throw UsageError("--out DIR is required");
  SurveyRun run;
  run.drone = cli.Get("drone", "tello");
  CheckDroneName(run.drone);
  std::vector<std::string> overrides;
  if (cli.Has("address")) overrides.push_back(run.drone + ".address=" + cli.Get("address"));
  const CommonSetup setup = LoadCommon(cli, overrides);
  run.duration_s = cli.GetInt("duration", 0, 0, 24 * 3600);
  run.out = cli.Get("out");
  run.detector = !cli.Has("no-detector");
  run.reload = [&cli, overrides] { return LoadCommon(cli, overrides); };
  return RunSurvey(setup, run);
}

}  // namespace

int SurveyCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius survey", SurveySpec(), Survey, args);
}

}  // namespace amaius
