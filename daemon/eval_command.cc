// amaius eval: accuracy against ground truth: trajectories (ATE, RPE), object maps, passages.
#include <cstdio>

#include "core/tum_trajectory.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "daemon/survey_eval.h"
#include "sim/map_file.h"
#include "sim/map_metrics.h"
#include "sim/trajectory_metrics.h"

namespace amaius {
namespace {

CommandLine TrajSpec() {
  CommandLine cli("amaius eval traj --gt GT.txt --est EST.txt [options]",
                  "Absolute trajectory error (ATE) and relative pose error (RPE) of an estimated\n"
                  "trajectory against ground truth, both in TUM format (t tx ty tz qx qy qz qw).\n"
                  "Poses associate by nearest time stamp; the estimate is aligned by Umeyama.");
  cli.Option("gt", "FILE", "ground-truth trajectory")
      .Option("est", "FILE", "estimated trajectory")
      .Option("align", "MODE", "sim3 (default: scale, rotation, translation), se3 or none")
      .Option("max-diff", "S", "largest time difference of an associated pair (default 0.01)")
      .Option("offset", "S", "added to the estimate's stamps before association (default 0)")
      .Option("delta", "D", "RPE step (default 1)")
      .Option("delta-unit", "UNIT", "s (default) or frames: the unit of --delta")
      .Flag("json", "print JSON instead of text");
  AddCommonOptions(cli);
  return cli;
}

double Number(const CommandLine& cli, const std::string& name, double fallback) {
  if (!cli.Has(name)) return fallback;
  try {
    size_t used = 0;
    const double value = std::stod(cli.Get(name), &used);
    if (used == cli.Get(name).size()) return value;
  } catch (const std::logic_error&) {
  }
  throw UsageError("--" + name + ": expected a number, got '" + cli.Get(name) + "'");
}

int Traj(const CommandLine& cli) {
  if (!cli.Has("gt") || !cli.Has("est")) throw UsageError("--gt and --est are required");
  LoadCommon(cli);
  const std::string align = cli.Get("align", "sim3");
  if (align != "sim3" && align != "se3" && align != "none") {
    throw UsageError("--align: expected sim3, se3 or none, got '" + align + "'");
  }
  const std::string unit = cli.Get("delta-unit", "s");
  if (unit != "s" && unit != "frames") throw UsageError("--delta-unit: expected s or frames");
  const double max_diff_s = Number(cli, "max-diff", 0.01);
  if (!(max_diff_s >= 0)) throw UsageError("--max-diff must not be negative");
  const double delta = Number(cli, "delta", 1.0);
  if (!(delta > 0)) throw UsageError("--delta must be positive");

  Trajectory truth, estimate;
  try {
    truth = ReadTumTrajectory(cli.Get("gt"));
    estimate = ReadTumTrajectory(cli.Get("est"));
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const Alignment alignment =
      align == "sim3" ? Alignment::kSim3 : align == "se3" ? Alignment::kSe3 : Alignment::kNone;
  TrajectoryEvaluation result;
  try {
    result = EvaluateTrajectory(truth, estimate, alignment, max_diff_s, Number(cli, "offset", 0),
                                {.delta = delta, .delta_in_frames = unit == "frames"});
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::fputs(cli.Has("json") ? (FormatJson(result) + "\n").c_str() : FormatText(result).c_str(), stdout);
  return kExitOk;
}

CommandLine MapSpec(const std::string& what, const std::string& summary) {
  CommandLine cli("amaius eval " + what + " --gt objects.json --est report.json [--json]", summary);
  cli.Option("gt", "FILE", "ground truth: a simulator folder's objects.json")
      .Option("est", "FILE", "the estimated map: report.json of amaius map (or any file with its fields)")
      .Flag("json", "print JSON instead of text");
  AddCommonOptions(cli);
  return cli;
}

CommandLine ObjectsSpec() {
  return MapSpec("objects",
                 "Per-class Hungarian matching of estimated to true objects on centroid distance:\n"
                 "precision, recall and F1 at 0.25, 0.5 and 1 m, IoU, centroid and size errors,\n"
                 "duplicates and phantoms. True objects of a class the detector does not report\n"
                 "(detector.obstacle_classes) get their own rows, marked *, outside the totals.");
}

CommandLine PassagesSpec() {
  return MapSpec("passages",
                 "Clear-width error of each true passage and the pass / pinch / fail confusion\n"
                 "(pass >= 915 mm, pinch >= 815 mm, fail below).");
}

struct MapsToCompare {
  MapFile truth, estimate;
  Settings settings;
};

MapsToCompare ReadMaps(const CommandLine& cli) {
  if (!cli.Has("gt") || !cli.Has("est")) throw UsageError("--gt and --est are required");
  Settings settings = LoadCommon(cli).settings;
  try {
    return {ReadMapFile(cli.Get("gt")), ReadMapFile(cli.Get("est")), std::move(settings)};
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

template <typename Metrics>
int Print(const CommandLine& cli, const Metrics& metrics) {
  std::fputs(cli.Has("json") ? (FormatJson(metrics) + "\n").c_str() : FormatText(metrics).c_str(), stdout);
  return kExitOk;
}

int Objects(const CommandLine& cli) {
  const MapsToCompare maps = ReadMaps(cli);
  return Print(cli, EvaluateObjects(maps.truth, maps.estimate, maps.settings.detector.obstacle_classes));
}

int Passages(const CommandLine& cli) {
  const MapsToCompare maps = ReadMaps(cli);
  return Print(cli, EvaluatePassages(maps.truth, maps.estimate));
}

CommandLine SurveySpec() {
  CommandLine cli(
      "amaius eval survey --flight DIR --survey DIR [--map OUT] [--mapping FILE] [--json]",
      "A live survey of a simulator flight (the emulator streaming it) against the\n"
      "flight's ground truth: the trajectory's ATE after Sim(3) and SE(3) alignment,\n"
      "scale and gravity errors; then the survey's map in the ground truth's frame\n"
      "against objects.json (objects, and the flight's passages). Reads the survey's\n"
      "journal.");
  cli.Option("flight", "DIR", "the simulator folder the emulator streamed")
      .Option("survey", "DIR", "the survey's folder (amaius survey --out)")
      .Option("map", "OUT",
              "write the map it scores, in the ground truth's frame, with its exports")
      .Option("mapping", "FILE",
              "build the map with this settings file's mapping section, not the recorded one")
      .Flag("json", "print JSON instead of text");
  AddCommonOptions(cli);
  return cli;
}

int Survey(const CommandLine& cli) {
  if (!cli.Has("flight") || !cli.Has("survey")) throw UsageError("--flight and --survey are required");
  LoadCommon(cli);
  const std::optional<MappingSettings> mapping =
      cli.Has("mapping") ? std::optional(LoadSettings(cli.Get("mapping")).mapping) : std::nullopt;
  SurveyEvaluation evaluation;
  try {
    evaluation = EvaluateSurvey(cli.Get("flight"), cli.Get("survey"),
                                cli.Has("map") ? cli.Get("map") : std::string(), mapping);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  return Print(cli, evaluation);
}

}  // namespace

int EvalCommand(const std::vector<std::string>& args) {
  return RunSubcommand("amaius eval",
                       {{"traj", "trajectory error (ATE, RPE) against ground truth", TrajSpec, Traj},
                        {"objects", "object map precision, recall, IoU, duplicates", ObjectsSpec, Objects},
                        {"passages", "clear-width errors and verdict confusion", PassagesSpec, Passages},
                        {"survey", "a live survey of a simulator flight against its ground truth", SurveySpec,
                         Survey}},
                       args);
}

}  // namespace amaius
