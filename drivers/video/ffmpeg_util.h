// Small RAII and error helpers around the FFmpeg C API, shared by the video units.
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libswscale/swscale.h>
}

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace amaius {

std::string AvErrorText(int error);

// Sends libav* library messages to the "video" logger at debug level (once per process), so
// that corrupt input does not flood stderr; amaius logs its own rate-limited summaries.
void RouteFfmpegLogs();

struct AvCodecContextDeleter {
  void operator()(AVCodecContext* context) const { avcodec_free_context(&context); }
};
struct AvPacketDeleter {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};
struct AvFrameDeleter {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct SwsContextDeleter {
  void operator()(SwsContext* context) const { sws_freeContext(context); }
};
using AvCodecContextPtr = std::unique_ptr<AVCodecContext, AvCodecContextDeleter>;
using AvPacketPtr = std::unique_ptr<AVPacket, AvPacketDeleter>;
using AvFramePtr = std::unique_ptr<AVFrame, AvFrameDeleter>;
using SwsContextPtr = std::unique_ptr<SwsContext, SwsContextDeleter>;

// Converts frames between pixel formats with a context cached for the last geometry.
class PixelConverter {
 public:
  // Writes frame into out (allocated as rows x cols x channels of cv_type).
  void ToMat(const AVFrame& frame, AVPixelFormat target, int cv_type, cv::Mat& out);
  // Full-range gray from an 8-bit YUV frame: its luma plane, range-expanded when the frame is
  // limited range. Twice as fast as libswscale's general path; other formats go through it.
  void ToGray(const AVFrame& frame, cv::Mat& out);
  // Fills frame (already allocated) from a BGR image of the same size.
  void FromBgr(const cv::Mat& bgr, AVFrame& frame);

 private:
  SwsContext* Context(int width, int height, AVPixelFormat source, int out_width, int out_height,
                      AVPixelFormat target);
  SwsContextPtr context_;
};

}  // namespace amaius
