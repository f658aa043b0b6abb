#include "daemon/progress_line.h"

#include <unistd.h>

#include <cstdio>

namespace amaius {

ProgressLine::ProgressLine(std::string what, int64_t total, bool enabled)
    : what_(std::move(what)), total_(total), enabled_(enabled), start_(Clock::Now()) {}

bool ProgressLine::StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

void ProgressLine::Update(int64_t done) {
  done_ = done;
  const Timestamp now = Clock::Now();
  if (!enabled_ || now - last_print_ < std::chrono::milliseconds(200)) return;
  last_print_ = now;
  Print(done);
}

void ProgressLine::Print(int64_t done) {
  const double elapsed_s = ToSeconds(Clock::Now() - start_);
  const double fps = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  std::fprintf(stderr, "\r%s %lld", what_.c_str(), static_cast<long long>(done));
  if (total_ > 0) std::fprintf(stderr, "/%lld", static_cast<long long>(total_));
  std::fprintf(stderr, "  %.1f fps", fps);
  if (total_ > 0 && fps > 0 && done <= total_) {
    std::fprintf(stderr, "  ETA %.0f s", static_cast<double>(total_ - done) / fps);
  }
  std::fprintf(stderr, "   ");
}

void ProgressLine::Finish() {
  if (!enabled_) return;
  Print(done_);
  std::fprintf(stderr, "\n");
}

}  // namespace amaius
