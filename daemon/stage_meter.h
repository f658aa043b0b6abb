// What one pipeline stage reports: items done and dropped, its queue's depth, and its time per
// item (mean and worst over the last report period). Thread-safe.
#pragma once

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <string>

namespace amaius {

struct StageStats {
  std::string name;
  size_t queue_depth = 0;
  uint64_t done = 0, dropped = 0;
  double mean_ms = 0, max_ms = 0;  // since the previous Take
};

class StageMeter {
 public:
  explicit StageMeter(std::string name) : name_(std::move(name)) {}

  void Done(double ms) {
    std::lock_guard lock(mutex_);
    ++done_;
    ++period_items_;
    period_ms_ += ms;
    period_max_ms_ = std::max(period_max_ms_, ms);
  }
  void Dropped(uint64_t n = 1) {
    std::lock_guard lock(mutex_);
    dropped_ += n;
  }
  // The figures, and a new period for the time per item.
  StageStats Take(size_t queue_depth) {
    std::lock_guard lock(mutex_);
    StageStats stats{name_,
                     queue_depth,
                     done_,
                     dropped_,
                     period_items_ == 0 ? 0.0 : period_ms_ / static_cast<double>(period_items_),
                     period_max_ms_};
    period_items_ = 0;
    period_ms_ = period_max_ms_ = 0;
    return stats;
  }

 private:
  std::string name_;
  std::mutex mutex_;
  uint64_t done_ = 0, dropped_ = 0, period_items_ = 0;
  double period_ms_ = 0, period_max_ms_ = 0;
};

}  // namespace amaius
