// RTP carrying H.264 (RFC 3550, RFC 6184) as the Bebop 2's ARStream2 sends it: version 2,
// payload type 96, a 90 kHz clock, the marker bit on the last packet of an access unit, NAL
// units as single packets, STAP-A (24) aggregates or FU-A (28) fragments.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "core/time.h"
#include "drivers/bebop/rtcp.h"

namespace amaius {

struct RtpStats {
  uint64_t packets = 0;
  uint64_t malformed = 0;      // bad header, bad aggregate, unsupported packetisation
  uint64_t reordered = 0;      // arrived early and were put back in order
  uint64_t lost = 0;           // never arrived within the reordering window
  uint64_t late = 0;           // behind what was already taken (duplicates, very late): dropped
  uint64_t units = 0;          // whole access units delivered
  uint64_t units_damaged = 0;  // delivered with what arrived of them after a loss
  uint64_t units_dropped = 0;  // nothing of them could be used
};

struct RtpPacket;

// Rebuilds Annex-B access units from RTP packets. Packets that arrive out of order are held (up
// to kReorderWindow) and put back in sequence; a packet still missing then is lost. A unit hit by
// a loss is delivered with what arrived of it (its whole NAL units and the part of a fragmented
// one before the gap), so that the decoder conceals and carries on: no waiting for an IDR, which
// the Bebop may never send (intra refresh).
class RtpDepacketizer {
 public:
  using UnitHandler =
      std::function<void(std::span<const uint8_t> annex_b, Timestamp first_arrival)>;
  explicit RtpDepacketizer(UnitHandler handler) : handler_(std::move(handler)) {}

  void Feed(std::span<const uint8_t> packet, Timestamp arrival);
  const RtpStats& stats() const { return stats_; }
  // A receiver report on what arrived since the previous one; empty before the first packet.
  std::optional<ReceptionReport> Report(uint32_t reporter_ssrc);

  static constexpr size_t kMaxUnitBytes = 4 << 20;
  static constexpr size_t kReorderWindow = 8;  // packets held while one is missing

 private:
  struct Held {
    uint16_t sequence;
    std::vector<uint8_t> bytes;
    Timestamp arrival;
  };
  void Account(const RtpPacket& packet, Timestamp arrival);
  void Take(std::span<const uint8_t> packet, Timestamp arrival, bool after_gap);
  void TakeHeldInOrder();
  void AppendNal(std::span<const uint8_t> nal);
  void EndUnit();

  UnitHandler handler_;
  RtpStats stats_;
  std::vector<Held> held_;  // early packets, waiting for the one before them
  std::vector<uint8_t> unit_;
  Timestamp unit_arrival_{0};
  uint32_t unit_timestamp_ = 0;
  bool in_unit_ = false;
  bool damaged_ = false;
  bool in_fragment_ = false;  // an FU-A run has started and not ended
  bool have_sequence_ = false;
  uint16_t next_sequence_ = 0;
  // Reception statistics for the receiver reports (RFC 3550 appendix A.3 and A.8).
  bool have_source_ = false;
  uint32_t source_ssrc_ = 0;
  uint32_t base_sequence_ = 0, max_sequence_ = 0, cycles_ = 0;
  uint64_t received_ = 0, expected_prior_ = 0, received_prior_ = 0;
  double transit_ = 0, jitter_ = 0;
};

// Cuts an Annex-B access unit into RTP packets of at most max_packet_bytes: small NAL units
// aggregated into STAP-A, large ones fragmented into FU-A, the marker on the last packet.
// sequence is advanced by the packets made.
std::vector<std::vector<uint8_t>> PacketizeAccessUnit(std::span<const uint8_t> annex_b,
                                                      uint32_t timestamp, uint32_t ssrc,
                                                      uint16_t& sequence, size_t max_packet_bytes);

// The NAL units of an Annex-B stream (start codes removed).
std::vector<std::span<const uint8_t>> SplitAnnexB(std::span<const uint8_t> annex_b);

constexpr size_t kRtpHeaderBytes = 12;
constexpr uint8_t kRtpPayloadTypeH264 = 96;

}  // namespace amaius
