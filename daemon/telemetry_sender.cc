#include "daemon/telemetry_sender.h"

#include <fmt/format.h>

#include <cmath>

#include "core/flat_json.h"

namespace amaius {

namespace asio = boost::asio;
using udp = asio::ip::udp;

double HeadingRad(const Eigen::Isometry3d& world_from_cam) {
  const Eigen::Vector3d forward = world_from_cam.linear().col(2);
  return std::atan2(forward.y(), forward.x());
}

std::string TelemetryDatagram(const TelemetryReport& r, uint64_t seq) {
  std::string datagram = fmt::format(
      R"({{"v": 1, "seq": {}, "t_s": {:.3f}, "position_m": [{:.3f}, {:.3f}, {:.3f}], "yaw_rad": {:.4f}, "tracking": {}, )"
      R"("link": {{"connected": {}, "age_s": {:.2f}, "datagrams": {}, "malformed": {}, "foreign": {}, "video_units": {}, "video_dropped": {}}}, )"
      R"("battery_percent": {:.0f}, "objects": {}, "passages": {}, "frames_tracked": {}}})",
      seq, r.t_s, r.position_m.x(), r.position_m.y(), r.position_m.z(), r.yaw_rad,
      JsonString(r.tracking, 32), r.link.connected, r.link.last_packet_age_s,
      r.link.datagrams_received, r.link.datagrams_malformed, r.link.datagrams_foreign,
      r.link.video_units, r.link.video_units_dropped, r.battery_percent, r.objects, r.passages,
      r.frames_tracked);
  return datagram.size() <= TelemetrySender::kMaxDatagramBytes ? datagram : std::string();
}

TelemetrySender::TelemetrySender(asio::io_context& io, const std::vector<std::string>& destinations,
                                 double rate_hz, std::function<TelemetryReport()> report)
    : socket_(io, udp::endpoint(udp::v4(), 0)),
      timer_(io),
      period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(1.0 / rate_hz))),
      report_(std::move(report)) {
  for (const std::string& destination : destinations) {
    const size_t colon = destination.rfind(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no port");
      const int port = std::stoi(destination.substr(colon + 1));
      if (port < 1 || port > 65535) throw std::invalid_argument("port out of range");
      destinations_.emplace_back(asio::ip::make_address(destination.substr(0, colon)),
                                 static_cast<uint16_t>(port));
    } catch (const std::exception&) {
      throw std::runtime_error("server.telemetry_to: '" + destination + "' is not IP:PORT");
    }
  }
}

void TelemetrySender::Start() {
  asio::post(socket_.get_executor(), [this] {
    running_ = true;
    Tick();
  });
}

void TelemetrySender::Stop() {
  asio::post(socket_.get_executor(), [this] {
    running_ = false;
    timer_.cancel();
  });
}

void TelemetrySender::Tick() {
  if (!running_) return;
  const std::string datagram = TelemetryDatagram(report_(), ++seq_);
  for (const udp::endpoint& to : destinations_) {
    boost::system::error_code ignored;  // a client that is not there is no error
    if (!datagram.empty()) socket_.send_to(asio::buffer(datagram), to, 0, ignored);
  }
  timer_.expires_after(period_);
  timer_.async_wait([this](const boost::system::error_code& error) {
    if (!error) Tick();
  });
}

}  // namespace amaius
