// amaius: the command-line front of the survey tool; each subcommand lives in its own file.
#include <cstdio>
#include <string>
#include <vector>

#include "daemon/cli_common.h"
#include "daemon/commands.h"

namespace {

constexpr const char* kHelp =
    "usage: amaius COMMAND [options]\n"
    "\n"
    "Indoor accessibility surveys with a small drone.\n"
    "\n"
    "commands:\n"
    "  detect   YOLO obstacle detection over a video or images -> detections CSV\n"
    "  sim      the survey simulator (sim render) and videos from photographs (sim stills)\n"
    "  eval     accuracy against ground truth: eval traj, eval objects, eval passages\n"
    "  record   a live drone link into a recording folder (Tello or Bebop 2)\n"
    "  replay   a recording re-emitted with its timing\n"
    "  slam     monocular SLAM on a recording or an image list\n"
    "  map      obstacles and the accessibility map of a recording\n"
    "  survey   a live survey from a drone: the map as it flies, its exports at the end\n"
    "  client   a client of a running survey's map-update server\n"
    "  finalize a survey's exports recovered from its journal after a crash\n"
    "\n"
    "Every command takes --help, --config FILE, --set KEY=VALUE, --log-level LEVEL and\n"
    "--log-file FILE. Exit status: 0 success, 2 bad usage or input, 1 other failure.\n";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "help") {
    std::fputs(kHelp, args.empty() ? stderr : stdout);
    return args.empty() ? amaius::kExitBadInput : amaius::kExitOk;
  }
  if (args[0] == "--version") {
    std::puts("amaius " AMAIUS_VERSION);
    return amaius::kExitOk;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "detect") return amaius::DetectCommand(rest);
  if (args[0] == "sim") return amaius::SimCommand(rest);
  if (args[0] == "eval") return amaius::EvalCommand(rest);
  if (args[0] == "record") return amaius::RecordCommand(rest);
  if (args[0] == "replay") return amaius::ReplayCommand(rest);
  if (args[0] == "slam") return amaius::SlamCommand(rest);
  if (args[0] == "map") return amaius::MapCommand(rest);
  if (args[0] == "survey") return amaius::SurveyCommand(rest);
  if (args[0] == "client") return amaius::ClientCommand(rest);
  if (args[0] == "finalize") return amaius::FinalizeCommand(rest);
  std::fprintf(stderr, "amaius: unknown command '%s' (see amaius --help)\n", args[0].c_str());
  return amaius::kExitBadInput;
}
