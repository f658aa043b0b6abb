#include "daemon/cli_common.h"

#include <fmt/format.h>

#include <cstdio>
#include <opencv2/core/utility.hpp>

#include "core/config_reader.h"
#include "core/logging.h"
#include "detect/model_files.h"

namespace amaius {

void AddCommonOptions(CommandLine& cli) {
  cli.Option("config", "FILE", "settings file (default: config/amaius.yaml)")
      .Option("set", "KEY=VALUE", "override a setting, e.g. detector.workers=2", true)
      .Option("log-level", "LEVEL", "trace, debug, info, warn, error, critical or off")
      .Option("log-file", "FILE", "also write the log to FILE");
}

CommonSetup LoadCommon(const CommandLine& cli, std::vector<std::string> overrides) {
  if (cli.Has("log-level")) overrides.push_back("log.level=" + cli.Get("log-level"));
  if (cli.Has("log-file")) overrides.push_back("log.file=\"" + cli.Get("log-file") + "\"");
  for (const auto& assignment : cli.GetAll("set")) overrides.push_back(assignment);

  std::filesystem::path file = cli.Get("config");
  if (file.empty() && std::filesystem::exists(DefaultConfigDir() / "amaius.yaml")) {
    file = DefaultConfigDir() / "amaius.yaml";
  }
  CommonSetup setup;
  setup.settings = LoadSettings(file, overrides);
  setup.config_dir = file.empty() ? DefaultConfigDir() : file.parent_path();
  setup.config_file = file;
  setup.overrides = overrides;
  ConfigureLogging(setup.settings.log);
  // Each stage (tracking, mapping, a detector worker) has its own thread; OpenCV's own worker
  // threads beside them would only take turns with them on the cores.
  cv::setNumThreads(setup.settings.detector.threads_per_worker);
  return setup;
}

int RunSubcommand(const std::string& group, const std::vector<Subcommand>& subcommands,
                  const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help") {
    std::string help = "usage: " + group + " COMMAND [options]\n\ncommands:\n";
    for (const Subcommand& sub : subcommands) help += fmt::format("  {:<10} {}\n", sub.name, sub.summary);
    help += "\n" + group + " COMMAND --help describes each command.\n";
    std::fputs(help.c_str(), args.empty() ? stderr : stdout);
    return args.empty() ? kExitBadInput : kExitOk;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const Subcommand& sub : subcommands) {
    if (args[0] == sub.name) return RunGuarded(group + " " + sub.name, sub.spec(), sub.body, rest);
  }
  std::fprintf(stderr, "%s: unknown command '%s' (see %s --help)\n", group.c_str(), args[0].c_str(), group.c_str());
  return kExitBadInput;
}

int RunGuarded(const std::string& command, const CommandLine& cli_spec,
               int (*body)(const CommandLine&), const std::vector<std::string>& args) {
  CommandLine cli = cli_spec;
  try {
    cli.Parse(args);
    if (cli.Has("help")) {
      std::fputs(cli.Help().c_str(), stdout);
      return kExitOk;
    }
    return body(cli);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n(see %s --help)\n", command.c_str(), e.what(), command.c_str());
    return kExitBadInput;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: configuration error:\n%s\n", command.c_str(), e.what());
    return kExitBadInput;
  } catch (const ModelNotFound& e) {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return kExitBadInput;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: failed: %s\n", command.c_str(), e.what());
    return kExitFailure;
  }
}

}  // namespace amaius
