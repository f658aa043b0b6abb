#include <algorithm>
#include <cmath>

#include "drivers/bebop/rtp.h"

namespace amaius {
namespace {

constexpr uint8_t kStapA = 24;
constexpr uint8_t kFuA = 28;
constexpr uint8_t kStartCode[] = {0, 0, 0, 1};
// A jump further ahead than this is a new stream (the sender restarted), not a reordering.
constexpr uint16_t kMaxJump = 1000;

}  // namespace

// One packet's header fields and payload.
struct RtpPacket {
  uint16_t sequence = 0;
  uint32_t timestamp = 0;
  bool marker = false;
  uint32_t ssrc = 0;
  std::span<const uint8_t> payload;
};

namespace {

// The header checked and the payload located; false for anything that is not RTP version 2
// with a payload inside the packet.
bool ParseRtp(std::span<const uint8_t> packet, RtpPacket& out) {
  if (packet.size() < kRtpHeaderBytes || (packet[0] >> 6) != 2) return false;
  const bool padding = packet[0] & 0x20, extension = packet[0] & 0x10;
  size_t begin = kRtpHeaderBytes + 4 * static_cast<size_t>(packet[0] & 0x0f);
  size_t end = packet.size();
  if (extension) {
    if (end < begin + 4) return false;
    begin += 4 + 4 * static_cast<size_t>(packet[begin + 2] << 8 | packet[begin + 3]);
  }
  if (padding) {
    const size_t pad = packet[end - 1];
    end = pad <= end ? end - pad : 0;
  }
  if (begin >= end) return false;
  out.marker = packet[1] & 0x80;
  out.sequence = static_cast<uint16_t>(packet[2] << 8 | packet[3]);
  out.timestamp = static_cast<uint32_t>(packet[4]) << 24 | static_cast<uint32_t>(packet[5]) << 16 |
                  static_cast<uint32_t>(packet[6]) << 8 | packet[7];
  out.payload = packet.subspan(begin, end - begin);
  out.ssrc = static_cast<uint32_t>(packet[8]) << 24 | static_cast<uint32_t>(packet[9]) << 16 |
             static_cast<uint32_t>(packet[10]) << 8 | packet[11];
  return true;
}

}  // namespace

void RtpDepacketizer::Feed(std::span<const uint8_t> packet, Timestamp arrival) {
  ++stats_.packets;
  RtpPacket parsed;
  if (!ParseRtp(packet, parsed)) {
    ++stats_.malformed;
    return;
  }
  Account(parsed, arrival);
  const uint16_t ahead = static_cast<uint16_t>(parsed.sequence - next_sequence_);
  if (have_sequence_ && ahead != 0) {
    if (ahead >= 0x8000 && 0x10000 - ahead <= kMaxJump) {
      ++stats_.late;  // behind what was taken: a duplicate, or later than the window
      return;
    }
    if (ahead > kMaxJump) {  // the sender restarted: what was held belongs to the old stream
      held_.clear();
      Take(packet, arrival, true);
      return;
    }
  } else {
    Take(packet, arrival, false);
    TakeHeldInOrder();
    return;
  }
  // Early: hold it until the packets before it arrive or the window fills.
  const bool duplicate = std::any_of(held_.begin(), held_.end(),
                                     [&](const Held& h) { return h.sequence == parsed.sequence; });
  if (duplicate) {
    ++stats_.late;
    return;
  }
  held_.push_back({parsed.sequence, std::vector<uint8_t>(packet.begin(), packet.end()), arrival});
  if (held_.size() > kReorderWindow) {
    // The missing packets are lost: go on from the earliest one held.
    const auto earliest =
        std::min_element(held_.begin(), held_.end(), [&](const Held& a, const Held& b) {
          return static_cast<uint16_t>(a.sequence - next_sequence_) <
                 static_cast<uint16_t>(b.sequence - next_sequence_);
        });
    stats_.lost += static_cast<uint16_t>(earliest->sequence - next_sequence_);
    Held next = std::move(*earliest);
    held_.erase(earliest);
    Take(next.bytes, next.arrival, true);
    TakeHeldInOrder();
  }
}

void RtpDepacketizer::Account(const RtpPacket& packet, Timestamp arrival) {
  if (!have_source_ || packet.ssrc != source_ssrc_) {  // a new source starts the counts again
    have_source_ = true;
    source_ssrc_ = packet.ssrc;
    base_sequence_ = max_sequence_ = packet.sequence;
    cycles_ = 0;
    received_ = expected_prior_ = received_prior_ = 0;
    jitter_ = 0;
    transit_ = ToSeconds(arrival) * 90000.0 - packet.timestamp;
  }
  ++received_;
  const uint16_t delta = static_cast<uint16_t>(packet.sequence - max_sequence_);
  if (delta < 0x8000) {
    if (packet.sequence < max_sequence_) cycles_ += 0x10000;
    max_sequence_ = packet.sequence;
  }
  const double transit = ToSeconds(arrival) * 90000.0 - packet.timestamp;
  jitter_ += (std::abs(transit - transit_) - jitter_) / 16.0;
  transit_ = transit;
}

std::optional<ReceptionReport> RtpDepacketizer::Report(uint32_t reporter_ssrc) {
  if (!have_source_) return std::nullopt;
  ReceptionReport report;
  report.reporter_ssrc = reporter_ssrc;
  report.source_ssrc = source_ssrc_;
  report.extended_highest_sequence = cycles_ + max_sequence_;
  const uint64_t expected = report.extended_highest_sequence - base_sequence_ + 1;
  report.cumulative_lost =
      static_cast<int32_t>(static_cast<int64_t>(expected) - static_cast<int64_t>(received_));
  const int64_t expected_interval = static_cast<int64_t>(expected - expected_prior_);
  const int64_t lost_interval =
      expected_interval - static_cast<int64_t>(received_ - received_prior_);
  expected_prior_ = expected;
  received_prior_ = received_;
  report.fraction_lost =
      expected_interval == 0 || lost_interval <= 0
          ? 0
          : static_cast<uint8_t>(std::min<int64_t>(255, (lost_interval << 8) / expected_interval));
  report.jitter = static_cast<uint32_t>(jitter_);
  return report;
}

void RtpDepacketizer::TakeHeldInOrder() {
  while (true) {
    const auto it = std::find_if(held_.begin(), held_.end(),
                                 [&](const Held& h) { return h.sequence == next_sequence_; });
    if (it == held_.end()) return;
    Held next = std::move(*it);
    held_.erase(it);
    ++stats_.reordered;
    Take(next.bytes, next.arrival, false);
  }
}

void RtpDepacketizer::Take(std::span<const uint8_t> packet, Timestamp arrival, bool after_gap) {
  RtpPacket parsed;
  ParseRtp(packet, parsed);  // checked on arrival
  have_sequence_ = true;
  next_sequence_ = static_cast<uint16_t>(parsed.sequence + 1);

  // A new timestamp without a marker ends the unit before it; the packets of a gap may belong
  // to the end of that unit or the start of this one, so both are damaged.
  if (in_unit_ && parsed.timestamp != unit_timestamp_) {
    damaged_ = damaged_ || after_gap;
    EndUnit();
  }
  if (after_gap) {
    damaged_ = true;
    in_fragment_ = false;  // the rest of a cut fragment run cannot be placed
  }
  if (!in_unit_) {
    in_unit_ = true;
    unit_timestamp_ = parsed.timestamp;
    unit_arrival_ = arrival;
  }

  const std::span<const uint8_t> payload = parsed.payload;
  const uint8_t type = payload[0] & 0x1f;
  if (type >= 1 && type <= 23) {
    in_fragment_ = false;
    AppendNal(payload);
  } else if (type == kStapA) {
    in_fragment_ = false;
    size_t at = 1;
    while (at + 2 <= payload.size()) {
      const size_t size = static_cast<size_t>(payload[at] << 8 | payload[at + 1]);
      at += 2;
      if (size == 0 || at + size > payload.size()) {
        ++stats_.malformed;
        damaged_ = true;
        break;
      }
      AppendNal(payload.subspan(at, size));
      at += size;
    }
  } else if (type == kFuA && payload.size() >= 2) {
    const bool start = payload[1] & 0x80, stop = payload[1] & 0x40;
    if (start) {
      const uint8_t header = static_cast<uint8_t>((payload[0] & 0xe0) | (payload[1] & 0x1f));
      AppendNal(std::span<const uint8_t>(&header, 1));
      in_fragment_ = true;
    } else if (!in_fragment_) {
      damaged_ = true;  // the run's start is missing: these bytes cannot be placed
    }
    if (in_fragment_) {
      if (unit_.size() + payload.size() > kMaxUnitBytes) {
        damaged_ = true;
        in_fragment_ = false;
      } else {
        unit_.insert(unit_.end(), payload.begin() + 2, payload.end());
      }
    }
    if (stop) in_fragment_ = false;
  } else {
    ++stats_.malformed;  // STAP-B, MTAP, FU-B: not sent by the Bebop
    damaged_ = true;
  }
  if (parsed.marker) EndUnit();
}

void RtpDepacketizer::AppendNal(std::span<const uint8_t> nal) {
  if (unit_.size() + sizeof(kStartCode) + nal.size() > kMaxUnitBytes) {
    damaged_ = true;
    return;
  }
  unit_.insert(unit_.end(), std::begin(kStartCode), std::end(kStartCode));
  unit_.insert(unit_.end(), nal.begin(), nal.end());
}

void RtpDepacketizer::EndUnit() {
  if (unit_.empty()) {
    ++stats_.units_dropped;
  } else {
    ++(damaged_ ? stats_.units_damaged : stats_.units);
    if (handler_) handler_(unit_, unit_arrival_);
  }
  unit_.clear();
  in_unit_ = false;
  in_fragment_ = false;
  damaged_ = false;
}

}  // namespace amaius
