#include "drivers/bebop/discovery.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>

namespace amaius {
namespace {

// A member as an integer in [low, high]: missing keeps value; present but bad is an error.
bool ReadInt(const FlatJson& json, const char* key, int& value, int low, int high, bool required,
             std::string& error) {
  const auto it = json.members.find(key);
  if (it == json.members.end()) {
    if (required) error = fmt::format("\"{}\" is missing", key);
    return !required;
  }
  int parsed = 0;
  const std::string& text = it->second;
  const auto [end, code] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (code != std::errc() || end != text.data() + text.size() || parsed < low || parsed > high) {
    error = fmt::format("\"{}\" is {}, expected an integer in {}..{}", key, text, low, high);
    return false;
  }
  value = parsed;
  return true;
}


}  // namespace

std::string FormatDiscoveryRequest(const DiscoveryRequest& request) {
  return fmt::format(
      "{{\"controller_type\":{},\"controller_name\":{},\"d2c_port\":{},\"arstream2_client_stream_"
      "port\":{},"
      "\"arstream2_client_control_port\":{}}}",
      JsonString(request.controller_type), JsonString(request.controller_name), request.d2c_port,
      request.stream_port, request.control_port);
}

std::optional<DiscoveryRequest> ParseDiscoveryRequest(std::string_view text, std::string& error) {
  const FlatJson json = ParseFlatJson(text);
  if (!json.error.empty()) {
    error = json.error;
    return std::nullopt;
  }
  DiscoveryRequest request;
  if (auto it = json.members.find("controller_type"); it != json.members.end())
    request.controller_type = it->second;
  if (auto it = json.members.find("controller_name"); it != json.members.end())
    request.controller_name = it->second;
  if (!ReadInt(json, "d2c_port", request.d2c_port, 1, 65535, true, error) ||
      !ReadInt(json, "arstream2_client_stream_port", request.stream_port, 1, 65535, false, error) ||
      !ReadInt(json, "arstream2_client_control_port", request.control_port, 1, 65535, false,
               error)) {
    return std::nullopt;
  }
  return request;
}

std::string FormatDiscoveryReply(const DiscoveryReply& reply) {
  return fmt::format(
      "{{\"status\":{},\"c2d_port\":{},\"c2d_update_port\":{},\"c2d_user_port\":{},\"qos_mode\":{},"
      "\"arstream2_server_stream_port\":{},\"arstream2_server_control_port\":{},\"arstream2_max_"
      "packet_size\":{}}}",
      reply.status, reply.c2d_port, reply.c2d_update_port, reply.c2d_user_port, reply.qos_mode,
      reply.stream_port, reply.control_port, reply.max_packet_size);
}

std::optional<DiscoveryReply> ParseDiscoveryReply(std::string_view text, std::string& error) {
  const FlatJson json = ParseFlatJson(text);
  if (!json.error.empty()) {
    error = json.error;
    return std::nullopt;
  }
  DiscoveryReply reply;
  constexpr int kMaxInt = 1 << 30;
  if (!ReadInt(json, "status", reply.status, -kMaxInt, kMaxInt, true, error) ||
      !ReadInt(json, "c2d_port", reply.c2d_port, 1, 65535, true, error) ||
      !ReadInt(json, "arstream2_server_stream_port", reply.stream_port, 1, 65535, false, error) ||
      !ReadInt(json, "arstream2_server_control_port", reply.control_port, 1, 65535, false, error) ||
      !ReadInt(json, "arstream2_max_packet_size", reply.max_packet_size, 64, 65535, false, error) ||
      !ReadInt(json, "c2d_update_port", reply.c2d_update_port, 0, 65535, false, error) ||
      !ReadInt(json, "c2d_user_port", reply.c2d_user_port, 0, 65535, false, error) ||
      !ReadInt(json, "qos_mode", reply.qos_mode, -kMaxInt, kMaxInt, false, error)) {
    return std::nullopt;
  }
  return reply;
}

}  // namespace amaius
