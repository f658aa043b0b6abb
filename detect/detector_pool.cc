#include "detect/detector_pool.h"

#include "core/logging.h"

namespace amaius {

DetectorPool::DetectorPool(const ModelFiles& model, const YoloOptions& options, int workers,
                           size_t max_in_flight)
    : jobs_(max_in_flight), max_in_flight_(std::max<size_t>(max_in_flight, 1)) {
  for (int i = 0; i < std::max(workers, 1); ++i) {
    detectors_.push_back(std::make_unique<YoloDetector>(model, options));
  }
  for (auto& detector : detectors_) threads_.emplace_back([this, &detector] { Work(*detector); });
}

DetectorPool::~DetectorPool() {
  Close();
  for (auto& thread : threads_) thread.join();
}

void DetectorPool::Submit(Frame frame, bool run_detector) {
  uint64_t sequence = 0;
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return closed_ || submitted_ - delivered_ < max_in_flight_; });
    if (closed_) return;
    sequence = submitted_++;
  }
  jobs_.Push(Job{sequence, std::move(frame), run_detector});
}

void DetectorPool::Close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
  jobs_.Close();
}

void DetectorPool::Work(YoloDetector& detector) {
  auto log = ModuleLogger("detect");
  while (auto job = jobs_.Pop()) {
    DetectedFrame result{std::move(job->frame), {}};
    bool failed = false;
    try {
      if (job->run_detector) result.detections = detector.Detect(result.frame);
    } catch (const cv::Exception& e) {
      failed = true;
      log->error("detection failed on frame {}: {}", result.frame.index, e.what());
    }
    {
      std::lock_guard lock(mutex_);
      errors_ += failed ? 1 : 0;
      done_.emplace(job->sequence, std::move(result));
    }
    changed_.notify_all();
  }
}

std::optional<DetectedFrame> DetectorPool::Next() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return done_.count(delivered_) != 0 || (closed_ && delivered_ == submitted_); });
  const auto it = done_.find(delivered_);
  if (it == done_.end()) return std::nullopt;
  DetectedFrame result = std::move(it->second);
  done_.erase(it);
  ++delivered_;
  lock.unlock();
  changed_.notify_all();
  return result;
}

uint64_t DetectorPool::errors() const {
  std::lock_guard lock(mutex_);
  return errors_;
}

}  // namespace amaius
