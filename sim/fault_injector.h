// What the emulators do to the datagrams they send, to test links against a bad radio: loss,
// duplication, reordering, extra delay, a silent gap, and garbage at a rate.
#pragma once

#include <chrono>
#include <memory>
#include <random>
#include <span>
#include <string>

#include "drivers/asio.h"

namespace amaius {

struct EmulatorFaults {
  double loss_percent = 0;       // of the datagrams sent
  double duplicate_percent = 0;  // sent twice
  double reorder_percent = 0;    // held back and sent after the next datagram
  double extra_delay_ms = 0;     // added to every datagram
  double malformed_per_s = 0;    // garbage datagrams from the drone's address
  double silent_from_s = -1;     // send nothing from this time (since the controller connected) ...
  double silent_for_s = 0;       // ... for this long
};

class FaultInjector {
 public:
  using udp = boost::asio::ip::udp;
  FaultInjector(boost::asio::io_context& io, const EmulatorFaults& faults, uint64_t seed);
  ~FaultInjector();

  // The silent gap is timed from the first call.
  void StartClock();
  bool Silent() const;
  // Sends one datagram through the faults.
  void Send(udp::socket& socket, const udp::endpoint& to, std::span<const uint8_t> bytes);
  void Send(udp::socket& socket, const udp::endpoint& to, std::string_view bytes);
  // Whether a garbage datagram is due, for a caller that asks every period_s.
  bool GarbageDue(double period_s);

 private:
  struct Held {
    udp::socket* socket = nullptr;
    udp::endpoint to;
    std::string bytes;
  };
  void Emit(udp::socket& socket, const udp::endpoint& to, const std::string& bytes);

  boost::asio::io_context& io_;
  EmulatorFaults faults_;
  std::mt19937_64 rng_;
  bool clock_started_ = false;
  std::chrono::steady_clock::time_point start_;
  std::unique_ptr<Held> held_;                                  // waiting to be sent out of order
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);  // delayed sends check it
};

}  // namespace amaius
