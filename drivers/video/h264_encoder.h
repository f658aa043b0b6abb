// BGR frames -> H.264 access units in Annex-B form, through libavcodec's libx264 encoder.
// Used to write annotated videos, to make test clips, and by the simulator's drone emulators.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/video/ffmpeg_util.h"

namespace amaius {

struct H264EncoderOptions {
  int width_px = 960;
  int height_px = 720;
  int fps = 30;
  int keyframe_interval = 30;       // frames per GOP
  int crf = 23;                      // x264 constant rate factor (lower is better quality)
  int bitrate_kbps = 0;              // a constant bit rate instead of crf, as drones stream
  std::string preset = "veryfast";  // x264 preset
  // Parameter sets in codec extradata (containers such as MP4) instead of before each keyframe.
  bool global_header = false;
};

struct EncodedPacket {
  std::vector<uint8_t> bytes;  // Annex-B, start codes included
  int64_t pts = 0;             // in frames
  bool keyframe = false;
};

class H264Encoder {
 public:
  // Throws std::runtime_error when libx264 is missing or refuses the options.
  explicit H264Encoder(const H264EncoderOptions& options);
  H264Encoder(const H264Encoder&) = delete;
  H264Encoder& operator=(const H264Encoder&) = delete;

  // Encodes one frame of the configured size; returns the packets completed.
  std::vector<EncodedPacket> Encode(const cv::Mat& bgr);
  std::vector<EncodedPacket> Flush();

  const AVCodecContext& context() const { return *context_; }

 private:
  std::vector<EncodedPacket> Drain();

  AvCodecContextPtr context_;
  AvFramePtr frame_;
  AvPacketPtr packet_;
  PixelConverter converter_;
  int64_t next_pts_ = 0;
};

}  // namespace amaius
