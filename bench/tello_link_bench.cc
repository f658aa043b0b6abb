// The Tello link and decoder at 30 fps, 960x720, against the emulator over loopback UDP:
// the latency added from a frame's last datagram to its decoded frame (p50, p95), and the CPU
// time of the link + decode thread as a share of one core.
#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include "core/settings.h"
#include "drivers/tello/tello_link.h"
#include "drivers/video/video_decoder.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "sim/tello_emulator.h"

namespace amaius {
namespace {

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

int Run() {
  const auto folder = std::filesystem::temp_directory_path() / "amaius_tello_link_bench";
  if (!std::filesystem::exists(folder / "meta.yaml")) {
    const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/office_corridor.yaml");
    RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir())),
                 {.duration_s = 10}, folder);
  }
  boost::asio::io_context drone_io, link_io;
  TelloEmulatorOptions emulator_options;
  emulator_options.command_port = 31889;
  emulator_options.controller_state_port = 31890;
  emulator_options.controller_video_port = 31891;
  emulator_options.recording = folder;
  TelloEmulator emulator(drone_io, emulator_options);
  TelloSettings settings;
  settings.address = "127.0.0.1";
  settings.command_port = 31889;
  settings.state_port = 31890;
  settings.video_port = 31891;
  TelloLink link(link_io, settings, false);
  VideoDecoder decoder;  // gray and BGR, as the pipeline needs
  std::vector<double> latency_ms;
  Timestamp last_datagram{0};
  link.OnVideo([&](std::span<const uint8_t> unit, Timestamp) {
    last_datagram = Clock::Now();  // the frame's last datagram has just been read
    auto sink = [&](Frame&& frame) {
      if (frame.t == last_datagram) latency_ms.push_back(ToSeconds(Clock::Now() - last_datagram) * 1e3);
    };
    decoder.Feed(unit, last_datagram, sink);
    decoder.EndOfAccessUnit(sink);  // the link delivers whole access units
  });
  auto drone_work = boost::asio::make_work_guard(drone_io);
  std::thread drone([&] { drone_io.run(); });
  emulator.Start();
  link.Connect();
  double cpu_s = 0;
  constexpr double kSeconds = 10;
  std::thread link_thread([&] {
    const double start = ThreadCpuSeconds();
    link_io.run_for(std::chrono::seconds(static_cast<int>(kSeconds)));
    cpu_s = ThreadCpuSeconds() - start;
  });
  link_thread.join();
  emulator.Stop();
  drone_work.reset();
  drone_io.stop();
  drone.join();
  std::sort(latency_ms.begin(), latency_ms.end());
  if (latency_ms.empty()) {
    std::puts("tello_link: no frames decoded");
    return 1;
  }
  auto at = [&](double q) { return latency_ms[static_cast<size_t>(q * (latency_ms.size() - 1))]; };
  std::printf("tello_link_960x720_30fps frames=%zu added_latency_p50_ms=%.2f p95_ms=%.2f cpu_percent_of_one_core=%.1f\n",
              latency_ms.size(), at(0.5), at(0.95), 100 * cpu_s / kSeconds);
  return 0;
}

}  // namespace
}  // namespace amaius

int main() { return amaius::Run(); }
