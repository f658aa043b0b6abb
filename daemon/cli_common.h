// What every amaius subcommand shares: --config, --log-level, --log-file, --set, exit statuses.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/settings.h"
#include "daemon/command_line.h"

namespace amaius {

// Exit statuses of every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;  // bad usage, configuration or input file

// Input that cannot be used (a missing or unreadable file, a model that is not there).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void AddCommonOptions(CommandLine& cli);

struct CommonSetup {
  Settings settings;
  std::filesystem::path config_dir;   // where camera profiles are looked up
  std::filesystem::path config_file;  // empty: the defaults
  std::vector<std::string> overrides;  // applied after it, in order
};

// Loads --config (default: the shipped config/amaius.yaml), applies the command's overrides then
// --set, and configures logging. Throws ConfigError.
CommonSetup LoadCommon(const CommandLine& cli, std::vector<std::string> overrides = {});

// One subcommand of a command group ("amaius eval traj"): its help line, options and body.
struct Subcommand {
  const char* name;
  const char* summary;  // one line for the group's help
  CommandLine (*spec)();
  int (*body)(const CommandLine&);
};

// "amaius GROUP NAME ...": prints the group's help or runs the named subcommand guarded.
int RunSubcommand(const std::string& group, const std::vector<Subcommand>& subcommands,
                  const std::vector<std::string>& args);

// Runs a subcommand body, turning exceptions into a message on stderr and an exit status.
int RunGuarded(const std::string& command, const CommandLine& cli, int (*body)(const CommandLine&),
               const std::vector<std::string>& args);

}  // namespace amaius
