// The Parrot Bebop 2 link (ARSDK3): a TCP discovery handshake on the drone's port 44444, then
// ARNetworkAL frames over UDP (commands to the reply's c2d_port, navdata and events to our
// d2c_port, acknowledgements both ways, ping/pong) and ARStream2 video as RTP to our stream port.
// Telemetry: one sample per datagram that carried speed, attitude or altitude. RTCP receiver
// reports go to the drone's control port every second while video arrives.
#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/logging.h"
#include "core/settings.h"
#include "drivers/asio.h"
#include "drivers/bebop/acked_sender.h"
#include "drivers/bebop/arcommands.h"
#include "drivers/bebop/arnetwork.h"
#include "drivers/bebop/bebop_navdata.h"
#include "drivers/bebop/discovery.h"
#include "drivers/bebop/rtp.h"
#include "drivers/drone_link.h"
#include "drivers/link_monitor.h"

namespace amaius {

class BebopLink : public DroneLink {
 public:
  BebopLink(boost::asio::io_context& io, const BebopSettings& settings, bool flight_control);
  ~BebopLink() override;

  void OnTelemetry(TelemetryHandler handler) override { telemetry_handler_ = std::move(handler); }
  void OnVideo(VideoHandler handler) override { video_handler_ = std::move(handler); }
  void Connect() override;
  void Disconnect() override;
  void Takeoff(ResultHandler done) override;
  void Land(ResultHandler done) override;
  void Emergency(ResultHandler done) override;
  CommandStatus Rc(double roll, double pitch, double yaw, double climb) override;
  LinkHealth health() const override;

  // Any command of the table on the acknowledged buffer; kOk once the drone acknowledged it.
  void SendAcked(BebopCommand command, std::vector<ArgValue> args, ResultHandler done);
  RtpStats video_stats() const;

 private:
  using udp = boost::asio::ip::udp;
  using tcp = boost::asio::ip::tcp;
  void OpenSockets();
  void Discover();
  void ReadDiscoveryReply();
  void EndDiscovery(const std::string& failure);
  void Handshake(const DiscoveryReply& reply);
  void ReceiveNetwork();
  void ReceiveVideo();
  void HandleDatagram(std::span<const uint8_t> datagram, Timestamp arrival);
  void HandleCommand(std::span<const uint8_t> payload, bool& navdata_changed);
  void SendFrame(FrameType type, uint8_t buffer, std::span<const uint8_t> payload);
  void SendDatagram(std::span<const uint8_t> datagram);
  void SendPcmd();
  void Tick();
  void CountMalformed(const std::string& what);

  boost::asio::io_context& io_;
  BebopSettings settings_;
  bool flight_control_;
  std::shared_ptr<spdlog::logger> log_;
  boost::asio::ip::address drone_address_;
  tcp::socket discovery_socket_;
  udp::socket network_socket_, video_socket_, control_socket_;
  boost::asio::steady_timer discovery_timer_, tick_timer_, pcmd_timer_;
  std::string discovery_reply_;
  std::array<char, 512> discovery_chunk_{};
  udp::endpoint c2d_, drone_control_, network_sender_, video_sender_;
  std::vector<uint8_t> network_buffer_, video_buffer_;
  AckedSender acked_, emergency_;
  SequenceCounter sequences_;
  SequenceWindow incoming_;
  RtpDepacketizer depacketizer_;
  BebopNavdata navdata_;
  bool running_ = false;
  bool discovering_ = false;
  bool handshaken_ = false;
  std::string last_failure_;  // logged once until something changes
  Timestamp last_discovery_{0}, last_ping_{0}, last_report_{0};
  std::array<int8_t, 4> sticks_{};  // roll, pitch, yaw, gaz in -100..100
  uint8_t pcmd_sequence_ = 0;
  TelemetryHandler telemetry_handler_;
  VideoHandler video_handler_;
  LinkMonitor monitor_;
  mutable std::mutex video_stats_mutex_;
  RtpStats video_stats_;
};

}  // namespace amaius
