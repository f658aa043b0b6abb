// A checksum of a decoded gray image (FNV-1a over its pixels), to compare frames across runs.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace amaius {

inline uint64_t GrayChecksum(const cv::Mat& gray) {
  uint64_t hash = 1469598103934665603ull;
  for (int y = 0; y < gray.rows; ++y) {
    const uint8_t* row = gray.ptr<uint8_t>(y);
    for (int x = 0; x < gray.cols; ++x) hash = (hash ^ row[x]) * 1099511628211ull;
  }
  return hash;
}

}  // namespace amaius
