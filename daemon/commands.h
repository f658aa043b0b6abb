// The amaius subcommands. Each takes its arguments (after the subcommand's name) and returns
// the exit status.
#pragma once

#include <string>
#include <vector>

namespace amaius {

int DetectCommand(const std::vector<std::string>& args);
int SimCommand(const std::vector<std::string>& args);
int EvalCommand(const std::vector<std::string>& args);
int RecordCommand(const std::vector<std::string>& args);
int ReplayCommand(const std::vector<std::string>& args);
int SlamCommand(const std::vector<std::string>& args);
int MapCommand(const std::vector<std::string>& args);
int SurveyCommand(const std::vector<std::string>& args);
int ClientCommand(const std::vector<std::string>& args);
int FinalizeCommand(const std::vector<std::string>& args);

}  // namespace amaius
