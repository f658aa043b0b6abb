// One live survey from a drone, as `amaius survey` runs it in the foreground and `amaiusd` as a
// service: the link, the pipeline, the map-update server and UDP telemetry, until SIGINT,
// SIGTERM or the duration; then the final map and every export in out.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "daemon/cli_common.h"

namespace amaius {

struct SurveyRun {
  std::string drone = "tello";
  std::filesystem::path out;
  int duration_s = 0;  // 0: until a signal
  bool detector = true;
  bool service = false;          // tell the service manager (READY, STATUS, WATCHDOG, STOPPING)
  // On SIGHUP: the settings read again (throws ConfigError for a bad file: the running ones stay).
  // Logging and the mapping settings (profiles, thresholds) apply at once, the rest at the next start.
  std::function<CommonSetup()> reload;
};

// Throws InputError for what cannot be read or written (model, camera, output folder, port).
int RunSurvey(const CommonSetup& setup, const SurveyRun& run);

}  // namespace amaius
