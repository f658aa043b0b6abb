// A one-line progress report (frames, fps, ETA) rewritten in place on a terminal's stderr.
#pragma once

#include <cstdint>
#include <string>

#include "core/time.h"

namespace amaius {

class ProgressLine {
 public:
  // total may be 0 when unknown. Prints only when enabled (usually: stderr is a terminal).
  ProgressLine(std::string what, int64_t total, bool enabled);
  void Update(int64_t done);
  void Finish();

  static bool StderrIsTerminal();

 private:
  void Print(int64_t done);

  std::string what_;
  int64_t total_;
  bool enabled_;
  Timestamp start_;
  Timestamp last_print_{0};
  int64_t done_ = 0;
};

}  // namespace amaius
