// The Bebop's TCP discovery handshake: the controller sends one JSON object naming its ports,
// the drone answers one NUL-terminated JSON object with its own. Both are flat objects of
// numbers and strings; numbers may arrive quoted (node-bebop sends "d2c_port":"43210").
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/flat_json.h"

namespace amaius {

struct DiscoveryRequest {
  std::string controller_type = "computer";
  std::string controller_name = "amaius";
  int d2c_port = 43210;      // where the drone sends ARNetwork frames
  int stream_port = 55004;   // where the drone sends RTP video
  int control_port = 55005;  // RTCP
};

struct DiscoveryReply {
  int status = 0;              // 0: accepted
  int c2d_port = 54321;        // where the drone takes ARNetwork frames
  int stream_port = 5004;      // the drone's RTP port
  int control_port = 5005;     // the drone's RTCP port
  int max_packet_size = 1500;  // of RTP packets
  int c2d_update_port = 51;
  int c2d_user_port = 21;
  int qos_mode = 0;
};

constexpr size_t kDiscoveryMaxBytes = 4096;

// Names longer than 256 bytes are cut.
std::string FormatDiscoveryRequest(const DiscoveryRequest& request);
// Missing optional fields keep their defaults; a missing d2c_port or a port out of 1..65535 fails.
std::optional<DiscoveryRequest> ParseDiscoveryRequest(std::string_view text, std::string& error);

// Without the trailing NUL; the sender appends it.
std::string FormatDiscoveryReply(const DiscoveryReply& reply);
// Missing fields keep their defaults; status and c2d_port are required.
std::optional<DiscoveryReply> ParseDiscoveryReply(std::string_view text, std::string& error);

}  // namespace amaius
