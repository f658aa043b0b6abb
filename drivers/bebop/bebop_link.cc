#include "drivers/bebop/bebop_link.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <cmath>
#include <ctime>

namespace amaius {

namespace asio = boost::asio;

namespace {

// Between discovery attempts while the drone is not there.
constexpr auto kDiscoveryRetry = std::chrono::seconds(1);
constexpr auto kDiscoveryTimeout = std::chrono::seconds(2);
constexpr auto kPingPeriod = std::chrono::seconds(1);
constexpr auto kReportPeriod = std::chrono::seconds(1);
constexpr uint32_t kReporterSsrc = 0x616d6169;  // "amai"

}  // namespace

BebopLink::BebopLink(asio::io_context& io, const BebopSettings& settings, bool flight_control)
    : io_(io),
      settings_(settings),
      flight_control_(flight_control),
      log_(ModuleLogger("bebop")),
      drone_address_(asio::ip::make_address(settings.address)),
      discovery_socket_(io),
      network_socket_(io),
      video_socket_(io),
      control_socket_(io),
      discovery_timer_(io),
      tick_timer_(io),
      pcmd_timer_(io),
      network_buffer_(65536),
      video_buffer_(65536),
      acked_(io, bebop_buffer::kAckedCommand, settings.ack_timeout_s, settings.ack_retries,
             [this](std::span<const uint8_t> datagram) { SendDatagram(datagram); }),
      emergency_(io, bebop_buffer::kEmergency, settings.ack_timeout_s, -1,
                 [this](std::span<const uint8_t> datagram) { SendDatagram(datagram); }),
      depacketizer_([this](std::span<const uint8_t> unit, Timestamp arrival) {
        if (video_handler_) video_handler_(unit, arrival);
      }),
      monitor_("Bebop at " + settings.address, drone_address_, settings.lost_after_s, log_) {}

BebopLink::~BebopLink() {
  running_ = false;
  boost::system::error_code ignored;
  discovery_socket_.close(ignored);
  network_socket_.close(ignored);
  video_socket_.close(ignored);
  control_socket_.close(ignored);
}

void BebopLink::OpenSockets() {
  const auto any = asio::ip::address_v4::any();
  network_socket_.open(udp::v4());
  network_socket_.set_option(udp::socket::reuse_address(true));
  network_socket_.bind({any, static_cast<uint16_t>(settings_.d2c_port)});
  video_socket_.open(udp::v4());
  video_socket_.set_option(udp::socket::reuse_address(true));
  video_socket_.bind({any, static_cast<uint16_t>(settings_.stream_port)});
  video_socket_.set_option(asio::socket_base::receive_buffer_size(4 << 20));
  control_socket_.open(udp::v4());
  control_socket_.set_option(udp::socket::reuse_address(true));
  control_socket_.bind({any, static_cast<uint16_t>(settings_.control_port)});
}

void BebopLink::Connect() {
  asio::post(io_, [this] {
    if (running_) return;
    try {
      OpenSockets();
    } catch (const boost::system::system_error& e) {
      log_->error("cannot open the Bebop sockets (d2c port {}, stream port {}): {}",
                  settings_.d2c_port, settings_.stream_port, e.what());
      return;
    }
    running_ = true;
    ReceiveNetwork();
    ReceiveVideo();
    Discover();
    Tick();
    if (flight_control_) SendPcmd();
  });
}

void BebopLink::Disconnect() {
  asio::post(io_, [this] {
    running_ = false;
    boost::system::error_code ignored;
    discovery_timer_.cancel();
    tick_timer_.cancel();
    pcmd_timer_.cancel();
    discovery_socket_.close(ignored);
    network_socket_.close(ignored);
    video_socket_.close(ignored);
    control_socket_.close(ignored);
    acked_.Clear();
    emergency_.Clear();
    handshaken_ = false;
    monitor_.Disconnected();
  });
}

void BebopLink::Discover() {
  discovering_ = true;
  last_discovery_ = Clock::Now();
  discovery_reply_.clear();
  boost::system::error_code ignored;
  discovery_socket_.close(ignored);
  discovery_timer_.expires_after(kDiscoveryTimeout);
  discovery_timer_.async_wait([this](const boost::system::error_code& error) {
    if (!error && discovering_) EndDiscovery("no answer within 2 s");
  });
  const tcp::endpoint drone(drone_address_, static_cast<uint16_t>(settings_.discovery_port));
  discovery_socket_.async_connect(drone, [this](const boost::system::error_code& error) {
    if (!discovering_ || !running_) return;
    if (error) return EndDiscovery("connect: " + error.message());
    DiscoveryRequest request;
    request.d2c_port = settings_.d2c_port;
    request.stream_port = settings_.stream_port;
    request.control_port = settings_.control_port;
    auto text = std::make_shared<std::string>(FormatDiscoveryRequest(request));
    asio::async_write(discovery_socket_, asio::buffer(*text),
                      [this, text](const boost::system::error_code& write_error, size_t) {
                        if (!discovering_ || !running_) return;
                        if (write_error) return EndDiscovery("send: " + write_error.message());
                        ReadDiscoveryReply();
                      });
  });
}

void BebopLink::ReadDiscoveryReply() {
  discovery_socket_.async_read_some(
      asio::buffer(discovery_chunk_), [this](const boost::system::error_code& error, size_t size) {
        if (!discovering_ || !running_) return;
        if (error) return EndDiscovery("reply: " + error.message());
        discovery_reply_.append(discovery_chunk_.data(), size);
        const size_t nul = discovery_reply_.find('\0');
        if (nul == std::string::npos) {
          if (discovery_reply_.size() > kDiscoveryMaxBytes) {
            return EndDiscovery(
                fmt::format("reply longer than {} bytes without its NUL", kDiscoveryMaxBytes));
          }
          return ReadDiscoveryReply();
        }
        std::string parse_error;
        const auto reply =
            ParseDiscoveryReply(std::string_view(discovery_reply_).substr(0, nul), parse_error);
        if (!reply) return EndDiscovery("reply: " + parse_error);
        if (reply->status != 0)
          return EndDiscovery(
              fmt::format("the drone refused the connection (status {})", reply->status));
        EndDiscovery("");
        Handshake(*reply);
      });
}

void BebopLink::EndDiscovery(const std::string& failure) {
  discovering_ = false;
  discovery_timer_.cancel();
  boost::system::error_code ignored;
  discovery_socket_.close(ignored);
  if (!failure.empty() && failure != last_failure_) {
    log_->warn("Bebop discovery at {}:{}: {}; retrying", settings_.address,
               settings_.discovery_port, failure);
  }
  last_failure_ = failure;
}

void BebopLink::Handshake(const DiscoveryReply& reply) {
  c2d_ = udp::endpoint(drone_address_, static_cast<uint16_t>(reply.c2d_port));
  drone_control_ = udp::endpoint(drone_address_, static_cast<uint16_t>(reply.control_port));
  log_->info("Bebop at {} answered: commands to port {}, video from port {}", settings_.address,
             reply.c2d_port, reply.stream_port);
  handshaken_ = true;
  incoming_.Reset();  // a drone that restarted counts its sequences from anywhere
  acked_.Clear();     // what waited belonged to the previous session
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  const auto ignore = [](const CommandResult&) {};
  SendAcked(BebopCommand::kCurrentDate, {fmt::format("{:%Y-%m-%d}", local)}, ignore);
  SendAcked(BebopCommand::kCurrentTime, {fmt::format("T{:%H%M%S%z}", local)}, ignore);
  SendAcked(BebopCommand::kAllSettings, {}, ignore);
  SendAcked(BebopCommand::kAllStates, {}, ignore);
  SendAcked(BebopCommand::kVideoEnable, {int64_t{1}}, [this](const CommandResult& result) {
    if (result.status != CommandStatus::kOk) log_->warn("Bebop: VideoEnable not acknowledged");
  });
}

void BebopLink::CountMalformed(const std::string& what) {
  log_->debug("malformed datagram from the Bebop: {}", what);
  monitor_.CountMalformed();
}

void BebopLink::ReceiveNetwork() {
  network_socket_.async_receive_from(
      asio::buffer(network_buffer_), network_sender_,
      [this](const boost::system::error_code& error, size_t size) {
        if (error || !running_) return;
        if (monitor_.Accept(network_sender_.address())) {
          HandleDatagram({network_buffer_.data(), size}, Clock::Now());
        }
        ReceiveNetwork();
      });
}

void BebopLink::ReceiveVideo() {
  video_socket_.async_receive_from(
      asio::buffer(video_buffer_), video_sender_,
      [this](const boost::system::error_code& error, size_t size) {
        if (error || !running_) return;
        if (monitor_.Accept(video_sender_.address())) {
          depacketizer_.Feed({video_buffer_.data(), size}, Clock::Now());
          std::lock_guard lock(video_stats_mutex_);
          video_stats_ = depacketizer_.stats();
        }
        ReceiveVideo();
      });
}

void BebopLink::HandleDatagram(std::span<const uint8_t> datagram, Timestamp arrival) {
  const SplitResult split = SplitFrames(datagram);
  if (!split.error.empty()) CountMalformed(split.error);
  bool navdata_changed = false;
  for (const NetworkFrame& frame : split.frames) {
    if (frame.type == FrameType::kAck) {
      if (frame.payload.empty()) {
        CountMalformed("an acknowledgement without its sequence");
      } else if (frame.buffer == bebop_buffer::kAckedCommand + bebop_buffer::kAckOffset) {
        acked_.OnAck(frame.payload[0]);
      } else if (frame.buffer == bebop_buffer::kEmergency + bebop_buffer::kAckOffset) {
        emergency_.OnAck(frame.payload[0]);
      }
      continue;
    }
    if (frame.type == FrameType::kDataWithAck) {
      const uint8_t sequence = frame.sequence;  // acknowledged every time, duplicates too
      SendFrame(FrameType::kAck, static_cast<uint8_t>(frame.buffer + bebop_buffer::kAckOffset),
                {&sequence, 1});
    }
    if (!incoming_.Accept(frame.buffer, frame.sequence)) continue;
    switch (frame.buffer) {
      case bebop_buffer::kPing:
        SendFrame(FrameType::kData, bebop_buffer::kPong, frame.payload);
        break;
      case bebop_buffer::kPong:
        break;
      case bebop_buffer::kStreamV1:
        break;  // ARStream v1: old firmware, not supported
      default:
        HandleCommand(frame.payload, navdata_changed);
        break;
    }
  }
  if (navdata_changed && telemetry_handler_) telemetry_handler_(ToTelemetry(navdata_, arrival));
}

void BebopLink::HandleCommand(std::span<const uint8_t> payload, bool& navdata_changed) {
  const DecodeResult decoded = DecodeCommand(payload);
  if (decoded.status == DecodeStatus::kMalformed) return CountMalformed(decoded.error);
  if (decoded.status == DecodeStatus::kUnknown) return;  // a state amaius does not use
  const ArCommand& command = *decoded.command;
  if (ApplyNavdata(command, navdata_)) {
    navdata_changed = navdata_changed || command.command == BebopCommand::kSpeedChanged ||
                      command.command == BebopCommand::kAttitudeChanged ||
                      command.command == BebopCommand::kAltitudeChanged;
  } else if (command.command == BebopCommand::kVideoEnableChanged) {
    const int64_t state = command.Int(0);
    if (state == 2) {
      log_->warn("Bebop video streaming failed to start");
    } else {
      log_->info("Bebop video streaming {}", state == 0 ? "enabled" : "disabled");
    }
  }
}

void BebopLink::SendFrame(FrameType type, uint8_t buffer, std::span<const uint8_t> payload) {
  std::vector<uint8_t> datagram;
  AppendFrame(datagram, type, buffer, sequences_.Next(buffer), payload);
  SendDatagram(datagram);
}

void BebopLink::SendDatagram(std::span<const uint8_t> datagram) {
  if (!running_ || !handshaken_) return;
  boost::system::error_code error;
  network_socket_.send_to(asio::buffer(datagram.data(), datagram.size()), c2d_, 0,
                          error);  // UDP: never blocks long
  if (error) log_->debug("sending to the Bebop: {}", error.message());
}

void BebopLink::Tick() {
  tick_timer_.expires_after(std::chrono::milliseconds(250));
  tick_timer_.async_wait([this](const boost::system::error_code& error) {
    if (error || !running_) return;
    const Timestamp now = Clock::Now();
    const bool connected = monitor_.CheckSilence();
    // While lost, repeat the handshake so a drone that comes back resumes navdata and video.
    if (!connected && !discovering_ && now - last_discovery_ >= kDiscoveryRetry) Discover();
    if (handshaken_ && now - last_ping_ >= kPingPeriod) {
      last_ping_ = now;
      SendFrame(FrameType::kData, bebop_buffer::kPing, PingPayload(now));
    }
    if (handshaken_ && now - last_report_ >= kReportPeriod) {
      last_report_ = now;
      if (const auto report = depacketizer_.Report(kReporterSsrc)) {
        boost::system::error_code ignored;
        control_socket_.send_to(asio::buffer(FormatReceiverReport(*report)), drone_control_, 0,
                                ignored);
      }
    }
    Tick();
  });
}

void BebopLink::SendPcmd() {
  const bool moving = sticks_[0] != 0 || sticks_[1] != 0;
  const uint32_t milliseconds = static_cast<uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::Now()).count());
  // timestampAndSeqNum: milliseconds in the low 24 bits, a sequence number in the high 8.
  const uint32_t stamp = (milliseconds & 0xffffff) | static_cast<uint32_t>(pcmd_sequence_++) << 24;
  SendFrame(FrameType::kData, bebop_buffer::kCommand,
            EncodeCommand(BebopCommand::kPcmd,
                          {int64_t{moving ? 1 : 0}, int64_t{sticks_[0]}, int64_t{sticks_[1]},
                           int64_t{sticks_[2]}, int64_t{sticks_[3]}, int64_t{stamp}}));
  pcmd_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(settings_.pcmd_period_s)));
  pcmd_timer_.async_wait([this](const boost::system::error_code& error) {
    if (!error && running_) SendPcmd();
  });
}

