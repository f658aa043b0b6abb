// The sending half of an acknowledged ARNetwork buffer: frames go one at a time, in order; each
// is sent again with the same sequence number every timeout until its acknowledgement arrives or
// its retries are spent. Runs on one io_context's thread.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "drivers/asio.h"

namespace amaius {

class AckedSender {
 public:
  using SendDatagram = std::function<void(std::span<const uint8_t>)>;
  using Done = std::function<void(bool acknowledged)>;

  // retries < 0: retried until acknowledged (the emergency buffer).
  AckedSender(boost::asio::io_context& io, uint8_t buffer, double timeout_s, int retries,
              SendDatagram send);

  void Push(std::vector<uint8_t> payload, Done done);
  // An ACK frame arrived on this buffer's id + 128 with this sequence.
  void OnAck(uint8_t sequence);
  // Ends every frame waiting, unacknowledged.
  void Clear();
  size_t waiting() const { return queue_.size(); }

 private:
  struct Pending {
    std::vector<uint8_t> payload;
    Done done;
    int attempts = 0;
  };
  void SendFront();
  void Finish(bool acknowledged);

  uint8_t buffer_;
  std::chrono::steady_clock::duration timeout_;
  int retries_;
  SendDatagram send_;
  boost::asio::steady_timer timer_;
  std::deque<Pending> queue_;
  uint8_t sequence_ = 0;  // of the frame in flight
  uint64_t sends_ = 0;    // tells a timer that fired after its frame was settled
};

// Sequence numbers of the buffers sent without acknowledgement.
class SequenceCounter {
 public:
  uint8_t Next(uint8_t buffer) { return next_[buffer]++; }

 private:
  std::array<uint8_t, 256> next_{};
};

}  // namespace amaius
