#include "drivers/bebop/rtcp.h"

#include <algorithm>

namespace amaius {
namespace {

constexpr uint8_t kReceiverReport = 201;

void Put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

uint32_t Get32(const uint8_t* in) {
  return static_cast<uint32_t>(in[0]) << 24 | static_cast<uint32_t>(in[1]) << 16 |
         static_cast<uint32_t>(in[2]) << 8 | in[3];
}

}  // namespace

std::vector<uint8_t> FormatReceiverReport(const ReceptionReport& report) {
  std::vector<uint8_t> out = {0x81, kReceiverReport, 0, 7};  // version 2, one block, 8 words
  Put32(out, report.reporter_ssrc);
  Put32(out, report.source_ssrc);
  const int32_t lost = std::clamp(report.cumulative_lost, -0x800000, 0x7fffff);
  Put32(out, static_cast<uint32_t>(report.fraction_lost) << 24 |
                 (static_cast<uint32_t>(lost) & 0xffffff));
  Put32(out, report.extended_highest_sequence);
  Put32(out, report.jitter);
  Put32(out, report.last_sender_report);
  Put32(out, report.delay_since_last_sender_report);
  return out;
}

std::optional<ReceptionReport> ParseReceiverReport(std::span<const uint8_t> datagram) {
  size_t at = 0;
  while (at + 4 <= datagram.size()) {
    const uint8_t* header = datagram.data() + at;
    if ((header[0] >> 6) != 2) return std::nullopt;
    const size_t bytes = 4 * (static_cast<size_t>(header[2] << 8 | header[3]) + 1);
    if (at + bytes > datagram.size()) return std::nullopt;
    if (header[1] == kReceiverReport && (header[0] & 0x1f) >= 1 && bytes >= 32) {
      ReceptionReport report;
      report.reporter_ssrc = Get32(header + 4);
      report.source_ssrc = Get32(header + 8);
      const uint32_t loss = Get32(header + 12);
      report.fraction_lost = static_cast<uint8_t>(loss >> 24);
      const uint32_t lost24 = loss & 0xffffff;
      report.cumulative_lost = static_cast<int32_t>((lost24 ^ 0x800000u) - 0x800000u);
      report.extended_highest_sequence = Get32(header + 16);
      report.jitter = Get32(header + 20);
      report.last_sender_report = Get32(header + 24);
      report.delay_since_last_sender_report = Get32(header + 28);
      return report;
    }
    at += bytes;
  }
  return std::nullopt;
}

}  // namespace amaius
