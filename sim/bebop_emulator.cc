#include "sim/bebop_emulator.h"

#include <fmt/format.h>

#include <cmath>

#include "core/time.h"
#include "drivers/bebop/bebop_navdata.h"
#include "drivers/bebop/discovery.h"
#include "drivers/bebop/rtp.h"

namespace amaius {

namespace asio = boost::asio;

namespace {

constexpr uint32_t kSsrc = 0x42424242;
constexpr double kNavdataPeriodS = 0.2;  // 5 Hz
// FlyingStateChanged's values.
constexpr int kFlyingLanded = 0, kFlyingTakingOff = 1, kFlyingHovering = 2, kFlyingLanding = 4,
              kFlyingEmergency = 5;

}  // namespace

struct BebopEmulator::Handshake {
  explicit Handshake(asio::io_context& io) : socket(io) {}
  tcp::socket socket;
  std::string text;
  std::array<char, 512> chunk{};
  std::string reply;
};

BebopEmulator::BebopEmulator(asio::io_context& io, const BebopEmulatorOptions& options)
    : io_(io),
      options_(options),
      acceptor_(io, tcp::endpoint(asio::ip::make_address(options.address),
                                  static_cast<uint16_t>(options.discovery_port))),
      network_socket_(io, udp::endpoint(asio::ip::make_address(options.address),
                                        static_cast<uint16_t>(options.c2d_port))),
      video_socket_(io, udp::endpoint(asio::ip::make_address(options.address),
                                      static_cast<uint16_t>(options.stream_port))),
      control_socket_(io, udp::endpoint(asio::ip::make_address(options.address),
                                        static_cast<uint16_t>(options.control_port))),
      navdata_timer_(io),
      video_timer_(io),
      buffer_(65536),
      control_buffer_(2048),
      flight_(EmulatedFlight::Load(options.recording, options.video, options.trajectory, Drone::kBebop)),
      faults_(io, options.faults, options.seed),
      events_(io, bebop_buffer::kEvent, 0.15, 5, [this](std::span<const uint8_t> datagram) {
        faults_.Send(network_socket_, controller_, datagram);
      }) {}

void BebopEmulator::Start() {
  asio::post(io_, [this] {
    running_ = true;
    Accept();
    ReceiveNetwork();
    ReceiveReports();
  });
}

void BebopEmulator::Stop() {
  asio::post(io_, [this] {
    running_ = false;
    navdata_timer_.cancel();
    video_timer_.cancel();
    events_.Clear();
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    network_socket_.close(ignored);
    video_socket_.close(ignored);
    control_socket_.close(ignored);
  });
}

BebopEmulatorStats BebopEmulator::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void BebopEmulator::Accept() {
  auto handshake = std::make_shared<Handshake>(io_);
  acceptor_.async_accept(handshake->socket,
                         [this, handshake](const boost::system::error_code& error) {
                           if (error || !running_) return;
                           ReadRequest(handshake);
                           Accept();
                         });
}

void BebopEmulator::ReadRequest(const std::shared_ptr<Handshake>& handshake) {
  handshake->socket.async_read_some(
      asio::buffer(handshake->chunk),
      [this, handshake](const boost::system::error_code& error, size_t size) {
        if (error || !running_) return;  // the controller went away without a request
        handshake->text.append(handshake->chunk.data(), size);
        std::string request_text = handshake->text;
        if (const size_t nul = request_text.find('\0'); nul != std::string::npos)
          request_text.resize(nul);
        std::string parse_error;
        const auto request = ParseDiscoveryRequest(request_text, parse_error);
        if (!request) {
          if (handshake->text.size() < kDiscoveryMaxBytes) ReadRequest(handshake);  // more may come
          return;
        }
        DiscoveryReply reply;
        reply.c2d_port = options_.c2d_port;
        reply.stream_port = options_.stream_port;
        reply.control_port = options_.control_port;
        reply.max_packet_size = options_.max_packet_bytes;
        handshake->reply = FormatDiscoveryReply(reply) + '\0';
        const asio::ip::address controller = handshake->socket.remote_endpoint().address();
        asio::async_write(handshake->socket, asio::buffer(handshake->reply),
                          [handshake](const boost::system::error_code&, size_t) {
                            boost::system::error_code ignored;
                            handshake->socket.shutdown(tcp::socket::shutdown_both, ignored);
                          });
        Connected(controller, request->d2c_port, request->stream_port);
      });
}

void BebopEmulator::Connected(const asio::ip::address& controller, int d2c_port, int stream_port) {
  controller_ = udp::endpoint(controller, static_cast<uint16_t>(d2c_port));
  controller_video_ = udp::endpoint(controller, static_cast<uint16_t>(stream_port));
  incoming_.Reset();
  {
    std::lock_guard lock(stats_mutex_);
    ++stats_.handshakes;
  }
  if (connected_) return;
  connected_ = true;
  faults_.StartClock();
  SendNavdata();
}

void BebopEmulator::ReceiveNetwork() {
  network_socket_.async_receive_from(
      asio::buffer(buffer_), sender_, [this](const boost::system::error_code& error, size_t size) {
        if (error || !running_) return;
        const SplitResult split = SplitFrames({buffer_.data(), size});
        for (const NetworkFrame& frame : split.frames) {
          {
            std::lock_guard lock(stats_mutex_);
            ++stats_.frames_received;
          }
          if (frame.type == FrameType::kAck) {
            if (frame.buffer == bebop_buffer::kEvent + bebop_buffer::kAckOffset &&
                !frame.payload.empty()) {
              events_.OnAck(frame.payload[0]);
              std::lock_guard lock(stats_mutex_);
              ++stats_.acks_received;
            }
            continue;
          }
          if (frame.type == FrameType::kDataWithAck) {
            const uint8_t sequence = frame.sequence;
            SendFrame(FrameType::kAck,
                      static_cast<uint8_t>(frame.buffer + bebop_buffer::kAckOffset),
                      {&sequence, 1});
          }
          if (!incoming_.Accept(frame.buffer, frame.sequence)) continue;
          if (frame.buffer == bebop_buffer::kPing) {
            SendFrame(FrameType::kData, bebop_buffer::kPong, frame.payload);
          } else if (frame.buffer == bebop_buffer::kPong) {
            std::lock_guard lock(stats_mutex_);
            ++stats_.pongs;
          } else {
            HandleCommand(frame.payload);
          }
        }
        ReceiveNetwork();
      });
}

void BebopEmulator::ReceiveReports() {
  control_socket_.async_receive_from(
      asio::buffer(control_buffer_), control_sender_,
      [this](const boost::system::error_code& error, size_t size) {
        if (error || !running_) return;
        if (const auto report = ParseReceiverReport({control_buffer_.data(), size})) {
          std::lock_guard lock(stats_mutex_);
          ++stats_.receiver_reports;
          stats_.last_report = *report;
        }
        ReceiveReports();
      });
}

void BebopEmulator::HandleCommand(std::span<const uint8_t> payload) {
  const DecodeResult decoded = DecodeCommand(payload);
  if (decoded.status != DecodeStatus::kOk) return;
  const ArCommand& command = *decoded.command;
  if (command.command == BebopCommand::kPcmd) {
    const std::array<int64_t, 5> pcmd = {command.Int(0), command.Int(1), command.Int(2),
                                         command.Int(3), command.Int(4)};
    if (pcmd != last_pcmd_) {
      last_pcmd_ = pcmd;
      std::lock_guard lock(stats_mutex_);
      stats_.flight_commands.push_back(
          fmt::format("PCMD {} {} {} {} {}", pcmd[0], pcmd[1], pcmd[2], pcmd[3], pcmd[4]));
    }
    return;
  }
  {
    std::lock_guard lock(stats_mutex_);
    stats_.commands.emplace_back(Spec(command.command).name);
    if (command.command == BebopCommand::kTakeOff || command.command == BebopCommand::kLanding ||
        command.command == BebopCommand::kEmergency) {
      stats_.flight_commands.emplace_back(Spec(command.command).name);
    }
  }
  switch (command.command) {
    case BebopCommand::kAllStates: {
      const BebopNavdata navdata =
          ToBebopNavdata(flight_.SampleAt(EmulatedFlight::SecondsInto(streaming_, stream_start_)));
      battery_percent_ = navdata.battery_percent;
      SendEvent(BebopCommand::kBatteryStateChanged, {int64_t{battery_percent_}});
      SetFlyingState(commanded_ ? flying_state_ : navdata.flying_state);
      SendEvent(BebopCommand::kVideoEnableChanged, {int64_t{streaming_ ? 0 : 1}});
      SendEvent(BebopCommand::kAllStatesChanged, {});
      break;
    }
    case BebopCommand::kAllSettings:
      SendEvent(BebopCommand::kAllSettingsChanged, {});
      break;
    case BebopCommand::kTakeOff:
      commanded_ = true;
      SetFlyingState(kFlyingTakingOff);
      SetFlyingState(kFlyingHovering);
      break;
    case BebopCommand::kLanding:
      commanded_ = true;
      SetFlyingState(kFlyingLanding);
      SetFlyingState(kFlyingLanded);
      break;
    case BebopCommand::kEmergency:
      commanded_ = true;
      SetFlyingState(kFlyingEmergency);
      break;
    case BebopCommand::kVideoEnable: {
      const bool enable = command.Int(0) != 0;
      SendEvent(BebopCommand::kVideoEnableChanged, {int64_t{enable ? 0 : 1}});
      {
        std::lock_guard lock(stats_mutex_);
        stats_.video_enabled = enable;
      }
      if (enable && !streaming_) {
        streaming_ = true;
        stream_start_ = std::chrono::steady_clock::now();
        next_frame_ = 0;
        SendVideo();
      } else if (!enable) {
        streaming_ = false;
        video_timer_.cancel();
      }
      break;
    }
    default:
      break;
  }
}

void BebopEmulator::SendEvent(BebopCommand command, std::vector<ArgValue> args) {
  events_.Push(EncodeCommand(command, args), nullptr);
}

void BebopEmulator::SetFlyingState(int state) {
  if (state == flying_state_) return;
  flying_state_ = state;
  SendEvent(BebopCommand::kFlyingStateChanged, {int64_t{state}});
}

void BebopEmulator::SendFrame(FrameType type, uint8_t buffer, std::span<const uint8_t> payload) {
  std::vector<uint8_t> datagram;
  AppendFrame(datagram, type, buffer, sequences_.Next(buffer), payload);
  faults_.Send(network_socket_, controller_, datagram);
}

void BebopEmulator::SendNavdata() {
  if (!running_) return;
  const double flight_s = EmulatedFlight::SecondsInto(streaming_, stream_start_);
  const BebopNavdata navdata = ToBebopNavdata(flight_.SampleAt(flight_s));
  std::vector<uint8_t> datagram;
  const auto add = [&](BebopCommand command, std::vector<ArgValue> args) {
    AppendFrame(datagram, FrameType::kData, bebop_buffer::kNavdata,
                sequences_.Next(bebop_buffer::kNavdata), EncodeCommand(command, args));
  };
  add(BebopCommand::kSpeedChanged,
      {navdata.speed_north_m_s, navdata.speed_east_m_s, navdata.speed_down_m_s});
  add(BebopCommand::kAttitudeChanged, {navdata.roll_rad, navdata.pitch_rad, navdata.yaw_rad});
  add(BebopCommand::kAltitudeChanged, {navdata.altitude_m});
  faults_.Send(network_socket_, controller_, datagram);
  if (faults_.GarbageDue(kNavdataPeriodS)) {
    const std::vector<uint8_t> garbage = {2, 127, 9, 0xff, 0xff,
                                          0, 0,   1, 4,    5};  // a size past the end
    faults_.Send(network_socket_, controller_, garbage);
  }
  if (navdata.battery_percent != battery_percent_) {
    battery_percent_ = navdata.battery_percent;
    SendEvent(BebopCommand::kBatteryStateChanged, {int64_t{battery_percent_}});
  }
  if (!commanded_) SetFlyingState(navdata.flying_state);
  if (navdata_ticks_++ % 5 == 0) {  // a ping a second, the drone's timespec
    SendFrame(FrameType::kData, bebop_buffer::kPing, PingPayload(Clock::Now()));
  }
  {
    std::lock_guard lock(stats_mutex_);
    ++stats_.navdata_datagrams;
  }
  navdata_timer_.expires_at(
      flight_.NextSendTime(streaming_, stream_start_, flight_s, kNavdataPeriodS));
  navdata_timer_.async_wait([this](const boost::system::error_code& error) {
    if (!error) SendNavdata();
  });
}

void BebopEmulator::SendVideo() {
  if (!streaming_ || !running_) return;
  const std::vector<std::string>& frames = flight_.frames();
  if (!frames.empty()) {
    const std::string& frame = frames[next_frame_ % frames.size()];
    const auto timestamp = static_cast<uint32_t>(
        std::llround(static_cast<double>(next_frame_) * 90000.0 / flight_.fps()));
    const auto packets = PacketizeAccessUnit(
        {reinterpret_cast<const uint8_t*>(frame.data()), frame.size()}, timestamp, kSsrc,
        rtp_sequence_, static_cast<size_t>(options_.max_packet_bytes));
    for (const std::vector<uint8_t>& packet : packets)
      faults_.Send(video_socket_, controller_video_, packet);
    std::lock_guard lock(stats_mutex_);
    ++stats_.video_frames;
    stats_.rtp_packets += packets.size();
  }
  ++next_frame_;
  video_timer_.expires_at(
      stream_start_ +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(static_cast<double>(next_frame_) / flight_.fps())));
  video_timer_.async_wait([this](const boost::system::error_code& error) {
    if (!error) SendVideo();
  });
}

}  // namespace amaius
