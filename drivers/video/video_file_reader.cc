#include "drivers/video/video_file_reader.h"

extern "C" {
#include <libavcodec/bsf.h>
}

#include <stdexcept>

namespace amaius {

VideoFileReader::VideoFileReader(const std::filesystem::path& path, VideoDecoderOptions options)
    : path_(path), decoder_(options), packet_(av_packet_alloc()) {
  auto fail = [&](const std::string& why) {
    if (format_ != nullptr) avformat_close_input(&format_);
    av_bsf_free(&to_annex_b_);
    throw std::runtime_error("cannot read video " + path_.string() + ": " + why);
  };
  int error = avformat_open_input(&format_, path.c_str(), nullptr, nullptr);
  if (error < 0) fail(AvErrorText(error));
  error = avformat_find_stream_info(format_, nullptr);
  if (error < 0) fail(AvErrorText(error));
  stream_index_ = av_find_best_stream(format_, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream_index_ < 0) fail("no video stream");
  const AVStream* stream = format_->streams[stream_index_];
  if (stream->codecpar->codec_id != AV_CODEC_ID_H264) {
    fail(std::string("the video is ") + avcodec_get_name(stream->codecpar->codec_id) +
         ", amaius decodes H.264 only");
  }
  time_base_ = stream->time_base;
  width_px_ = stream->codecpar->width;
  height_px_ = stream->codecpar->height;
  frame_count_hint_ = stream->nb_frames;
  const AVRational rate = stream->avg_frame_rate.num > 0 ? stream->avg_frame_rate
                                                         : stream->r_frame_rate;
  if (rate.num > 0 && rate.den > 0) fps_ = av_q2d(rate);

  // Containers store H.264 length-prefixed with the parameter sets in extradata (avcC, first
  // byte 1); the decoder path takes Annex-B as a drone sends it.
  const AVCodecParameters* parameters = stream->codecpar;
  if (parameters->extradata_size > 0 && parameters->extradata[0] == 1) {
    const AVBitStreamFilter* filter = av_bsf_get_by_name("h264_mp4toannexb");
    if (filter == nullptr || av_bsf_alloc(filter, &to_annex_b_) < 0) fail("no h264_mp4toannexb");
    avcodec_parameters_copy(to_annex_b_->par_in, parameters);
    to_annex_b_->time_base_in = stream->time_base;
    error = av_bsf_init(to_annex_b_);
    if (error < 0) fail(AvErrorText(error));
  }
}

VideoFileReader::~VideoFileReader() {
  av_bsf_free(&to_annex_b_);
  avformat_close_input(&format_);
}

void VideoFileReader::FeedPacket(const AVPacket& packet) {
  // Raw streams may lack timestamps: fall back to the packet count at the nominal rate.
  const int64_t pts = packet.pts != AV_NOPTS_VALUE ? packet.pts : packet.dts;
  const Timestamp t = pts != AV_NOPTS_VALUE
                          ? FromSeconds(static_cast<double>(pts) * av_q2d(time_base_))
                          : FromSeconds(static_cast<double>(packets_read_) / fps_);
  ++packets_read_;
  decoder_.Feed({packet.data, static_cast<size_t>(packet.size)}, t,
                [&](Frame&& frame) { ready_.push_back(std::move(frame)); });
}

bool VideoFileReader::ReadPacket(const std::function<void(const AVPacket&)>& sink) {
  const int error = av_read_frame(format_, packet_.get());
  if (error < 0) return false;
  if (packet_->stream_index != stream_index_) {
    av_packet_unref(packet_.get());
    return true;
  }
  if (to_annex_b_ == nullptr) {
    sink(*packet_);
    av_packet_unref(packet_.get());
    return true;
  }
  if (av_bsf_send_packet(to_annex_b_, packet_.get()) < 0) av_packet_unref(packet_.get());
  while (av_bsf_receive_packet(to_annex_b_, packet_.get()) == 0) {
    sink(*packet_);
    av_packet_unref(packet_.get());
  }
  return true;
}

std::optional<std::vector<uint8_t>> VideoFileReader::NextAccessUnit() {
  const auto keep = [&](const AVPacket& packet) { units_.emplace_back(packet.data, packet.data + packet.size); };
  while (units_.empty() && ReadPacket(keep)) {
  }
  if (units_.empty()) return std::nullopt;
  std::vector<uint8_t> unit = std::move(units_.front());
  units_.pop_front();
  return unit;
}

std::optional<Frame> VideoFileReader::Next() {
  while (ready_.empty() && !at_end_) {
    if (!ReadPacket([&](const AVPacket& packet) { FeedPacket(packet); })) {
      at_end_ = true;
      decoder_.Flush([&](Frame&& frame) { ready_.push_back(std::move(frame)); });
    }
  }
  if (ready_.empty()) return std::nullopt;
  Frame frame = std::move(ready_.front());
  ready_.pop_front();
  return frame;
}

}  // namespace amaius
