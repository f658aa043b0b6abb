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
  out.create(frame.height, frame.width, cv_type);
  uint8_t* planes[1] = {out.data};
  const int strides[1] = {static_cast<int>(out.step[0])};
  sws_scale(context, frame.data, frame.linesize, 0, frame.height, planes, strides);
}

void PixelConverter::FromBgr(const cv::Mat& bgr, AVFrame& frame) {
  SwsContext* context = Context(bgr.cols, bgr.rows, AV_PIX_FMT_BGR24, frame.width, frame.height,
                                static_cast<AVPixelFormat>(frame.format));
  const uint8_t* planes[1] = {bgr.data};
  const int strides[1] = {static_cast<int>(bgr.step[0])};
  sws_scale(context, planes, strides, 0, bgr.rows, frame.data, frame.linesize);
}

}  // namespace amaius
