#include "drivers/bebop/acked_sender.h"

#include "drivers/bebop/arnetwork.h"

namespace amaius {

AckedSender::AckedSender(boost::asio::io_context& io, uint8_t buffer, double timeout_s, int retries,
                         SendDatagram send)
    : buffer_(buffer),
      timeout_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(timeout_s))),
      retries_(retries),
      send_(std::move(send)),
      timer_(io) {}

void AckedSender::Push(std::vector<uint8_t> payload, Done done) {
  queue_.push_back({std::move(payload), std::move(done), 0});
  if (queue_.size() == 1) SendFront();
}

void AckedSender::SendFront() {
  if (queue_.empty()) return;
  Pending& front = queue_.front();
  if (front.attempts == 0) ++sequence_;
  ++front.attempts;
  std::vector<uint8_t> datagram;
  AppendFrame(datagram, FrameType::kDataWithAck, buffer_, sequence_, front.payload);
  send_(datagram);
  timer_.expires_after(timeout_);
  timer_.async_wait([this, sent = ++sends_](const boost::system::error_code& error) {
    if (error || queue_.empty() || sent != sends_) return;  // cancelled, or overtaken by an ack
    if (retries_ < 0 || queue_.front().attempts <= retries_) {
      SendFront();
    } else {
      Finish(false);
    }
  });
}

void AckedSender::OnAck(uint8_t sequence) {
  if (queue_.empty() || queue_.front().attempts == 0 || sequence != sequence_)
    return;  // stale or duplicate
  Finish(true);
}

void AckedSender::Finish(bool acknowledged) {
  timer_.cancel();
  Pending done = std::move(queue_.front());
  queue_.pop_front();
  if (done.done) done.done(acknowledged);
  SendFront();
}

void AckedSender::Clear() {
  timer_.cancel();
  std::deque<Pending> dropped;
  dropped.swap(queue_);
  for (Pending& pending : dropped) {
    if (pending.done) pending.done(false);
  }
}

}  // namespace amaius
