// H.264 decoding speed on a one-minute clip (1800 frames at 30 fps) of photographs under a
// drifting camera, fed in 1460-byte datagrams as the Tello sends them, at the Tello's 960x720
// and the Bebop 2's 856x480. The clip's bit rate is printed: a Tello streams a few Mbit/s.
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "bench/bench_util.h"
#include "drivers/video/h264_encoder.h"
#include "drivers/video/video_decoder.h"
#include "sim/still_flyover.h"

namespace amaius {
namespace {

constexpr int kFrames = 1800;

// crf 23 gives about 2 Mbit/s at 960x720 (a Tello's usual rate), crf 18 about 4.
const std::vector<uint8_t>& Clip(cv::Size size, int crf) {
  static std::map<std::tuple<int, int, int>, std::vector<uint8_t>> clips;
  auto& bytes = clips[{size.width, size.height, crf}];
  if (!bytes.empty()) return bytes;
  std::vector<cv::Mat> stills;
  for (const char* name : {"dog", "person", "horses", "eagle", "giraffe", "kite"}) {
    stills.push_back(cv::imread(std::string("/usr/share/darknet/data/") + name + ".jpg"));
  }
  H264Encoder encoder({.width_px = size.width, .height_px = size.height, .fps = 30,
                       .keyframe_interval = 30, .crf = crf, .preset = "veryfast"});
  const int per_still = kFrames / static_cast<int>(stills.size());
  auto append = [&](const std::vector<EncodedPacket>& packets) {
    for (const auto& packet : packets) bytes.insert(bytes.end(), packet.bytes.begin(), packet.bytes.end());
  };
  for (const cv::Mat& still : stills) {
    for (int i = 0; i < per_still; ++i) {
      append(encoder.Encode(StillFlyoverFrame(still, static_cast<double>(i) / per_still, size)));
    }
  }
  append(encoder.Flush());
  return bytes;
}

void Decode(benchmark::State& state, cv::Size size, int crf, bool want_bgr, bool want_gray = true) {
  const std::vector<uint8_t>& bytes = Clip(size, crf);
  state.counters["clip_Mbit_per_s"] = static_cast<double>(bytes.size()) * 8 / 1e6 / 60.0;
  std::vector<double> seconds;
  for (auto _ : state) {
    VideoDecoder decoder({.want_gray = want_gray, .want_bgr = want_bgr});
    int64_t frames = 0;
    auto sink = [&](Frame&&) { ++frames; };
    const auto start = std::chrono::steady_clock::now();
    for (size_t offset = 0; offset < bytes.size(); offset += 1460) {
      decoder.Feed({bytes.data() + offset, std::min<size_t>(1460, bytes.size() - offset)},
                   Timestamp{0}, sink);
    }
    decoder.Flush(sink);
    seconds.push_back(bench::Since(start) / static_cast<double>(frames));
    if (frames != kFrames) state.SkipWithError("frame count differs from the clip's");
  }
  bench::ReportLatency(state, seconds);
}

BENCHMARK_CAPTURE(Decode, tello_960x720_crf23_gray_bgr, cv::Size(960, 720), 23, true)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Decode, tello_960x720_crf23_gray, cv::Size(960, 720), 23, false)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Decode, tello_960x720_crf23_none, cv::Size(960, 720), 23, false, false)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Decode, tello_960x720_crf18_gray_bgr, cv::Size(960, 720), 18, true)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Decode, bebop_856x480_crf23_gray_bgr, cv::Size(856, 480), 23, true)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace amaius

BENCHMARK_MAIN();
