// amaius map: obstacle volumes, their refinement and the accessibility map of a recording or
// simulator folder, with its exports.
#include <fmt/format.h>

#include <cstdio>

#include "core/config_reader.h"
#include "core/logging.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "daemon/map_runner.h"
#include "daemon/progress_line.h"
#include "daemon/slam_runner.h"

namespace amaius {
namespace {

CommandLine MapSpec() {
  CommandLine cli(
      "amaius map DIR --out OUT [options]",
      "Lifts each detection into a 3D volume with the map points inside it, refines the\n"
      "volumes into objects (amaius's incremental mode, or the seed paper's Algorithm 1),\n"
      "and analyses the floor plan: passages with their clear width and a verdict per\n"
      "mobility profile, turning spaces, protruding objects. Writes report.json,\n"
      "map.ply, floorplan.svg, floorplan.png, occupancy.pgm + occupancy.yaml and\n"
      "map.geojson in OUT; prints the objects after each refinement stage.");
  cli.Positionals("DIR", "a recording or simulator folder", 1, 1)
      .Option("out", "OUT", "output folder (created)")
      .Option("poses", "SOURCE", "groundtruth (a simulator folder's) or slam (default)")
      .Option("detections", "SOURCE",
              "oracle (a simulator folder's oracle_detections.csv) or a detections CSV "
              "of amaius detect (default: DIR/detections.csv)")
      .Option("refine", "MODE", "amaius (default) or paper")
      .Option("routes", "FILE",
              "also measure the passages named in this map file (e.g. objects.json)")
      .Flag("groundtruth-frame",
            "with slam poses: express the map in the simulator's frame, to score it")
      .Flag("quiet", "no progress line");
  AddCommonOptions(cli);
  return cli;
}

int Run(const CommandLine& cli) {
  if (!cli.Has("out")) throw UsageError("--out is required");
  std::vector<std::string> overrides;
  if (cli.Has("refine")) overrides.push_back("mapping.refine=" + cli.Get("refine"));
  const CommonSetup setup = LoadCommon(cli, overrides);
  auto log = ModuleLogger("mapping");
  const std::filesystem::path dir = cli.positionals()[0];
  MapRunOptions options;
  options.poses = cli.Get("poses", "slam");
  if (options.poses != "groundtruth" && options.poses != "slam") {
    throw UsageError("--poses: expected groundtruth or slam, got '" + options.poses + "'");
  }
  options.detections = cli.Get("detections", "yolo");
  options.in_groundtruth_frame = cli.Has("groundtruth-frame");
  try {
    if (options.detections == "yolo") {
      // The detector as `amaius detect` runs it, with the same settings.
      const std::filesystem::path csv = std::filesystem::path(cli.Get("out")) / "detections.csv";
      std::filesystem::create_directories(cli.Get("out"));
      std::vector<std::string> args = {"--video",  (dir / "video.h264").string(),
                                       "--out",    csv.string(),
                                       "--camera", RecordingCameraProfile(dir, setup.settings)};
      if (cli.Has("quiet")) args.push_back("--quiet");
      if (cli.Has("config")) args.insert(args.end(), {"--config", cli.Get("config")});
      for (const std::string& assignment : cli.GetAll("set"))
        args.insert(args.end(), {"--set", assignment});
      if (const int status = DetectCommand(args); status != kExitOk) return status;
      options.detections = csv.string();
    }
    if (cli.Has("routes")) options.routes = ReadRoutes(cli.Get("routes"));
    const CameraProfile camera = RecordingCamera(dir, setup.settings, setup.config_dir);
    ProgressLine line("map", 0, !cli.Has("quiet") && ProgressLine::StderrIsTerminal());
    options.progress = [&](int64_t frames) { line.Update(frames); };
    const MapRun run = RunMapping(dir, setup.settings, camera, options);
    line.Finish();
    for (const std::string& warning : run.warnings) log->warn("{}", warning);
    WriteSurvey(run.map, run.meta, setup.settings.mapping, cli.Get("out"));
    const std::string text = MapSummaryText(run.map);
    std::fputs(text.c_str(), stdout);
    return kExitOk;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

}  // namespace

int MapCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius map", MapSpec(), Run, args);
}

}  // namespace amaius
