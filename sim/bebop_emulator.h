// A Bebop 2 on the wire, for tests and the demo: the TCP discovery handshake, ARNetworkAL over
// UDP (acknowledgements both ways, ping/pong), navdata at 5 Hz on buffer 127 (speed, attitude
// and altitude, packed into one datagram as the drone's sender does; each recorded sample when
// the flight's clock, started with the video, reaches it: sim/emulated_flight.h), events on
// buffer 126 (battery, flying state, video state) retried until acknowledged, answers to
// AllStates and AllSettings, and after VideoEnable(1) the recording's video as RTP (STAP-A /
// FU-A) from its stream port to the controller's, paced at the frame rate; RTCP receiver
// reports are read on its control port. Faults: sim/fault_injector.h.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "drivers/asio.h"
#include "drivers/bebop/acked_sender.h"
#include "drivers/bebop/arcommands.h"
#include "drivers/bebop/arnetwork.h"
#include "drivers/bebop/rtcp.h"
#include "sim/emulated_flight.h"
#include "sim/fault_injector.h"

namespace amaius {

struct BebopEmulatorOptions {
  std::string address = "127.0.0.1";  // where it listens (192.168.42.1 on a real network)
  int discovery_port = 44444;
  int c2d_port = 54321;    // told to the controller in the discovery reply
  int stream_port = 5004;  // RTP comes from here
  int control_port = 5005;
  int max_packet_bytes = 1400;      // of RTP packets
  std::filesystem::path video, trajectory;  // or an H.264 file and its camera's TUM trajectory
  std::filesystem::path recording;  // as for the Tello emulator; empty: hover, no video
  EmulatorFaults faults;
  uint64_t seed = 1;
};

struct BebopEmulatorStats {
  uint64_t handshakes = 0;
  uint64_t frames_received = 0;
  uint64_t acks_received = 0;  // of our events
  uint64_t navdata_datagrams = 0;
  uint64_t pongs = 0;
  uint64_t video_frames = 0;
  uint64_t rtp_packets = 0;
  bool video_enabled = false;
  uint64_t receiver_reports = 0;  // RTCP from the controller
  ReceptionReport last_report;
  std::vector<std::string> commands;  // every command other than PCMD, by table name
  std::vector<std::string>
      flight_commands;  // TakeOff, Landing, Emergency, and PCMD when it changes
};

class BebopEmulator {
 public:
  // Throws std::runtime_error when the recording cannot be read or a port is taken.
  BebopEmulator(boost::asio::io_context& io, const BebopEmulatorOptions& options);
  void Start();
  void Stop();
  BebopEmulatorStats stats() const;

 private:
  using udp = boost::asio::ip::udp;
  using tcp = boost::asio::ip::tcp;
  struct Handshake;
  void Accept();
  void ReadRequest(const std::shared_ptr<Handshake>& handshake);
  void Connected(const boost::asio::ip::address& controller, int d2c_port, int stream_port);
  void ReceiveNetwork();
  void ReceiveReports();
  void HandleCommand(std::span<const uint8_t> payload);
  void SendEvent(BebopCommand command, std::vector<ArgValue> args);
  void SetFlyingState(int state);
  void SendNavdata();
  void SendVideo();
  void SendFrame(FrameType type, uint8_t buffer, std::span<const uint8_t> payload);

  boost::asio::io_context& io_;
  BebopEmulatorOptions options_;
  tcp::acceptor acceptor_;
  udp::socket network_socket_, video_socket_, control_socket_;
  boost::asio::steady_timer navdata_timer_, video_timer_;
  udp::endpoint controller_, controller_video_, sender_, control_sender_;
  std::vector<uint8_t> buffer_, control_buffer_;
  EmulatedFlight flight_;
  FaultInjector faults_;
  AckedSender events_;
  SequenceCounter sequences_;
  SequenceWindow incoming_;
  bool running_ = false, connected_ = false, streaming_ = false;
  std::chrono::steady_clock::time_point stream_start_;
  size_t next_frame_ = 0;
  uint64_t navdata_ticks_ = 0;
  uint16_t rtp_sequence_ = 0;
  int battery_percent_ = -1;  // last sent
  int flying_state_ = -1;     // last sent
  bool commanded_ = false;    // flight commands decide the flying state from then on
  std::array<int64_t, 5> last_pcmd_{};
  mutable std::mutex stats_mutex_;
  BebopEmulatorStats stats_;
};

}  // namespace amaius
