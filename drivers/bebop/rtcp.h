// RTCP receiver reports (RFC 3550 section 6.4.2) that tell the Bebop's ARStream2 sender how its
// video arrives: one report block per packet, for the one source it streams.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace amaius {

struct ReceptionReport {
  uint32_t reporter_ssrc = 0;
  uint32_t source_ssrc = 0;
  uint8_t fraction_lost = 0;    // since the previous report, in 1/256
  int32_t cumulative_lost = 0;  // 24-bit signed on the wire
  uint32_t extended_highest_sequence = 0;
  uint32_t jitter = 0;              // interarrival jitter in timestamp units (90 kHz)
  uint32_t last_sender_report = 0;  // 0: no sender report received
  uint32_t delay_since_last_sender_report = 0;
};

std::vector<uint8_t> FormatReceiverReport(const ReceptionReport& report);
// The first report block of the first receiver report in a (compound) RTCP datagram.
std::optional<ReceptionReport> ParseReceiverReport(std::span<const uint8_t> datagram);

}  // namespace amaius
