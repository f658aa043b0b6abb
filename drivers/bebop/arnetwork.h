// ARNetworkAL, the Bebop's framing over UDP: a 7-byte header (u8 type, u8 buffer id, u8 sequence,
// u32 little-endian size including the header) then the payload; several frames may share one
// datagram. Sequences are per buffer and wrap at 256.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace amaius {

enum class FrameType : uint8_t { kAck = 1, kData = 2, kDataLowLatency = 3, kDataWithAck = 4 };

// Buffer ids. An acknowledgement travels on the acknowledged buffer's id + 128.
namespace bebop_buffer {
constexpr uint8_t kPing = 0;
constexpr uint8_t kPong = 1;
constexpr uint8_t kCommand = 10;       // to the drone, not acknowledged (PCMD, camera)
constexpr uint8_t kAckedCommand = 11;  // to the drone, acknowledged
constexpr uint8_t kEmergency = 12;     // to the drone, acknowledged, retried until it is
constexpr uint8_t kStreamV1 = 125;     // from the drone: ARStream v1 video (old firmware)
constexpr uint8_t kEvent = 126;        // from the drone, acknowledged
constexpr uint8_t kNavdata = 127;      // from the drone, not acknowledged
constexpr uint8_t kAckOffset = 128;
}  // namespace bebop_buffer

constexpr size_t kFrameHeaderBytes = 7;

struct NetworkFrame {
  FrameType type = FrameType::kData;
  uint8_t buffer = 0;
  uint8_t sequence = 0;
  std::span<const uint8_t> payload;  // into the datagram
};

struct SplitResult {
  std::vector<NetworkFrame> frames;  // the whole frames before any error
  std::string error;                 // empty when the datagram was used up exactly
};

// The frames of one datagram. A size field shorter than the header or longer than what is left,
// or an unknown type, ends the split with an error; the frames before it are kept.
SplitResult SplitFrames(std::span<const uint8_t> datagram);

// Appends one frame to a datagram being built.
void AppendFrame(std::vector<uint8_t>& datagram, FrameType type, uint8_t buffer, uint8_t sequence,
                 std::span<const uint8_t> payload);

// A ping's payload: the sender's clock as a timespec (u32 seconds, u32 nanoseconds, LE).
std::vector<uint8_t> PingPayload(std::chrono::nanoseconds clock);

// ARNetwork's rule for incoming sequences on one buffer: the first frame is always taken; later
// ones are dropped when they are 0 to 10 behind the last one taken (duplicates, late copies).
class SequenceWindow {
 public:
  bool Accept(uint8_t buffer, uint8_t sequence);
  void Reset() { seen_ = {}; }

 private:
  std::array<bool, 256> seen_{};
  std::array<uint8_t, 256> last_{};
};

}  // namespace amaius
