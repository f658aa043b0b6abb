#include "drivers/bebop/arnetwork.h"

#include <fmt/format.h>

namespace amaius {

SplitResult SplitFrames(std::span<const uint8_t> datagram) {
  SplitResult result;
  size_t offset = 0;
  while (offset < datagram.size()) {
    const size_t left = datagram.size() - offset;
    if (left < kFrameHeaderBytes) {
      result.error =
          fmt::format("{} trailing bytes at offset {}, less than a frame header", left, offset);
      break;
    }
    const uint8_t* header = datagram.data() + offset;
    const uint32_t size = static_cast<uint32_t>(header[3]) | static_cast<uint32_t>(header[4]) << 8 |
                          static_cast<uint32_t>(header[5]) << 16 |
                          static_cast<uint32_t>(header[6]) << 24;
    if (header[0] < 1 || header[0] > 4) {
      result.error = fmt::format("unknown frame type {} at offset {}", header[0], offset);
      break;
    }
    if (size < kFrameHeaderBytes || size > left) {
      result.error =
          fmt::format("frame size {} at offset {} with {} bytes left", size, offset, left);
      break;
    }
    result.frames.push_back(
        {static_cast<FrameType>(header[0]), header[1], header[2],
         datagram.subspan(offset + kFrameHeaderBytes, size - kFrameHeaderBytes)});
    offset += size;
  }
  return result;
}

void AppendFrame(std::vector<uint8_t>& datagram, FrameType type, uint8_t buffer, uint8_t sequence,
                 std::span<const uint8_t> payload) {
  const uint32_t size = static_cast<uint32_t>(kFrameHeaderBytes + payload.size());
  datagram.insert(datagram.end(),
                  {static_cast<uint8_t>(type), buffer, sequence, static_cast<uint8_t>(size),
                   static_cast<uint8_t>(size >> 8), static_cast<uint8_t>(size >> 16),
                   static_cast<uint8_t>(size >> 24)});
  datagram.insert(datagram.end(), payload.begin(), payload.end());
}

std::vector<uint8_t> PingPayload(std::chrono::nanoseconds clock) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(clock);
  const auto nanoseconds = clock - seconds;
  std::vector<uint8_t> timespec;
  for (const uint64_t value :
       {static_cast<uint64_t>(seconds.count()), static_cast<uint64_t>(nanoseconds.count())}) {
    for (int i = 0; i < 4; ++i) timespec.push_back(static_cast<uint8_t>(value >> (8 * i)));
  }
  return timespec;
}

bool SequenceWindow::Accept(uint8_t buffer, uint8_t sequence) {
  if (seen_[buffer]) {
    const int behind = static_cast<uint8_t>(last_[buffer] - sequence);  // 0..255, wrapping
    if (behind <= 10) return false;
  }
  seen_[buffer] = true;
  last_[buffer] = sequence;
  return true;
}

}  // namespace amaius
