#include <algorithm>

#include "drivers/bebop/rtp.h"

namespace amaius {
namespace {

constexpr uint8_t kStapA = 24;
constexpr uint8_t kFuA = 28;

std::vector<uint8_t> Header(bool marker, uint16_t sequence, uint32_t timestamp, uint32_t ssrc) {
  return {0x80,
          static_cast<uint8_t>((marker ? 0x80 : 0) | kRtpPayloadTypeH264),
          static_cast<uint8_t>(sequence >> 8),
          static_cast<uint8_t>(sequence),
          static_cast<uint8_t>(timestamp >> 24),
          static_cast<uint8_t>(timestamp >> 16),
          static_cast<uint8_t>(timestamp >> 8),
          static_cast<uint8_t>(timestamp),
          static_cast<uint8_t>(ssrc >> 24),
          static_cast<uint8_t>(ssrc >> 16),
          static_cast<uint8_t>(ssrc >> 8),
          static_cast<uint8_t>(ssrc)};
}

}  // namespace

std::vector<std::span<const uint8_t>> SplitAnnexB(std::span<const uint8_t> annex_b) {
  std::vector<std::span<const uint8_t>> nals;
  const auto start_code_at = [&](size_t i) {
    return i + 3 <= annex_b.size() && annex_b[i] == 0 && annex_b[i + 1] == 0 && annex_b[i + 2] == 1;
  };
  size_t nal_begin = 0;
  bool in_nal = false;
  for (size_t i = 0; i < annex_b.size();) {
    if (start_code_at(i)) {
      if (in_nal) {
        size_t end = i;
        while (end > nal_begin && annex_b[end - 1] == 0) --end;  // the zero of a 4-byte start code
        if (end > nal_begin) nals.push_back(annex_b.subspan(nal_begin, end - nal_begin));
      }
      i += 3;
      nal_begin = i;
      in_nal = true;
    } else {
      ++i;
    }
  }
  if (in_nal && nal_begin < annex_b.size()) nals.push_back(annex_b.subspan(nal_begin));
  return nals;
}

std::vector<std::vector<uint8_t>> PacketizeAccessUnit(std::span<const uint8_t> annex_b,
                                                      uint32_t timestamp, uint32_t ssrc,
                                                      uint16_t& sequence, size_t max_packet_bytes) {
  std::vector<std::vector<uint8_t>> packets;
  const size_t room = max_packet_bytes - kRtpHeaderBytes;  // payload bytes per packet
  std::vector<std::span<const uint8_t>> pending;           // small NAL units for one STAP-A
  size_t pending_bytes = 1;
  const auto flush = [&] {
    if (pending.empty()) return;
    std::vector<uint8_t> packet = Header(false, sequence++, timestamp, ssrc);
    if (pending.size() == 1) {
      packet.insert(packet.end(), pending[0].begin(), pending[0].end());
    } else {
      uint8_t nri = 0;
      for (const auto& nal : pending) nri = std::max<uint8_t>(nri, nal[0] & 0x60);
      packet.push_back(static_cast<uint8_t>(nri | kStapA));
      for (const auto& nal : pending) {
        packet.push_back(static_cast<uint8_t>(nal.size() >> 8));
        packet.push_back(static_cast<uint8_t>(nal.size()));
        packet.insert(packet.end(), nal.begin(), nal.end());
      }
    }
    packets.push_back(std::move(packet));
    pending.clear();
    pending_bytes = 1;
  };
  for (const std::span<const uint8_t> nal : SplitAnnexB(annex_b)) {
    if (nal.size() + 2 + 1 <= room) {
      if (pending_bytes + 2 + nal.size() > room) flush();
      pending.push_back(nal);
      pending_bytes += 2 + nal.size();
      continue;
    }
    flush();
    const uint8_t indicator = static_cast<uint8_t>((nal[0] & 0xe0) | kFuA);
    const size_t chunk = room - 2;
    for (size_t at = 1; at < nal.size(); at += chunk) {
      const size_t size = std::min(chunk, nal.size() - at);
      std::vector<uint8_t> packet = Header(false, sequence++, timestamp, ssrc);
      packet.push_back(indicator);
      packet.push_back(static_cast<uint8_t>(
          (at == 1 ? 0x80 : 0) | (at + size == nal.size() ? 0x40 : 0) | (nal[0] & 0x1f)));
      packet.insert(packet.end(), nal.begin() + static_cast<long>(at),
                    nal.begin() + static_cast<long>(at + size));
      packets.push_back(std::move(packet));
    }
  }
  flush();
  if (!packets.empty()) packets.back()[1] |= 0x80;
  return packets;
}

}  // namespace amaius
