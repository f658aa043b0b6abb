#include "sim/fault_injector.h"

namespace amaius {

namespace asio = boost::asio;

FaultInjector::FaultInjector(asio::io_context& io, const EmulatorFaults& faults, uint64_t seed)
    : io_(io), faults_(faults), rng_(seed) {}

FaultInjector::~FaultInjector() { *alive_ = false; }

void FaultInjector::StartClock() {
  if (clock_started_) return;
  clock_started_ = true;
  start_ = std::chrono::steady_clock::now();
}

bool FaultInjector::Silent() const {
  if (faults_.silent_from_s < 0 || !clock_started_) return false;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return t >= faults_.silent_from_s && t < faults_.silent_from_s + faults_.silent_for_s;
}

bool FaultInjector::GarbageDue(double period_s) {
  return std::uniform_real_distribution<double>(0, 1)(rng_) < faults_.malformed_per_s * period_s;
}

void FaultInjector::Send(udp::socket& socket, const udp::endpoint& to,
                         std::span<const uint8_t> bytes) {
  Send(socket, to, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void FaultInjector::Send(udp::socket& socket, const udp::endpoint& to, std::string_view bytes) {
  if (Silent()) return;
  std::uniform_real_distribution<double> percent(0, 100);
  if (percent(rng_) < faults_.loss_percent) return;
  const int copies = percent(rng_) < faults_.duplicate_percent ? 2 : 1;
  const bool hold = !held_ && percent(rng_) < faults_.reorder_percent;
  for (int i = 0; i < copies; ++i) {
    if (hold && i == 0) {
      held_ = std::make_unique<Held>(Held{&socket, to, std::string(bytes)});
      continue;
    }
    Emit(socket, to, std::string(bytes));
  }
  if (held_ && !hold) {  // the held datagram goes after this one
    const std::unique_ptr<Held> late = std::move(held_);
    Emit(*late->socket, late->to, late->bytes);
  }
}

void FaultInjector::Emit(udp::socket& socket, const udp::endpoint& to, const std::string& bytes) {
  if (faults_.extra_delay_ms <= 0) {
    boost::system::error_code ignored;
    socket.send_to(asio::buffer(bytes), to, 0, ignored);
    return;
  }
  auto timer = std::make_shared<asio::steady_timer>(io_);
  timer->expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double, std::milli>(faults_.extra_delay_ms)));
  timer->async_wait([timer, alive = std::weak_ptr<bool>(alive_), &socket, to,
                     bytes](const boost::system::error_code& error) {
    const auto still = alive.lock();
    if (error || !still || !*still) return;
    boost::system::error_code ignored;
    socket.send_to(asio::buffer(bytes), to, 0, ignored);
  });
}

}  // namespace amaius
