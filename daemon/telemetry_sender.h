// UDP telemetry for lightweight clients (docs/protocol.md): one compact JSON datagram of at most
// kMaxDatagramBytes at a set rate to each configured address, with the pose, link health,
// battery, tracking state and counts. Runs on the survey's io_context.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "drivers/asio.h"
#include "drivers/drone_link.h"

namespace amaius {

struct TelemetryReport {
  double t_s = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0;
  std::string tracking;
  LinkHealth link;
  double battery_percent = -1;
  size_t objects = 0, passages = 0;
  int64_t frames_tracked = 0;
};

// The camera's heading in the world: the optical axis's direction about z.
double HeadingRad(const Eigen::Isometry3d& world_from_cam);

// The datagram for one report; seq counts datagrams.
std::string TelemetryDatagram(const TelemetryReport& report, uint64_t seq);

class TelemetrySender {
 public:
  // Throws std::runtime_error for an address that is not HOST:PORT.
  TelemetrySender(boost::asio::io_context& io, const std::vector<std::string>& destinations,
                  double rate_hz, std::function<TelemetryReport()> report);
  void Start();
  void Stop();
  uint64_t sent() const { return seq_; }

  static constexpr size_t kMaxDatagramBytes = 1200;

 private:
  void Tick();

  boost::asio::ip::udp::socket socket_;
  boost::asio::steady_timer timer_;
  std::vector<boost::asio::ip::udp::endpoint> destinations_;
  std::chrono::steady_clock::duration period_;
  std::function<TelemetryReport()> report_;
  uint64_t seq_ = 0;
  bool running_ = false;
};

}  // namespace amaius
