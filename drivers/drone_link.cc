#include "drivers/drone_link.h"

namespace amaius {

const char* CommandStatusName(CommandStatus status) {
  switch (status) {
    case CommandStatus::kOk: return "ok";
    case CommandStatus::kRefused: return "refused";
    case CommandStatus::kTimeout: return "timeout";
    case CommandStatus::kDisabled: return "disabled (flight control is off)";
    case CommandStatus::kNotConnected: return "not connected";
  }
  return "?";
}

}  // namespace amaius
