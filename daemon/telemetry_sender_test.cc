// UDP telemetry: datagrams at the set rate to every destination, within the size limit, and
// bad destinations refused.
#include "daemon/telemetry_sender.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/flat_json.h"

namespace amaius {
namespace {

namespace asio = boost::asio;
using udp = asio::ip::udp;

TEST(TelemetrySender, SendsCompactDatagramsToEachDestination) {
  asio::io_context io;
  udp::socket a(io, {asio::ip::make_address("127.0.0.1"), 0}),
      b(io, {asio::ip::make_address("127.0.0.1"), 0});
  const std::vector<std::string> to = {fmt::format("127.0.0.1:{}", a.local_endpoint().port()),
                                       fmt::format("127.0.0.1:{}", b.local_endpoint().port())};
  TelemetrySender sender(io, to, 50, [] {
    TelemetryReport report;
    report.t_s = 12.5;
    report.position_m = {1, 2, 1.2};
    report.tracking = "tracking";
    report.link.connected = true;
    report.battery_percent = 87;
    report.objects = 4;
    return report;
  });
  sender.Start();
  io.run_for(std::chrono::milliseconds(300));
  EXPECT_GE(sender.sent(), 5u);
  for (udp::socket* socket : {&a, &b}) {
    ASSERT_GT(socket->available(), 0u);
    std::array<char, 2048> datagram{};
    const size_t size = socket->receive(asio::buffer(datagram));
    EXPECT_LE(size, TelemetrySender::kMaxDatagramBytes);
    const std::string text(datagram.data(), size);
    EXPECT_NE(text.find(R"("seq": 1,)"), std::string::npos) << text;
    EXPECT_NE(text.find(R"("position_m": [1.000, 2.000, 1.200])"), std::string::npos) << text;
    EXPECT_NE(text.find(R"("battery_percent": 87)"), std::string::npos) << text;
    EXPECT_NE(text.find(R"("objects": 4)"), std::string::npos) << text;
  }
  // Even the longest report fits: a tracking state is cut, counters are bounded numbers.
  TelemetryReport worst;
  worst.tracking = std::string(5000, 'x');
  worst.link.datagrams_received = ~0ull;
  EXPECT_LE(TelemetryDatagram(worst, ~0ull).size(), TelemetrySender::kMaxDatagramBytes);
  EXPECT_FALSE(TelemetryDatagram(worst, 1).empty());
}

TEST(TelemetrySender, RefusesAddressesThatAreNotIpAndPort) {
  asio::io_context io;
  const auto report = [] { return TelemetryReport{}; };
  EXPECT_THROW(TelemetrySender(io, {"127.0.0.1"}, 5, report), std::runtime_error);
  EXPECT_THROW(TelemetrySender(io, {"127.0.0.1:99999"}, 5, report), std::runtime_error);
  EXPECT_THROW(TelemetrySender(io, {"nowhere:7421"}, 5, report), std::runtime_error);
}

}  // namespace
}  // namespace amaius
