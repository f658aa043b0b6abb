// Each drone link and the decoder at 30 fps against its emulator over loopback (Tello 960x720
// in 1460-byte datagrams, Bebop 2 856x480 as RTP): the latency added from a frame's last
// datagram to its decoded frame (p50, p95), and the CPU time of the link + decode thread as a
// share of one core.
#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <thread>

#include "core/settings.h"
#include "drivers/bebop/bebop_link.h"
#include "drivers/tello/tello_link.h"
#include "drivers/video/video_decoder.h"
#include "sim/bebop_emulator.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "sim/tello_emulator.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;
constexpr double kSeconds = 10;

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

fs::path Flight(Drone drone, const char* camera) {
  const fs::path folder = fs::temp_directory_path() / fmt::format("amaius_link_bench_{}", camera);
  if (!fs::exists(folder / "meta.yaml")) {
    const Scene scene =
        LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/office_corridor.yaml");
    RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath(camera, DefaultConfigDir())),
                 {.drone = drone, .duration_s = kSeconds}, folder);
  }
  return folder;
}

// Runs link_io on this thread for kSeconds with the emulator on another; prints the figures.
int Measure(const char* label, DroneLink& link, boost::asio::io_context& link_io,
            boost::asio::io_context& drone_io, const std::function<void()>& start_emulator,
            const std::function<void()>& stop_emulator) {
  VideoDecoder decoder;  // gray and BGR, as the pipeline needs
  std::vector<double> latency_ms;
  Timestamp last_datagram{0};
  link.OnVideo([&](std::span<const uint8_t> unit, Timestamp) {
    last_datagram = Clock::Now();  // the unit's last datagram has just been read
    auto sink = [&](Frame&& frame) {
      if (frame.t == last_datagram)
        latency_ms.push_back(ToSeconds(Clock::Now() - last_datagram) * 1e3);
    };
    decoder.Feed(unit, last_datagram, sink);
    decoder.EndOfAccessUnit(sink);  // the links deliver whole access units
  });
  auto drone_work = boost::asio::make_work_guard(drone_io);
  std::thread drone([&] { drone_io.run(); });
  start_emulator();
  link.Connect();
  const double start = ThreadCpuSeconds();
  link_io.run_for(std::chrono::seconds(static_cast<int>(kSeconds)));
  const double cpu_s = ThreadCpuSeconds() - start;
  stop_emulator();
  drone_work.reset();
  drone_io.stop();
  drone.join();
  if (latency_ms.empty()) {
    std::printf("%s: no frames decoded\n", label);
    return 1;
  }
  std::sort(latency_ms.begin(), latency_ms.end());
  auto at = [&](double q) {
    return latency_ms[static_cast<size_t>(q * static_cast<double>(latency_ms.size() - 1))];
  };
  std::printf("%s frames=%zu added_latency_p50_ms=%.2f p95_ms=%.2f cpu_percent_of_one_core=%.1f\n",
              label, latency_ms.size(), at(0.5), at(0.95), 100 * cpu_s / kSeconds);
  return 0;
}

int Tello() {
  boost::asio::io_context drone_io, link_io;
  TelloEmulatorOptions emulator_options;
  emulator_options.command_port = 31889;
  emulator_options.controller_state_port = 31890;
  emulator_options.controller_video_port = 31891;
  emulator_options.recording = Flight(Drone::kTello, "tello");
  TelloEmulator emulator(drone_io, emulator_options);
  TelloSettings settings;
  settings.address = "127.0.0.1";
  settings.command_port = 31889;
  settings.state_port = 31890;
  settings.video_port = 31891;
  TelloLink link(link_io, settings, false);
  return Measure(
      "tello_link_960x720_30fps", link, link_io, drone_io, [&] { emulator.Start(); },
      [&] { emulator.Stop(); });
}

int Bebop() {
  boost::asio::io_context drone_io, link_io;
  BebopEmulatorOptions emulator_options;
  emulator_options.discovery_port = 31944;
  emulator_options.c2d_port = 31945;
  emulator_options.stream_port = 31946;
  emulator_options.control_port = 31947;
  emulator_options.recording = Flight(Drone::kBebop, "bebop2");
  BebopEmulator emulator(drone_io, emulator_options);
  BebopSettings settings;
  settings.address = "127.0.0.1";
  settings.discovery_port = 31944;
  settings.d2c_port = 31948;
  settings.stream_port = 31949;
  settings.control_port = 31950;
  BebopLink link(link_io, settings, false);
  return Measure(
      "bebop_link_856x480_30fps", link, link_io, drone_io, [&] { emulator.Start(); },
      [&] { emulator.Stop(); });
}

}  // namespace
}  // namespace amaius

int main() { return amaius::Tello() | amaius::Bebop(); }
