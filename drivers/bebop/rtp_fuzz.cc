// libFuzzer target: the input is cut into RTP packets at the lengths its first bytes give; no
// packet sequence makes the depacketiser read out of bounds or grow a unit past its limit. The
// whole input is also read as RTCP: a receiver report found formats back to the same report.
#include <cstdint>
#include <cstdlib>

#include "drivers/bebop/rtp.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  amaius::RtpDepacketizer depacketizer([](std::span<const uint8_t> unit, amaius::Timestamp) {
    if (unit.size() > amaius::RtpDepacketizer::kMaxUnitBytes || unit.size() < 5) std::abort();
  });
  size_t at = 0;
  while (at + 2 <= size) {
    const size_t length = (static_cast<size_t>(data[at]) << 8 | data[at + 1]) % 2048;
    at += 2;
    const size_t take = std::min(length, size - at);
    depacketizer.Feed({data + at, take}, amaius::Timestamp{0});
    at += take;
  }
  if (const auto report = amaius::ParseReceiverReport({data, size})) {
    const auto again = amaius::ParseReceiverReport(amaius::FormatReceiverReport(*report));
    if (!again || again->cumulative_lost != report->cumulative_lost ||
        again->jitter != report->jitter)
      std::abort();
  }
  depacketizer.Report(1);
  const amaius::RtpStats& stats = depacketizer.stats();
  if (stats.units + stats.units_dropped > stats.packets) std::abort();
  return 0;
}
