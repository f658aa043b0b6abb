#include "drivers/video/video_file_writer.h"

#include <stdexcept>

namespace amaius {

VideoFileWriter::VideoFileWriter(const std::filesystem::path& path, int width_px, int height_px,
                                 int fps, int keyframe_interval)
    : path_(path), packet_(av_packet_alloc()) {
  auto fail = [&](const std::string& why) {
    throw std::runtime_error("cannot write video " + path_.string() + ": " + why);
  };
  int error = avformat_alloc_output_context2(&format_, nullptr, nullptr, path.c_str());
  if (error < 0 || format_ == nullptr) fail(AvErrorText(error));

  H264EncoderOptions options;
  options.width_px = width_px;
  options.height_px = height_px;
  options.fps = fps;
  options.keyframe_interval = keyframe_interval;
  options.global_header = (format_->oformat->flags & AVFMT_GLOBALHEADER) != 0;
  encoder_ = std::make_unique<H264Encoder>(options);

  stream_ = avformat_new_stream(format_, nullptr);
  if (stream_ == nullptr) fail("cannot add a stream");
  error = avcodec_parameters_from_context(stream_->codecpar, &encoder_->context());
  if (error < 0) fail(AvErrorText(error));
  stream_->time_base = encoder_->context().time_base;
  stream_->avg_frame_rate = AVRational{fps, 1};
  if ((format_->oformat->flags & AVFMT_NOFILE) == 0) {
    error = avio_open(&format_->pb, path.c_str(), AVIO_FLAG_WRITE);
    if (error < 0) fail(AvErrorText(error));
  }
  error = avformat_write_header(format_, nullptr);
  if (error < 0) fail(AvErrorText(error));
}

VideoFileWriter::~VideoFileWriter() {
  try {
    Close();
  } catch (const std::exception&) {
    // Destructors must not throw; Close() reports errors to callers that ask.
  }
  if (format_ != nullptr) {
    if ((format_->oformat->flags & AVFMT_NOFILE) == 0) avio_closep(&format_->pb);
    avformat_free_context(format_);
  }
}

void VideoFileWriter::Write(const cv::Mat& bgr) { WritePackets(encoder_->Encode(bgr)); }

void VideoFileWriter::WritePackets(const std::vector<EncodedPacket>& packets) {
  for (const EncodedPacket& encoded : packets) {
    if (av_new_packet(packet_.get(), static_cast<int>(encoded.bytes.size())) < 0) {
      throw std::runtime_error("out of memory writing " + path_.string());
    }
    std::copy(encoded.bytes.begin(), encoded.bytes.end(), packet_->data);
    packet_->pts = packet_->dts = encoded.pts;
    packet_->duration = 1;
    if (encoded.keyframe) packet_->flags |= AV_PKT_FLAG_KEY;
    packet_->stream_index = stream_->index;
    av_packet_rescale_ts(packet_.get(), encoder_->context().time_base, stream_->time_base);
    const int error = av_interleaved_write_frame(format_, packet_.get());
    av_packet_unref(packet_.get());
    if (error < 0) throw std::runtime_error("writing " + path_.string() + ": " + AvErrorText(error));
  }
}

void VideoFileWriter::Close() {
  if (closed_ || format_ == nullptr) return;
  closed_ = true;
  WritePackets(encoder_->Flush());
  const int error = av_write_trailer(format_);
  if (error < 0) throw std::runtime_error("closing " + path_.string() + ": " + AvErrorText(error));
}

}  // namespace amaius
