// The service manager's notification protocol (sd_notify): datagrams of "KEY=VALUE" lines to
// the unix socket named by $NOTIFY_SOCKET (a leading '@' is the abstract namespace). Nothing
// happens when the variable is unset, as outside systemd.
#pragma once

#include <chrono>
#include <optional>
#include <string>

namespace amaius {

// Sends state ("READY=1", "STATUS=...", "WATCHDOG=1", "STOPPING=1"); false when not under a
// service manager or the send failed.
bool SdNotify(const std::string& state);

// Half the watchdog interval systemd asks for ($WATCHDOG_USEC), when it asks for one.
std::optional<std::chrono::microseconds> WatchdogPeriod();

}  // namespace amaius
