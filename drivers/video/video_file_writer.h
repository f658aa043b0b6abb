// Writes BGR frames as H.264 into a container chosen by the file name (.mp4, .mkv, .h264).
#pragma once

#include <filesystem>
#include <memory>

#include "drivers/video/h264_encoder.h"

namespace amaius {

class VideoFileWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  VideoFileWriter(const std::filesystem::path& path, int width_px, int height_px, int fps,
                  int keyframe_interval = 30);
  ~VideoFileWriter();  // closes the file if Close was not called
  VideoFileWriter(const VideoFileWriter&) = delete;
  VideoFileWriter& operator=(const VideoFileWriter&) = delete;

  void Write(const cv::Mat& bgr);
  // Flushes the encoder and writes the trailer. Throws std::runtime_error on I/O errors.
  void Close();

 private:
  void WritePackets(const std::vector<EncodedPacket>& packets);

  std::filesystem::path path_;
  AVFormatContext* format_ = nullptr;
  AVStream* stream_ = nullptr;
  std::unique_ptr<H264Encoder> encoder_;
  AvPacketPtr packet_;
  bool closed_ = false;
};

}  // namespace amaius
