// N detectors, one network and one thread each, taking frames and returning their detections
// in the order the frames were submitted.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/bounded_queue.h"
#include "detect/yolo_detector.h"

namespace amaius {

struct DetectedFrame {
  Frame frame;
  std::vector<Detection> detections;
};

class DetectorPool {
 public:
  // Loads one network per worker (throws like YoloDetector). At most max_in_flight frames are
  // queued or being detected; Submit blocks beyond that.
  DetectorPool(const ModelFiles& model, const YoloOptions& options, int workers,
               size_t max_in_flight = 8);
  ~DetectorPool();  // Close() and join
  DetectorPool(const DetectorPool&) = delete;
  DetectorPool& operator=(const DetectorPool&) = delete;

  // A frame with run_detector false passes through in order with no detections.
  void Submit(Frame frame, bool run_detector = true);
  // No more frames; Next() returns what is pending, then nullopt.
  void Close();
  // The next frame in submission order with its detections; blocks until it is ready.
  std::optional<DetectedFrame> Next();

  int workers() const { return static_cast<int>(threads_.size()); }
  uint64_t errors() const;

 private:
  struct Job {
    uint64_t sequence;
    Frame frame;
    bool run_detector;
  };
  void Work(YoloDetector& detector);

  std::vector<std::unique_ptr<YoloDetector>> detectors_;
  BoundedQueue<Job> jobs_;
  std::vector<std::thread> threads_;
  const size_t max_in_flight_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<uint64_t, DetectedFrame> done_;
  uint64_t submitted_ = 0;
  uint64_t delivered_ = 0;
  uint64_t errors_ = 0;
  bool closed_ = false;
};

}  // namespace amaius
