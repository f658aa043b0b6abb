// A Tello on the wire, for tests and the demo: answers the SDK commands on its command port,
// sends state strings at 10 Hz from that port to the controller's state port once in SDK mode
// (each recorded sample when the flight's clock, started with the video, reaches it:
// sim/emulated_flight.h), and after "streamon" streams H.264 in 1460-byte datagrams paced at
// the frame rate. Telemetry and video come from a recording folder (the simulator's output),
// looped, else it hovers. Faults can be injected (sim/fault_injector.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "drivers/asio.h"
#include "sim/emulated_flight.h"
#include "sim/fault_injector.h"

namespace amaius {

struct TelloEmulatorOptions {
  std::string address = "127.0.0.1";  // where it listens (192.168.10.1 on a real network)
  int command_port = 8889;
  int controller_state_port = 8890;
  int controller_video_port = 11111;
  std::filesystem::path video, trajectory;  // or an H.264 file and its camera's TUM trajectory
  std::filesystem::path recording;  // video.h264 + video_index.csv + telemetry.csv; empty: hover
  EmulatorFaults faults;
  uint64_t seed = 1;
};

struct TelloEmulatorStats {
  uint64_t commands = 0;
  uint64_t state_datagrams = 0;
  uint64_t video_frames = 0;
  uint64_t video_datagrams = 0;
  std::vector<std::string> flight_commands;  // takeoff, land, emergency, rc ... as received
};

class TelloEmulator {
 public:
  // Throws std::runtime_error when the recording cannot be read or the port is taken.
  TelloEmulator(boost::asio::io_context& io, const TelloEmulatorOptions& options);
  void Start();
  void Stop();
  TelloEmulatorStats stats() const;

 private:
  using udp = boost::asio::ip::udp;
  void Receive();
  void Answer(const std::string& command);
  void SendState();
  void SendVideo();

  boost::asio::io_context& io_;
  TelloEmulatorOptions options_;
  udp::socket command_socket_, video_socket_;
  boost::asio::steady_timer state_timer_, video_timer_;
  udp::endpoint sender_, controller_;
  std::array<char, 2048> buffer_{};
  EmulatedFlight flight_;
  FaultInjector faults_;
  bool sdk_mode_ = false, streaming_ = false, running_ = false;
  size_t next_frame_ = 0;
  int battery_percent_ = 87;  // what state last said; battery? answers the same
  std::chrono::steady_clock::time_point stream_start_, sdk_start_;
  mutable std::mutex stats_mutex_;
  TelloEmulatorStats stats_;
};

}  // namespace amaius
