// Reads H.264 video from a file (.h264 Annex-B, .mp4, .mkv, anything libavformat opens) and
// decodes it with VideoDecoder, exactly as live bytes are decoded. Frames are stamped with the
// file's presentation time.
#pragma once

#include <deque>
#include <functional>
#include <filesystem>
#include <optional>

#include "drivers/video/video_decoder.h"

struct AVBSFContext;

namespace amaius {

class VideoFileReader {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened or holds no H.264 video.
  VideoFileReader(const std::filesystem::path& path, VideoDecoderOptions options = {});
  ~VideoFileReader();
  VideoFileReader(const VideoFileReader&) = delete;
  VideoFileReader& operator=(const VideoFileReader&) = delete;

  // The next decoded frame, or nullopt at the end of the file.
  std::optional<Frame> Next();
  // Or, instead of frames, the file's access units as Annex-B bytes, undecoded.
  std::optional<std::vector<uint8_t>> NextAccessUnit();

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  double fps() const { return fps_; }
  // From the container; 0 when it does not say (raw .h264).
  int64_t frame_count_hint() const { return frame_count_hint_; }
  const VideoDecoderStats& decoder_stats() const { return decoder_.stats(); }

 private:
  // Reads one packet of the video stream (as Annex-B) into sink; false at the end of the file.
  bool ReadPacket(const std::function<void(const AVPacket&)>& sink);
  void FeedPacket(const AVPacket& packet);

  std::filesystem::path path_;
  AVFormatContext* format_ = nullptr;
  AVBSFContext* to_annex_b_ = nullptr;  // for MP4/MKV's length-prefixed H.264
  int stream_index_ = -1;
  AVRational time_base_{1, 1};
  VideoDecoder decoder_;
  AvPacketPtr packet_;
  std::deque<Frame> ready_;
  std::deque<std::vector<uint8_t>> units_;  // read by NextAccessUnit, not yet handed out
  int64_t packets_read_ = 0;
  bool at_end_ = false;
  int width_px_ = 0;
  int height_px_ = 0;
  double fps_ = 30;
  int64_t frame_count_hint_ = 0;
};

}  // namespace amaius
