// Test helper: a synthetic clip encoded with libx264, one Annex-B access unit per frame.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "drivers/video/h264_encoder.h"

namespace amaius::testing {

// A textured scene drifting right and down by a few pixels per frame.
inline cv::Mat ClipFrame(int index, int width_px, int height_px) {
  cv::Mat texture(height_px + 200, width_px + 200, CV_8UC3);
  cv::RNG rng(1234);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 3.0);
  for (int i = 0; i < 40; ++i) {
    cv::Point corner(rng.uniform(0, texture.cols), rng.uniform(0, texture.rows));
    cv::rectangle(texture, corner, corner + cv::Point(rng.uniform(10, 80), rng.uniform(10, 80)),
                  cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)), -1);
  }
  const int shift = (index * 3) % 200;
  return texture(cv::Rect(shift, shift / 2, width_px, height_px)).clone();
}

struct TestClip {
  std::vector<std::vector<uint8_t>> access_units;
  std::vector<bool> keyframes;
  std::vector<cv::Mat> frames;  // what was encoded
};

inline TestClip MakeTestClip(int frame_count, int width_px = 320, int height_px = 240,
                             int keyframe_interval = 10) {
  H264EncoderOptions options;
  options.width_px = width_px;
  options.height_px = height_px;
  options.keyframe_interval = keyframe_interval;
  H264Encoder encoder(options);
  TestClip clip;
  auto keep = [&](std::vector<EncodedPacket> packets) {
    for (auto& packet : packets) {
      clip.access_units.push_back(std::move(packet.bytes));
      clip.keyframes.push_back(packet.keyframe);
    }
  };
  for (int i = 0; i < frame_count; ++i) {
    clip.frames.push_back(ClipFrame(i, width_px, height_px));
    keep(encoder.Encode(clip.frames.back()));
  }
  keep(encoder.Flush());
  return clip;
}

}  // namespace amaius::testing
