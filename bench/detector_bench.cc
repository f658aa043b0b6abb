// Detector latency and throughput per model at its native input size on a 960x720 frame:
// one thread, one network with two OpenCV threads, and a pool of two single-thread networks;
// and on the Bebop's 856x480 frames at its profile's input.
#include <fmt/format.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/bench_util.h"
#include "core/camera_profile.h"
#include "core/settings.h"
#include "detect/detector_pool.h"
#include "detect/yolo_detector.h"

namespace amaius {
namespace {

const cv::Mat& TelloFrame() {
  static const cv::Mat frame = [] {
    cv::Mat image = cv::imread("/usr/share/darknet/data/dog.jpg");
    cv::resize(image, image, cv::Size(960, 720));
    return image;
  }();
  return frame;
}

// One network on a camera's frames, at the detector input its profile names (else the model's).
void Latency(benchmark::State& state, const char* model, int opencv_threads,
             const char* camera_name) {
  cv::setNumThreads(opencv_threads);
  const CameraProfile camera =
      LoadCameraProfile(ResolveCameraProfilePath(camera_name, DefaultConfigDir()));
  cv::Mat frame;
  cv::resize(TelloFrame(), frame, cv::Size(camera.width_px, camera.height_px));
  YoloDetector detector(FindModel(model, ""), YoloOptions::From(DetectorSettings{}, &camera));
  detector.Detect(frame);  // warm-up: first inference allocates
  std::vector<double> seconds;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(detector.Detect(frame));
    seconds.push_back(bench::Since(start));
  }
  bench::ReportLatency(state, seconds);
  state.SetLabel(fmt::format("{}x{} frames, input {}x{}", camera.width_px, camera.height_px,
                             detector.input_size().width, detector.input_size().height));
}

void PoolThroughput(benchmark::State& state, const char* model, int workers) {
  cv::setNumThreads(1);
  DetectorPool pool(FindModel(model, ""), YoloOptions::From(DetectorSettings{}), workers, 4);
  constexpr int kFrames = 64;
  std::vector<double> seconds;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    std::thread producer([&] {
      for (int i = 0; i < kFrames; ++i) pool.Submit(Frame{.index = i, .bgr = TelloFrame()});
    });
    for (int i = 0; i < kFrames; ++i) benchmark::DoNotOptimize(pool.Next());
    producer.join();
    seconds.push_back(bench::Since(start) / kFrames);
  }
  bench::ReportLatency(state, seconds);
}

BENCHMARK_CAPTURE(Latency, fastest_1thread, "yolo-fastest-1.1", 1, "tello")
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Latency, fastest_2threads, "yolo-fastest-1.1", 2, "tello")
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PoolThroughput, fastest_2workers, "yolo-fastest-1.1", 2)->Iterations(4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Latency, xl_1thread, "yolo-fastest-1.1-xl", 1, "tello")
    ->Iterations(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Latency, xl_2threads, "yolo-fastest-1.1-xl", 2, "tello")
    ->Iterations(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Latency, xl_1thread_bebop, "yolo-fastest-1.1-xl", 1, "bebop2")
    ->Iterations(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PoolThroughput, xl_2workers, "yolo-fastest-1.1-xl", 2)->Iterations(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace amaius

BENCHMARK_MAIN();
