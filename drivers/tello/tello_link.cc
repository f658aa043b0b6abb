#include "drivers/tello/tello_link.h"

#include <fmt/format.h>

#include <cmath>

namespace amaius {

namespace asio = boost::asio;

TelloLink::TelloLink(asio::io_context& io, const TelloSettings& settings, bool flight_control)
    : io_(io),
      settings_(settings),
      flight_control_(flight_control),
      velocity_unit_(settings.velocity_unit == "cm/s" ? TelloVelocityUnit::kCentimetresPerSecond
                                                      : TelloVelocityUnit::kDecimetresPerSecond),
      log_(ModuleLogger("tello")),
      drone_(asio::ip::make_address(settings.address), static_cast<uint16_t>(settings.command_port)),
      command_socket_(io),
      state_socket_(io),
      video_socket_(io),
      reply_timer_(io),
      tick_timer_(io),
      pace_timer_(io),
      video_buffer_(65536),
      monitor_("Tello at " + settings.address, drone_.address(), settings.lost_after_s, log_) {}

TelloLink::~TelloLink() {
  running_ = false;
  boost::system::error_code ignored;
  command_socket_.close(ignored);
  state_socket_.close(ignored);
  video_socket_.close(ignored);
}

void TelloLink::OpenSockets() {
  const auto any = asio::ip::address_v4::any();
  command_socket_.open(udp::v4());
  command_socket_.bind({any, static_cast<uint16_t>(settings_.local_command_port)});
  state_socket_.open(udp::v4());
  state_socket_.set_option(udp::socket::reuse_address(true));
  state_socket_.bind({any, static_cast<uint16_t>(settings_.state_port)});
  video_socket_.open(udp::v4());
  video_socket_.set_option(udp::socket::reuse_address(true));
  video_socket_.bind({any, static_cast<uint16_t>(settings_.video_port)});
  // Room for a burst of video datagrams while the decoder is busy.
  video_socket_.set_option(asio::socket_base::receive_buffer_size(4 << 20));
}

void TelloLink::Connect() {
  asio::post(io_, [this] {
    if (running_) return;
    try {
      OpenSockets();
    } catch (const boost::system::system_error& e) {
      log_->error("cannot open the Tello sockets (state port {}, video port {}): {}", settings_.state_port,
                  settings_.video_port, e.what());
      return;
    }
    running_ = true;
    ReceiveCommandReply();
    ReceiveState();
    ReceiveVideo();
    Send("command", [](const CommandResult&) {});
    Send("streamon", [](const CommandResult&) {});
    last_handshake_ = Clock::Now();
    Tick();
  });
}

void TelloLink::Disconnect() {
  asio::post(io_, [this] {
    running_ = false;
    boost::system::error_code ignored;
    reply_timer_.cancel();
    tick_timer_.cancel();
    pace_timer_.cancel();
    command_socket_.close(ignored);
    state_socket_.close(ignored);
    video_socket_.close(ignored);
    while (!queue_.empty()) Finish(CommandStatus::kNotConnected, "");
    monitor_.Disconnected();
  });
}

void TelloLink::ReceiveCommandReply() {
  Listen(command_socket_, command_buffer_, command_sender_, [this](size_t size) {
    std::string reply(command_buffer_.data(), size);
    while (!reply.empty() && (reply.back() == '\r' || reply.back() == '\n')) reply.pop_back();
    if (!in_flight_) return;
    const bool refused = reply.rfind("error", 0) == 0 || reply.rfind("unknown command", 0) == 0;
    Finish(refused ? CommandStatus::kRefused : CommandStatus::kOk, reply);
  });
}

void TelloLink::ReceiveState() {
  Listen(state_socket_, state_buffer_, state_sender_, [this](size_t size) {
    const Timestamp arrival = Clock::Now();
    const TelloParseResult parsed = ParseTelloState({state_buffer_.data(), size});
    if (!parsed.state) {
      monitor_.CountMalformed();
    } else if (telemetry_handler_) {
      telemetry_handler_(ToTelemetry(*parsed.state, arrival, velocity_unit_));
    }
  });
}

void TelloLink::ReceiveVideo() {
  Listen(video_socket_, video_buffer_, video_sender_, [this](size_t size) {
    if (frame_.empty()) frame_arrival_ = Clock::Now();
    if (frame_.size() + size > kMaxFrameBytes) {
      frame_.clear();  // no end in sight: not a Tello frame
      monitor_.CountVideoUnit(false);
      return;
    }
    frame_.insert(frame_.end(), video_buffer_.begin(), video_buffer_.begin() + static_cast<long>(size));
    if (size < kDatagramBytes) {
      if (video_handler_) video_handler_(frame_, frame_arrival_);
      frame_.clear();
      monitor_.CountVideoUnit(true);
    }
  });
}

void TelloLink::Send(const std::string& command, ResultHandler done) {
  asio::post(io_, [this, command, done = std::move(done)]() mutable {
    if (!running_) {
      done({CommandStatus::kNotConnected, ""});
      return;
    }
    queue_.push_back({command, std::move(done), 0});
    if (!in_flight_ && !pacing_) SendFront();
  });
}

void TelloLink::SendFront() {
  if (queue_.empty() || !running_) return;
  // The SDK wants at least 100 ms between commands.
  const Timestamp due = last_command_ + std::chrono::milliseconds(100);
  if (Clock::Now() < due) {
    pacing_ = true;  // held back: nothing may jump ahead, and no reply can be its answer yet
    pace_timer_.expires_after(due - Clock::Now());
    pace_timer_.async_wait([this](const boost::system::error_code& error) {
      pacing_ = false;
      if (!error) SendFront();
    });
    return;
  }
  Pending& pending = queue_.front();
  ++pending.attempts;
  in_flight_ = true;
  last_command_ = Clock::Now();
  boost::system::error_code error;
  command_socket_.send_to(asio::buffer(pending.command), drone_, 0, error);  // UDP: never blocks long
  if (error) log_->warn("sending '{}' to {}: {}", pending.command, drone_.address().to_string(), error.message());
  ArmReplyTimer();
}

void TelloLink::ArmReplyTimer() {
  reply_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(settings_.reply_timeout_s)));
  reply_timer_.async_wait([this](const boost::system::error_code& error) {
    if (error || !in_flight_ || queue_.empty()) return;
    if (queue_.front().attempts <= settings_.retries) {
      SendFront();
    } else {
      log_->warn("'{}': no answer from the Tello after {} tries", queue_.front().command, queue_.front().attempts);
      Finish(CommandStatus::kTimeout, "");
    }
  });
}

