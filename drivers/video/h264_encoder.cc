#include "drivers/video/h264_encoder.h"

extern "C" {
#include <libavutil/opt.h>
}

#include <stdexcept>

namespace amaius {

H264Encoder::H264Encoder(const H264EncoderOptions& options)
    : frame_(av_frame_alloc()), packet_(av_packet_alloc()) {
  RouteFfmpegLogs();
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) throw std::runtime_error("libavcodec was built without libx264");
  context_.reset(avcodec_alloc_context3(codec));
  if (!context_ || !frame_ || !packet_) throw std::runtime_error("cannot allocate the encoder");
  context_->width = options.width_px;
  context_->height = options.height_px;
  context_->pix_fmt = AV_PIX_FMT_YUV420P;
  context_->time_base = AVRational{1, options.fps};
  context_->framerate = AVRational{options.fps, 1};
  context_->gop_size = options.keyframe_interval;
  context_->max_b_frames = 0;
  // x264's slice threads under a bit-rate limit give different bytes run to run; one thread
  // makes a render a function of its input.
  context_->thread_count = 1;
  if (options.global_header) context_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(context_->priv_data, "preset", options.preset.c_str(), 0);
  av_opt_set(context_->priv_data, "tune", "zerolatency", 0);
  if (options.bitrate_kbps > 0) {
    context_->bit_rate = options.bitrate_kbps * 1000LL;
    context_->rc_max_rate = context_->bit_rate;
    context_->rc_buffer_size = static_cast<int>(context_->bit_rate / options.fps * 2);
  } else {
    av_opt_set_double(context_->priv_data, "crf", options.crf, 0);
  }
  // Keyframes exactly every keyframe_interval frames, as a drone's encoder does.
  av_opt_set(context_->priv_data, "x264-params", "scenecut=0", 0);
  const int error = avcodec_open2(context_.get(), codec, nullptr);
  if (error < 0) throw std::runtime_error("cannot open libx264: " + AvErrorText(error));

  frame_->format = context_->pix_fmt;
  frame_->width = context_->width;
  frame_->height = context_->height;
  if (av_frame_get_buffer(frame_.get(), 0) < 0) throw std::runtime_error("out of memory");
}

std::vector<EncodedPacket> H264Encoder::Encode(const cv::Mat& bgr) {
  if (bgr.cols != context_->width || bgr.rows != context_->height || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("H264Encoder: frame size or type differs from the encoder's");
  }
  if (av_frame_make_writable(frame_.get()) < 0) throw std::runtime_error("out of memory");
  converter_.FromBgr(bgr, *frame_);
  frame_->pts = next_pts_++;
  const int error = avcodec_send_frame(context_.get(), frame_.get());
  if (error < 0) throw std::runtime_error("libx264: " + AvErrorText(error));
  return Drain();
}

std::vector<EncodedPacket> H264Encoder::Flush() {
  avcodec_send_frame(context_.get(), nullptr);
  return Drain();
}

std::vector<EncodedPacket> H264Encoder::Drain() {
  std::vector<EncodedPacket> packets;
  while (avcodec_receive_packet(context_.get(), packet_.get()) == 0) {
    EncodedPacket& out = packets.emplace_back();
    out.bytes.assign(packet_->data, packet_->data + packet_->size);
    out.pts = packet_->pts;
    out.keyframe = (packet_->flags & AV_PKT_FLAG_KEY) != 0;
    av_packet_unref(packet_.get());
  }
  return packets;
}

}  // namespace amaius
