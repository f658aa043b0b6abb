// The health of one drone link as its datagrams arrive: datagrams from the drone counted, from
// anywhere else dropped and counted, connected from the first datagram, lost after a silence.
// The link's io thread writes; health() may be read from any thread.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "core/logging.h"
#include "drivers/asio.h"
#include "drivers/drone_link.h"

namespace amaius {

class LinkMonitor {
 public:
  // drone names it in the log ("Tello at 192.168.10.1").
  LinkMonitor(std::string drone, boost::asio::ip::address address, double lost_after_s,
              std::shared_ptr<spdlog::logger> log);

  // Counts a datagram: true when it came from the drone, false (counted foreign) otherwise.
  bool Accept(const boost::asio::ip::address& sender);
  void CountMalformed();
  void CountVideoUnit(bool delivered);
  // Marks the link lost once silent for lost_after_s; returns whether it is connected.
  bool CheckSilence();
  void Disconnected();
  LinkHealth health() const;

 private:
  std::string drone_;
  boost::asio::ip::address address_;
  double lost_after_s_;
  std::shared_ptr<spdlog::logger> log_;
  mutable std::mutex mutex_;
  LinkHealth health_;
  Timestamp last_packet_{0};
};

}  // namespace amaius
