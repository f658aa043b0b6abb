// amaius finalize DIR: a survey that a crash cut short, rebuilt from its journal: every export,
// the trajectories and telemetry.csv are written into DIR, up to the journal's last flush.
#include <cstdio>

#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "daemon/survey_recovery.h"

namespace amaius {
namespace {

CommandLine FinalizeSpec() {
  CommandLine cli("amaius finalize DIR",
                  "Recovers a survey from DIR/journal.amj after a crash (amaiusd does this itself\n"
                  "when it starts) and writes its exports, trajectories and telemetry.csv into\n"
                  "DIR. A torn last record is skipped. The settings are the survey's own, as its\n"
                  "journal recorded them.");
  cli.Positionals("DIR", "the survey's folder", 1, 1);
  AddCommonOptions(cli);
  return cli;
}

int Finalize(const CommandLine& cli) {
  LoadCommon(cli);  // logging
  const std::filesystem::path dir = cli.positionals().at(0);
  if (!std::filesystem::is_regular_file(dir / kJournalFile))
    throw InputError((dir / kJournalFile).string() + ": no journal there");
  FinalizeReport report;
  try {
    report = FinalizeSurvey(dir);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  std::fputs(FinalizeSummary(report).c_str(), stdout);
  std::printf("-> %s\n", dir.string().c_str());
  return kExitOk;
}

}  // namespace

int FinalizeCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius finalize", FinalizeSpec(), Finalize, args);
}

}  // namespace amaius
