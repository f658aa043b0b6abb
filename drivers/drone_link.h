// What amaius needs from a drone, whichever it is: telemetry and video as they arrive, a few
// commands with typed results, and the health of the link. Implementations run every socket on
// one asio::io_context and never block it; handlers are called on that context's thread.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "core/telemetry.h"
#include "core/time.h"

namespace amaius {

enum class CommandStatus {
  kOk,
  kRefused,         // the drone answered with an error
  kTimeout,         // no answer after every retry
  kDisabled,        // flight control is off in the configuration
  kNotConnected,
};

const char* CommandStatusName(CommandStatus status);

struct CommandResult {
  CommandStatus status = CommandStatus::kNotConnected;
  std::string reply;  // the drone's answer, when it gave one
};

struct LinkHealth {
  bool connected = false;
  double last_packet_age_s = -1;  // -1 before the first packet
  uint64_t datagrams_received = 0;
  uint64_t datagrams_malformed = 0;
  uint64_t datagrams_foreign = 0;  // from an address other than the drone's: dropped
  uint64_t video_units = 0;        // access units (Tello frames, Bebop RTP access units) delivered
  uint64_t video_units_dropped = 0;
  uint64_t reconnects = 0;
};

class DroneLink {
 public:
  using TelemetryHandler = std::function<void(const TelemetrySample&)>;
  // H.264 Annex-B bytes of one access unit (or what arrived of it) and its first byte's arrival.
  using VideoHandler = std::function<void(std::span<const uint8_t>, Timestamp)>;
  using ResultHandler = std::function<void(const CommandResult&)>;

  virtual ~DroneLink() = default;

  virtual void OnTelemetry(TelemetryHandler handler) = 0;
  virtual void OnVideo(VideoHandler handler) = 0;

  // Starts the link: sockets, handshake, streams. Returns at once; progress shows in health().
  virtual void Connect() = 0;
  virtual void Disconnect() = 0;

  // Flight commands answer kDisabled unless flight control is enabled.
  virtual void Takeoff(ResultHandler done) = 0;
  virtual void Land(ResultHandler done) = 0;
  virtual void Emergency(ResultHandler done) = 0;
  // Stick input, each axis -1..1 (roll right, pitch forward, yaw clockwise, climb); not answered.
  virtual CommandStatus Rc(double roll, double pitch, double yaw, double climb) = 0;

  virtual LinkHealth health() const = 0;
};

}  // namespace amaius