void BebopLink::SendAcked(BebopCommand command, std::vector<ArgValue> args, ResultHandler done) {
  asio::post(io_, [this, command, args = std::move(args), done = std::move(done)]() mutable {
    if (!running_ || !handshaken_) return done({CommandStatus::kNotConnected, ""});
    acked_.Push(EncodeCommand(command, args), [this, done = std::move(done)](bool acknowledged) {
      done({acknowledged ? CommandStatus::kOk
            : running_   ? CommandStatus::kTimeout
                         : CommandStatus::kNotConnected,
            ""});
    });
  });
}

void BebopLink::Takeoff(ResultHandler done) {
  if (!flight_control_) return done({CommandStatus::kDisabled, ""});
  SendAcked(BebopCommand::kTakeOff, {}, std::move(done));
}

void BebopLink::Land(ResultHandler done) {
  if (!flight_control_) return done({CommandStatus::kDisabled, ""});
  SendAcked(BebopCommand::kLanding, {}, std::move(done));
}

void BebopLink::Emergency(ResultHandler done) {
  if (!flight_control_) return done({CommandStatus::kDisabled, ""});
  asio::post(io_, [this, done = std::move(done)]() mutable {
    if (!running_ || !handshaken_) return done({CommandStatus::kNotConnected, ""});
    emergency_.Push(EncodeCommand(BebopCommand::kEmergency),
                    [done = std::move(done)](bool acknowledged) {
                      done({acknowledged ? CommandStatus::kOk : CommandStatus::kNotConnected, ""});
                    });
  });
}

CommandStatus BebopLink::Rc(double roll, double pitch, double yaw, double climb) {
  if (!flight_control_) return CommandStatus::kDisabled;
  auto stick = [](double v) {
    return static_cast<int8_t>(std::lround(std::clamp(v, -1.0, 1.0) * 100));
  };
  asio::post(io_, [this, sticks = std::array<int8_t, 4>{stick(roll), stick(pitch), stick(yaw),
                                                        stick(climb)}] { sticks_ = sticks; });
  return CommandStatus::kOk;
}

LinkHealth BebopLink::health() const {
  LinkHealth health = monitor_.health();
  std::lock_guard lock(video_stats_mutex_);
  health.datagrams_malformed += video_stats_.malformed;
  health.video_units = video_stats_.units;
  health.video_units_dropped = video_stats_.units_damaged + video_stats_.units_dropped;
  return health;
}

RtpStats BebopLink::video_stats() const {
  std::lock_guard lock(video_stats_mutex_);
  return video_stats_;
}

}  // namespace amaius
