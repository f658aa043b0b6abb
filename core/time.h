// Time on the one monotonic clock that stamps every datagram and frame.
#pragma once

#include <chrono>
#include <cstdint>

namespace amaius {

// Nanoseconds on the steady clock (or on a recording's clock in replay).
using Timestamp = std::chrono::nanoseconds;

inline double ToSeconds(Timestamp t) { return std::chrono::duration<double>(t).count(); }

inline Timestamp FromSeconds(double seconds) {
  return std::chrono::duration_cast<Timestamp>(std::chrono::duration<double>(seconds));
}

// core::Clock: the monotonic clock of the process.
struct Clock {
  static Timestamp Now() {
    return std::chrono::duration_cast<Timestamp>(
        std::chrono::steady_clock::now().time_since_epoch());
  }
};

}  // namespace amaius
