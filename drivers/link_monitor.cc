#include "drivers/link_monitor.h"

namespace amaius {

LinkMonitor::LinkMonitor(std::string drone, boost::asio::ip::address address, double lost_after_s,
                         std::shared_ptr<spdlog::logger> log)
    : drone_(std::move(drone)),
      address_(std::move(address)),
      lost_after_s_(lost_after_s),
      log_(std::move(log)) {}

bool LinkMonitor::Accept(const boost::asio::ip::address& sender) {
  std::lock_guard lock(mutex_);
  if (sender != address_) {
    ++health_.datagrams_foreign;
    return false;
  }
  last_packet_ = Clock::Now();
  ++health_.datagrams_received;
  if (!health_.connected) {
    if (health_.datagrams_received > 1) ++health_.reconnects;
    health_.connected = true;
    log_->info("{} connected", drone_);
  }
  return true;
}

void LinkMonitor::CountMalformed() {
  std::lock_guard lock(mutex_);
  ++health_.datagrams_malformed;
}

void LinkMonitor::CountVideoUnit(bool delivered) {
  std::lock_guard lock(mutex_);
  ++(delivered ? health_.video_units : health_.video_units_dropped);
}

bool LinkMonitor::CheckSilence() {
  std::lock_guard lock(mutex_);
  const double silent_s = ToSeconds(Clock::Now() - last_packet_);
  if (health_.connected && silent_s > lost_after_s_) {
    health_.connected = false;
    log_->warn("{} silent for {:.1f} s: link lost, reconnecting", drone_, silent_s);
  }
  return health_.connected;
}

void LinkMonitor::Disconnected() {
  std::lock_guard lock(mutex_);
  health_.connected = false;
}

LinkHealth LinkMonitor::health() const {
  std::lock_guard lock(mutex_);
  LinkHealth health = health_;
  health.last_packet_age_s =
      health.datagrams_received == 0 ? -1.0 : ToSeconds(Clock::Now() - last_packet_);
  return health;
}

}  // namespace amaius
