// H.264 Annex-B bytes in any split -> decoded frames (libavcodec parser + decoder, libswscale).
// Never throws on corrupt input: it counts errors, logs them rate-limited, and resumes at the
// next decodable frame.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/frame.h"
#include "core/logging.h"
#include "core/settings.h"
#include "core/time.h"
#include "drivers/video/ffmpeg_util.h"

namespace amaius {

struct VideoDecoderOptions {
  int threads = 1;
  bool drop_corrupt_frames = true;
  bool want_gray = true;
  bool want_bgr = true;
  Timestamp error_log_interval = std::chrono::seconds(5);

  static VideoDecoderOptions From(const VideoSettings& settings);
};

struct VideoDecoderStats {
  uint64_t bytes_in = 0;
  uint64_t packets = 0;          // access units the parser produced
  uint64_t frames_decoded = 0;   // frames emitted
  uint64_t frames_dropped = 0;   // frames decoded with concealed errors and not emitted
  uint64_t decode_errors = 0;    // packets the decoder rejected
};

class VideoDecoder {
 public:
  using FrameSink = std::function<void(Frame&&)>;

  // Throws std::runtime_error when libavcodec lacks an H.264 decoder.
  explicit VideoDecoder(VideoDecoderOptions options = {});
  ~VideoDecoder();
  VideoDecoder(const VideoDecoder&) = delete;
  VideoDecoder& operator=(const VideoDecoder&) = delete;

  // Feeds bytes that arrived at `arrival`; calls sink for every frame completed. A frame is
  // stamped with the arrival time of its first byte.
  void Feed(std::span<const uint8_t> bytes, Timestamp arrival, const FrameSink& sink);

  // The bytes fed so far end an access unit (a Tello's short datagram, an RTP marker bit): the
  // parser need not wait for the next unit's start code, saving a frame of latency.
  void EndOfAccessUnit(const FrameSink& sink);

  // End of stream: emits what the parser and decoder still hold.
  void Flush(const FrameSink& sink);

  const VideoDecoderStats& stats() const { return stats_; }

 private:
  void DecodePacket(const uint8_t* data, int size, Timestamp t, const FrameSink& sink);
  void ReceiveFrames(const FrameSink& sink);
  Timestamp ArrivalOfOffset(uint64_t offset);
  void LogError(const char* what, int error);

  VideoDecoderOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  RateLimiter error_limiter_;
  AvCodecContextPtr context_;
  AVCodecParserContext* parser_ = nullptr;
  AvPacketPtr packet_;
  AvFramePtr frame_;
  PixelConverter gray_converter_;
  PixelConverter bgr_converter_;
  std::vector<uint8_t> padded_;  // the bytes being fed, with the padding libavcodec needs
  // (stream offset of a chunk's first byte, its arrival time), oldest first.
  std::deque<std::pair<uint64_t, Timestamp>> chunk_arrivals_;
  uint64_t bytes_fed_ = 0;
  uint64_t bytes_parsed_out_ = 0;  // the parser's packets tile the stream from offset 0
  int64_t next_index_ = 0;
  VideoDecoderStats stats_;
};

}  // namespace amaius
