#include "drivers/video/video_decoder.h"

#include <stdexcept>

namespace amaius {

VideoDecoderOptions VideoDecoderOptions::From(const VideoSettings& settings) {
  VideoDecoderOptions options;
  options.threads = settings.decoder_threads;
  options.drop_corrupt_frames = settings.drop_corrupt_frames;
  options.error_log_interval = FromSeconds(settings.error_log_interval_s);
  return options;
}

VideoDecoder::VideoDecoder(VideoDecoderOptions options)
    : options_(options),
      log_(ModuleLogger("video")),
      error_limiter_(options.error_log_interval),
      packet_(av_packet_alloc()),
      frame_(av_frame_alloc()) {
  RouteFfmpegLogs();
  const AVCodec* codec = avcodec_find_decoder(AV_CODEC_ID_H264);
  if (codec == nullptr) throw std::runtime_error("libavcodec has no H.264 decoder");
  context_.reset(avcodec_alloc_context3(codec));
  parser_ = av_parser_init(AV_CODEC_ID_H264);
  if (!context_ || parser_ == nullptr || !packet_ || !frame_) {
    throw std::runtime_error("cannot allocate the H.264 decoder");
  }
  context_->thread_count = options_.threads;
  // Frame threads delay output by a frame each; slices do not.
  context_->thread_type = options_.threads > 1 ? FF_THREAD_FRAME | FF_THREAD_SLICE : 0;
  const int error = avcodec_open2(context_.get(), codec, nullptr);
  if (error < 0) throw std::runtime_error("cannot open the H.264 decoder: " + AvErrorText(error));
}

VideoDecoder::~VideoDecoder() { av_parser_close(parser_); }

Timestamp VideoDecoder::ArrivalOfOffset(uint64_t offset) {
  while (chunk_arrivals_.size() > 1 && chunk_arrivals_[1].first <= offset) {
    chunk_arrivals_.pop_front();
  }
  return chunk_arrivals_.empty() ? Timestamp{0} : chunk_arrivals_.front().second;
}

void VideoDecoder::Feed(std::span<const uint8_t> bytes, Timestamp arrival, const FrameSink& sink) {
  if (bytes.empty()) return;
  if (chunk_arrivals_.empty() || chunk_arrivals_.back().second != arrival) {
    chunk_arrivals_.emplace_back(bytes_fed_, arrival);
  }
  bytes_fed_ += bytes.size();
  stats_.bytes_in += bytes.size();

  // libavcodec reads up to AV_INPUT_BUFFER_PADDING_SIZE bytes past the end of its input.
  padded_.assign(bytes.begin(), bytes.end());
  padded_.resize(bytes.size() + AV_INPUT_BUFFER_PADDING_SIZE, 0);
  const uint8_t* data = padded_.data();
  // The parser reads in int-sized steps.
  size_t left = bytes.size();
  while (left > 0) {
    uint8_t* out = nullptr;
    int out_size = 0;
    const int step = static_cast<int>(std::min<size_t>(left, 1 << 30));
    const int used = av_parser_parse2(parser_, context_.get(), &out, &out_size, data, step,
                                      AV_NOPTS_VALUE, AV_NOPTS_VALUE, 0);
    if (used < 0) {
      LogError("parser", used);
      return;
    }
    data += used;
    left -= static_cast<size_t>(used);
    if (out_size > 0) {
      const Timestamp t = ArrivalOfOffset(bytes_parsed_out_);
      bytes_parsed_out_ += static_cast<uint64_t>(out_size);
      DecodePacket(out, out_size, t, sink);
    }
  }
}

void VideoDecoder::EndOfAccessUnit(const FrameSink& sink) {
  // An empty input makes the parser hand over what it holds.
  uint8_t* out = nullptr;
  int out_size = 0;
  av_parser_parse2(parser_, context_.get(), &out, &out_size, nullptr, 0, AV_NOPTS_VALUE,
                   AV_NOPTS_VALUE, 0);
  if (out_size > 0) {
    const Timestamp t = ArrivalOfOffset(bytes_parsed_out_);
    bytes_parsed_out_ += static_cast<uint64_t>(out_size);
    DecodePacket(out, out_size, t, sink);
  }
}

void VideoDecoder::Flush(const FrameSink& sink) {
  EndOfAccessUnit(sink);
  if (avcodec_send_packet(context_.get(), nullptr) == 0) ReceiveFrames(sink);
  avcodec_flush_buffers(context_.get());
}

void VideoDecoder::DecodePacket(const uint8_t* data, int size, Timestamp t,
                                const FrameSink& sink) {
  ++stats_.packets;
  packet_->data = const_cast<uint8_t*>(data);  // libavcodec does not write unowned packets
  packet_->size = size;
  packet_->pts = t.count();
  packet_->dts = AV_NOPTS_VALUE;
  const int error = avcodec_send_packet(context_.get(), packet_.get());
  packet_->data = nullptr;
  packet_->size = 0;
  if (error < 0) {
    ++stats_.decode_errors;
    LogError("decoder rejected an access unit", error);
  }
  ReceiveFrames(sink);
}

void VideoDecoder::ReceiveFrames(const FrameSink& sink) {
  for (;;) {
    const int error = avcodec_receive_frame(context_.get(), frame_.get());
    if (error == AVERROR(EAGAIN) || error == AVERROR_EOF) return;
    if (error < 0) {
      ++stats_.decode_errors;
      LogError("decoder", error);
      return;
    }
    const bool corrupt =
        frame_->decode_error_flags != 0 || (frame_->flags & AV_FRAME_FLAG_CORRUPT) != 0;
    if (corrupt && options_.drop_corrupt_frames) {
      ++stats_.frames_dropped;
      LogError("dropped a frame with concealed errors", AVERROR_INVALIDDATA);
      av_frame_unref(frame_.get());
      continue;
    }
    Frame frame;
    frame.index = next_index_++;
    frame.t = Timestamp(frame_->best_effort_timestamp != AV_NOPTS_VALUE
                            ? frame_->best_effort_timestamp
                            : frame_->pts);
    frame.corrupt = corrupt;
    if (options_.want_gray) gray_converter_.ToGray(*frame_, frame.gray);
    if (options_.want_bgr) bgr_converter_.ToMat(*frame_, AV_PIX_FMT_BGR24, CV_8UC3, frame.bgr);
    av_frame_unref(frame_.get());
    ++stats_.frames_decoded;
    sink(std::move(frame));
  }
}

void VideoDecoder::LogError(const char* what, int error) {
  if (!error_limiter_.Allow(Clock::Now())) return;
  log_->warn(
      "H.264 {}: {} (near stream byte {}; {} decode errors and {} dropped frames so far; "
      "{} similar lines suppressed)",
      what, AvErrorText(error), bytes_parsed_out_, stats_.decode_errors, stats_.frames_dropped,
      error_limiter_.suppressed());
}

}  // namespace amaius
