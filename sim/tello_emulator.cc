#include "sim/tello_emulator.h"

#include <fmt/format.h>

#include "drivers/tello/tello_state.h"

namespace amaius {

namespace asio = boost::asio;

namespace {

constexpr size_t kDatagramBytes = 1460;

}  // namespace

TelloEmulator::TelloEmulator(asio::io_context& io, const TelloEmulatorOptions& options)
    : io_(io),
      options_(options),
      command_socket_(io, udp::endpoint(asio::ip::make_address(options.address), static_cast<uint16_t>(options.command_port))),
      video_socket_(io, udp::endpoint(asio::ip::make_address(options.address), 0)),
      state_timer_(io),
      video_timer_(io),
      flight_(EmulatedFlight::Load(options.recording, options.video, options.trajectory, Drone::kTello)),
      faults_(io, options.faults, options.seed) {}

void TelloEmulator::Start() {
  asio::post(io_, [this] {
    running_ = true;
    Receive();
  });
}

void TelloEmulator::Stop() {
  asio::post(io_, [this] {
    running_ = false;
    state_timer_.cancel();
    video_timer_.cancel();
    boost::system::error_code ignored;
    command_socket_.close(ignored);
    video_socket_.close(ignored);
  });
}

TelloEmulatorStats TelloEmulator::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void TelloEmulator::Receive() {
  command_socket_.async_receive_from(asio::buffer(buffer_), sender_, [this](const boost::system::error_code& error, size_t size) {
    if (error || !running_) return;
    Answer(std::string(buffer_.data(), size));
    Receive();
  });
}

void TelloEmulator::Answer(const std::string& command) {
  {
    std::lock_guard lock(stats_mutex_);
    ++stats_.commands;
    if (command == "takeoff" || command == "land" || command == "emergency" || command.rfind("rc ", 0) == 0) {
      stats_.flight_commands.push_back(command);
    }
  }
  auto reply = [&](const std::string& text) {
    boost::system::error_code ignored;
    if (!faults_.Silent()) command_socket_.send_to(asio::buffer(text), sender_, 0, ignored);
  };
  if (command.rfind("rc ", 0) == 0) return;  // never answered
  if (command == "command") {
    controller_ = sender_;
    if (!sdk_mode_) {
      sdk_mode_ = true;
      sdk_start_ = std::chrono::steady_clock::now();
      faults_.StartClock();
      SendState();
    }
    reply("ok");
  } else if (command == "streamon") {
    reply("ok");
    if (!streaming_) {
      streaming_ = true;
      stream_start_ = std::chrono::steady_clock::now();
      next_frame_ = 0;
      SendVideo();
    }
  } else if (command == "streamoff") {
    streaming_ = false;
    video_timer_.cancel();
    reply("ok");
  } else if (command == "battery?") {
    reply(std::to_string(battery_percent_));
  } else if (command == "sdk?") {
    reply("20");
  } else if (command == "takeoff" || command == "land" || command == "emergency") {
    reply("ok");
  } else {
    reply("unknown command: " + command);
  }
}

void TelloEmulator::SendState() {
  const auto now = std::chrono::steady_clock::now();
  const double flight_s = EmulatedFlight::SecondsInto(streaming_, stream_start_);
  const TelemetrySample sample = flight_.SampleAt(flight_s);
  const udp::endpoint state_endpoint(controller_.address(), static_cast<uint16_t>(options_.controller_state_port));
  TelloState state = ToTelloState(sample, TelloVelocityUnit::kDecimetresPerSecond);
  battery_percent_ = state.battery_percent;
  state.mission_pad = -1;
  state.motor_time_s = static_cast<int>(std::chrono::duration<double>(now - sdk_start_).count());
  faults_.Send(command_socket_, state_endpoint, FormatTelloState(state));
  if (faults_.GarbageDue(0.1)) faults_.Send(command_socket_, state_endpoint, "pitch:;;\x01\xff garbage");
  {
    std::lock_guard lock(stats_mutex_);
    ++stats_.state_datagrams;
  }
  state_timer_.expires_at(flight_.NextSendTime(streaming_, stream_start_, flight_s, 0.1));
  state_timer_.async_wait([this](const boost::system::error_code& error) {
    if (!error && running_) SendState();
  });
}

void TelloEmulator::SendVideo() {
  if (!streaming_ || !running_) return;
  const std::vector<std::string>& frames = flight_.frames();
  if (!frames.empty()) {
    const std::string& frame = frames[next_frame_ % frames.size()];
    ++next_frame_;
    const udp::endpoint video_endpoint(controller_.address(), static_cast<uint16_t>(options_.controller_video_port));
    size_t sent = 0;
    for (size_t offset = 0; offset < frame.size(); offset += kDatagramBytes) {
      faults_.Send(video_socket_, video_endpoint, std::string_view(frame).substr(offset, kDatagramBytes));
      ++sent;
    }
    // A frame of a whole number of datagrams ends with an empty-ish short one, as the drone does.
    if (frame.size() % kDatagramBytes == 0) {
      faults_.Send(video_socket_, video_endpoint, std::string_view());
      ++sent;
    }
    std::lock_guard lock(stats_mutex_);
    ++stats_.video_frames;
    stats_.video_datagrams += sent;
  }
  const auto due = stream_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(static_cast<double>(next_frame_) / flight_.fps()));
  video_timer_.expires_at(due);
  video_timer_.async_wait([this](const boost::system::error_code& error) {
    if (!error) SendVideo();
  });
}

}  // namespace amaius
