#include "drivers/video/ffmpeg_util.h"

#include <cstdarg>
#include <mutex>
#include <stdexcept>
#include <string_view>

#include "core/logging.h"

namespace amaius {

std::string AvErrorText(int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(error, text, sizeof(text));
  return text;
}

void RouteFfmpegLogs() {
  static std::once_flag once;
  std::call_once(once, [] {
    av_log_set_callback([](void* object, int level, const char* format, va_list arguments) {
      if (level > AV_LOG_WARNING) return;
      static auto log = ModuleLogger("video");
      if (!log->should_log(spdlog::level::debug)) return;
      char line[512];
      int print_prefix = 1;
      av_log_format_line(object, level, format, arguments, line, sizeof(line), &print_prefix);
      std::string_view text(line);
      while (!text.empty() && text.back() == '\n') text.remove_suffix(1);
      log->debug("libav: {}", text);
    });
  });
}

SwsContext* PixelConverter::Context(int width, int height, AVPixelFormat source, int out_width,
                                    int out_height, AVPixelFormat target) {
  SwsContext* context =
      sws_getCachedContext(context_.release(), width, height, source, out_width, out_height,
                           target, SWS_FAST_BILINEAR, nullptr, nullptr, nullptr);
  if (context == nullptr) throw std::runtime_error("libswscale: unsupported conversion");
  context_.reset(context);
  return context;
}

void PixelConverter::ToMat(const AVFrame& frame, AVPixelFormat target, int cv_type, cv::Mat& out) {
  SwsContext* context = Context(frame.width, frame.height, static_cast<AVPixelFormat>(frame.format),
                                frame.width, frame.height, target);
  // libswscale's SIMD paths write whole blocks past the end of rows whose width is not a
  // multiple of 16 (856 px, the Bebop's); a spare row keeps the last one inside the buffer.
  cv::Mat storage(frame.height + 1, frame.width, cv_type);
  out = storage.rowRange(0, frame.height);
  uint8_t* planes[1] = {out.data};
  const int strides[1] = {static_cast<int>(out.step[0])};
  sws_scale(context, frame.data, frame.linesize, 0, frame.height, planes, strides);
}

void PixelConverter::ToGray(const AVFrame& frame, cv::Mat& out) {
  const auto format = static_cast<AVPixelFormat>(frame.format);
  const bool planar_8bit = format == AV_PIX_FMT_YUV420P || format == AV_PIX_FMT_YUVJ420P ||
                           format == AV_PIX_FMT_YUV422P || format == AV_PIX_FMT_YUVJ422P ||
                           format == AV_PIX_FMT_YUV444P || format == AV_PIX_FMT_YUVJ444P;
  if (!planar_8bit) {
    ToMat(frame, AV_PIX_FMT_GRAY8, CV_8UC1, out);
    return;
  }
  const cv::Mat luma(frame.height, frame.width, CV_8UC1, frame.data[0],
                     static_cast<size_t>(frame.linesize[0]));
  const bool full_range = frame.color_range == AVCOL_RANGE_JPEG || format == AV_PIX_FMT_YUVJ420P ||
                          format == AV_PIX_FMT_YUVJ422P || format == AV_PIX_FMT_YUVJ444P;
  if (full_range) {
    luma.copyTo(out);
    return;
  }
  // Limited ("TV") range puts black at 16 and white at 235.
  static const cv::Mat expand = [] {
    cv::Mat table(1, 256, CV_8UC1);
    for (int y = 0; y < 256; ++y) {
      table.at<uint8_t>(y) = cv::saturate_cast<uint8_t>((y - 16) * 255.0 / 219.0);
    }
    return table;
  }();
  cv::LUT(luma, expand, out);
}

void PixelConverter::FromBgr(const cv::Mat& bgr, AVFrame& frame) {
  SwsContext* context = Context(bgr.cols, bgr.rows, AV_PIX_FMT_BGR24, frame.width, frame.height,
                                static_cast<AVPixelFormat>(frame.format));
  const uint8_t* planes[1] = {bgr.data};
  const int strides[1] = {static_cast<int>(bgr.step[0])};
  sws_scale(context, planes, strides, 0, bgr.rows, frame.data, frame.linesize);
}

}  // namespace amaius
