// amaiusd: the survey service. On start it recovers any survey a crash left unfinished (from
// its journal); then it surveys from the configured drone (survey.drone) into a new folder of
// survey.out_dir (or systemd's $STATE_DIRECTORY) until SIGTERM, tells the service manager how
// it goes (sd_notify), reloads its logging and mapping settings on SIGHUP, and writes every export when
// stopped.
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>

#include "core/logging.h"
#include "daemon/cli_common.h"
#include "daemon/map_runner.h"
#include "daemon/survey_recovery.h"
#include "daemon/survey_run.h"

namespace amaius {
namespace {

CommandLine DaemonSpec() {
  CommandLine cli(
      "amaiusd [--config FILE] [--set SECTION.KEY=VALUE]...",
      "The amaius survey service: surveys from survey.drone, serves the live map\n"
      "(server.*), and writes each survey's exports into a new folder of survey.out_dir.");
  AddCommonOptions(cli);
  return cli;
}

std::filesystem::path SurveysFolder(const Settings& settings) {
  if (!settings.survey.out_dir.empty()) return settings.survey.out_dir;
  if (const char* state = std::getenv("STATE_DIRECTORY")) return state;
  return "surveys";
}

// Surveys that a crash left without their exports get them from their journals; a journal that
// cannot be recovered is logged and left as it is.
void FinalizeUnfinished(const std::filesystem::path& surveys) {
  auto log = ModuleLogger("amaiusd");
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(surveys, error)) {
    if (!entry.is_directory() || !NeedsFinalizing(entry.path())) continue;
    log->warn("{}: the survey did not finish; recovering it from its journal", entry.path().string());
    try {
      const FinalizeReport report = FinalizeSurvey(entry.path());
      log->info("{}: recovered\n{}", entry.path().string(), FinalizeSummary(report));
    } catch (const std::exception& e) {
      log->error("{}: cannot be recovered: {}", entry.path().string(), e.what());
    }
  }
}

int Daemon(const CommandLine& cli) {
  const CommonSetup setup = LoadCommon(cli);
  FinalizeUnfinished(SurveysFolder(setup.settings));
  SurveyRun run;
  run.drone = setup.settings.survey.drone;
  run.service = true;
  std::string stamp = NowUtc();
  for (char& c : stamp) {
    if (c == ':') c = '-';
  }
  run.out = SurveysFolder(setup.settings) / stamp;
  run.reload = [&cli] { return LoadCommon(cli); };
  return RunSurvey(setup, run);
}

}  // namespace
}  // namespace amaius

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return amaius::RunGuarded("amaiusd", amaius::DaemonSpec(), amaius::Daemon, args);
}