void TelloLink::Finish(CommandStatus status, const std::string& reply) {
  reply_timer_.cancel();
  in_flight_ = false;
  if (queue_.empty()) return;
  Pending done = std::move(queue_.front());
  queue_.pop_front();
  if (done.done) done.done({status, reply});
  SendFront();
}

void TelloLink::Tick() {
  tick_timer_.expires_after(std::chrono::milliseconds(250));
  tick_timer_.async_wait([this](const boost::system::error_code& error) {
    if (error || !running_) return;
    const Timestamp now = Clock::Now();
    const bool connected = monitor_.CheckSilence();
    // While lost, repeat the handshake so the drone resumes state and video when it returns.
    if (!connected && queue_.empty() && ToSeconds(now - last_handshake_) >= settings_.lost_after_s) {
      last_handshake_ = now;
      Send("command", [](const CommandResult&) {});
      Send("streamon", [](const CommandResult&) {});
    }
    if (connected && queue_.empty() && ToSeconds(now - last_command_) >= settings_.keepalive_s) {
      Send("battery?", [](const CommandResult&) {});
    }
    Tick();
  });
}

void TelloLink::Takeoff(ResultHandler done) {
  if (!flight_control_) return done({CommandStatus::kDisabled, ""});
  Send("takeoff", std::move(done));
}

void TelloLink::Land(ResultHandler done) {
  if (!flight_control_) return done({CommandStatus::kDisabled, ""});
  Send("land", std::move(done));
}

void TelloLink::Emergency(ResultHandler done) {
  if (!flight_control_) return done({CommandStatus::kDisabled, ""});
  // Motors off now: ahead of anything queued.
  asio::post(io_, [this, done = std::move(done)]() mutable {
    boost::system::error_code error;
    command_socket_.send_to(asio::buffer(std::string("emergency")), drone_, 0, error);
    done({error ? CommandStatus::kNotConnected : CommandStatus::kOk, ""});
  });
}

CommandStatus TelloLink::Rc(double roll, double pitch, double yaw, double climb) {
  if (!flight_control_) return CommandStatus::kDisabled;
  auto stick = [](double v) { return static_cast<int>(std::lround(std::clamp(v, -1.0, 1.0) * 100)); };
  const std::string command = fmt::format("rc {} {} {} {}", stick(roll), stick(pitch), stick(climb), stick(yaw));
  asio::post(io_, [this, command] {
    boost::system::error_code error;
    if (running_) command_socket_.send_to(asio::buffer(command), drone_, 0, error);
  });
  return CommandStatus::kOk;
}

LinkHealth TelloLink::health() const { return monitor_.health(); }

}  // namespace amaius
