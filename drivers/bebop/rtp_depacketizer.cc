#include "drivers/bebop/rtp.h"

namespace amaius {
namespace {

constexpr uint8_t kStapA = 24;
constexpr uint8_t kFuA = 28;
constexpr uint8_t kStartCode[] = {0, 0, 0, 1};

}  // namespace

void RtpDepacketizer::Feed(std::span<const uint8_t> packet, Timestamp arrival) {
  ++stats_.packets;
  if (packet.size() < kRtpHeaderBytes || (packet[0] >> 6) != 2) {
    ++stats_.malformed;
    return;
  }
  const bool padding = packet[0] & 0x20, extension = packet[0] & 0x10;
  const size_t csrc_count = packet[0] & 0x0f;
  const bool marker = packet[1] & 0x80;
  const uint16_t sequence = static_cast<uint16_t>(packet[2] << 8 | packet[3]);
  const uint32_t timestamp = static_cast<uint32_t>(packet[4]) << 24 | static_cast<uint32_t>(packet[5]) << 16 |
                             static_cast<uint32_t>(packet[6]) << 8 | packet[7];
  size_t begin = kRtpHeaderBytes + 4 * csrc_count;
  size_t end = packet.size();
  if (extension) {
    if (end < begin + 4) {
      ++stats_.malformed;
      return;
    }
    begin += 4 + 4 * static_cast<size_t>(packet[begin + 2] << 8 | packet[begin + 3]);
  }
  if (padding && end > 0) {
    const size_t pad = packet[end - 1];
    end = pad <= end ? end - pad : 0;
  }
  if (begin >= end) {
    ++stats_.malformed;
    return;
  }

  bool gap = false;
  if (have_sequence_) {
    const uint16_t ahead = static_cast<uint16_t>(sequence - next_sequence_);
    if (ahead >= 0x8000) {  // behind what was taken: a late or duplicated packet
      ++stats_.late;
      return;
    }
    stats_.lost += ahead;
    gap = ahead > 0;
  }
  have_sequence_ = true;
  next_sequence_ = static_cast<uint16_t>(sequence + 1);

  // A new timestamp without a marker ends the unit before it; the packets of a gap may belong
  // to the end of that unit or the start of this one, so both are damaged.
  if (in_unit_ && timestamp != unit_timestamp_) {
    damaged_ = damaged_ || gap;
    EndUnit();
  }
  if (gap) {
    damaged_ = true;
    in_fragment_ = false;
  }
  if (!in_unit_) {
    in_unit_ = true;
    unit_timestamp_ = timestamp;
    unit_arrival_ = arrival;
  }

  const std::span<const uint8_t> payload = packet.subspan(begin, end - begin);
  const uint8_t type = payload[0] & 0x1f;
  if (type >= 1 && type <= 23) {
    in_fragment_ = false;
    AppendNal(payload);
  } else if (type == kStapA) {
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
      damaged_ = true;  // the run's start is missing
    }
    if (in_fragment_) {
      if (unit_.size() + payload.size() > kMaxUnitBytes) {
        damaged_ = true;
      } else {
        unit_.insert(unit_.end(), payload.begin() + 2, payload.end());
      }
    }
    if (stop) in_fragment_ = false;
  } else {
    ++stats_.malformed;  // STAP-B, MTAP, FU-B: not sent by the Bebop
    damaged_ = true;
  }
  if (marker) EndUnit();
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
  if (damaged_ || unit_.empty()) {
    ++stats_.units_dropped;
  } else {
    ++stats_.units;
    if (handler_) handler_(unit_, unit_arrival_);
  }
  unit_.clear();
  in_unit_ = false;
  in_fragment_ = false;
  damaged_ = false;
}

}  // namespace amaius
