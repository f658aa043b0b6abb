// A shell command as a child process, for the tests and benchmarks that run amaius's own binaries
// side by side (emulator, survey, daemon) and signal them by pid.
#pragma once

#include <spawn.h>
#include <sys/wait.h>

#include <string>

extern char** environ;

namespace amaius {

// The command under /bin/sh, exec'd so that the pid is the command's; -1 when it cannot start.
inline pid_t Spawn(const std::string& command) {
  const std::string exec = "exec " + command;
  const char* argv[] = {"sh", "-c", exec.c_str(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    return -1;
  return pid;
}

// Its wait status once it has ended.
inline int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace amaius
