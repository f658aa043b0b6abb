// The Tello UDP SDK link: commands on the drone's port 8889 answered in order (timeouts,
// retries, keepalive), state strings at about 10 Hz to our port 8890, and H.264 video cut into
// 1460-byte datagrams to our port 11111 (a shorter datagram ends a frame).
#pragma once

#include "drivers/asio.h"
#include <deque>
#include <string>
#include <vector>

#include "core/logging.h"
#include "core/settings.h"
#include "drivers/drone_link.h"
#include "drivers/link_monitor.h"
#include "drivers/tello/tello_state.h"

namespace amaius {

class TelloLink : public DroneLink {
 public:
  TelloLink(boost::asio::io_context& io, const TelloSettings& settings, bool flight_control);
  ~TelloLink() override;

  void OnTelemetry(TelemetryHandler handler) override { telemetry_handler_ = std::move(handler); }
  void OnVideo(VideoHandler handler) override { video_handler_ = std::move(handler); }
  void Connect() override;
  void Disconnect() override;
  void Takeoff(ResultHandler done) override;
  void Land(ResultHandler done) override;
  void Emergency(ResultHandler done) override;
  CommandStatus Rc(double roll, double pitch, double yaw, double climb) override;
  LinkHealth health() const override;

  // Any SDK command ("battery?", "streamon"...), answered through done.
  void Send(const std::string& command, ResultHandler done);

  // Largest frame kept; a longer run of datagrams without an end is dropped.
  static constexpr size_t kMaxFrameBytes = 4 << 20;
  static constexpr size_t kDatagramBytes = 1460;

 private:
  using udp = boost::asio::ip::udp;
  struct Pending {
    std::string command;
    ResultHandler done;
    int attempts = 0;
  };
  void OpenSockets();
  // Receives datagrams on socket for as long as the link runs; those from the drone go to
  // on_datagram(size), the rest are counted and dropped.
  template <typename Buffer, typename OnDatagram>
  void Listen(udp::socket& socket, Buffer& buffer, udp::endpoint& sender, OnDatagram on_datagram) {
    socket.async_receive_from(boost::asio::buffer(buffer), sender,
                              [this, &socket, &buffer, &sender, on_datagram](const boost::system::error_code& error,
                                                                             size_t size) {
                                if (error || !running_) return;
                                if (monitor_.Accept(sender.address())) on_datagram(size);
                                Listen(socket, buffer, sender, on_datagram);
                              });
  }
  void ReceiveCommandReply();
  void ReceiveState();
  void ReceiveVideo();
  void SendFront();
  void Finish(CommandStatus status, const std::string& reply);
  void ArmReplyTimer();
  void Tick();

  boost::asio::io_context& io_;
  TelloSettings settings_;
  bool flight_control_;
  TelloVelocityUnit velocity_unit_;
  std::shared_ptr<spdlog::logger> log_;
  udp::endpoint drone_;
  udp::socket command_socket_, state_socket_, video_socket_;
  boost::asio::steady_timer reply_timer_, tick_timer_, pace_timer_;
  udp::endpoint command_sender_, state_sender_, video_sender_;
  std::array<char, 2048> command_buffer_{};
  std::array<char, 2048> state_buffer_{};
  std::vector<uint8_t> video_buffer_;
  std::vector<uint8_t> frame_;
  Timestamp frame_arrival_{0};
  std::deque<Pending> queue_;
  bool in_flight_ = false;  // sent and waiting for its reply
  bool pacing_ = false;     // waiting to be sent (100 ms after the previous command)
  bool running_ = false;
  Timestamp last_command_{0};
  Timestamp last_handshake_{0};
  TelemetryHandler telemetry_handler_;
  VideoHandler video_handler_;
  LinkMonitor monitor_;
};

}  // namespace amaius
