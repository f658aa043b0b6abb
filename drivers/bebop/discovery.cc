#include "drivers/bebop/discovery.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>

namespace amaius {
namespace {

class FlatJsonParser {
 public:
  explicit FlatJsonParser(std::string_view text) : text_(text) {}

  FlatJson Parse() {
    FlatJson result;
    if (text_.size() > kDiscoveryMaxBytes)
      return Fail(result, fmt::format("{} bytes, more than {}", text_.size(), kDiscoveryMaxBytes));
    Skip();
    if (!Take('{')) return Fail(result, "expected '{'");
    Skip();
    if (Take('}')) return Finish(result);
    while (true) {
      Skip();
      std::string key, value;
      if (!String(key)) return Fail(result, "expected a member name");
      Skip();
      if (!Take(':')) return Fail(result, "expected ':' after \"" + key + "\"");
      Skip();
      if (!Value(value)) return Fail(result, "bad value for \"" + key + "\"");
      if (result.members.size() >= 64) return Fail(result, "more than 64 members");
      result.members[key] = value;
      Skip();
      if (Take('}')) return Finish(result);
      if (!Take(',')) return Fail(result, "expected ',' or '}'");
    }
  }

 private:
  FlatJson& Fail(FlatJson& result, const std::string& why) {
    result.members.clear();
    result.error = fmt::format("{} at byte {}", why, at_);
    return result;
  }
  FlatJson& Finish(FlatJson& result) {
    Skip();
    if (at_ != text_.size()) return Fail(result, "text after the object");
    return result;
  }
  void Skip() {
    while (at_ < text_.size() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r'))
      ++at_;
  }
  bool Take(char c) {
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  bool String(std::string& out) {
    if (!Take('"')) return false;
    while (at_ < text_.size()) {
      const char c = text_[at_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (at_ >= text_.size()) return false;
      const char escaped = text_[at_++];
      switch (escaped) {
        case '"':
        case '\\':
        case '/':
          out.push_back(escaped);
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'u':  // kept as written: amaius only reads ports and names
          if (text_.size() - at_ < 4) return false;
          for (size_t i = 0; i < 4; ++i) {
            if (!std::isxdigit(static_cast<unsigned char>(text_[at_ + i]))) return false;
          }
          out.append("\\u").append(text_.substr(at_, 4));
          at_ += 4;
          break;
        default:
          return false;
      }
    }
    return false;
  }
  bool Value(std::string& out) {
    if (at_ < text_.size() && text_[at_] == '"') return String(out);
    const size_t start = at_;
    while (at_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[at_])) ||
                                  text_[at_] == '-' || text_[at_] == '+' || text_[at_] == '.')) {
      ++at_;
    }
    out = std::string(text_.substr(start, at_ - start));
    return !out.empty();
  }

  std::string_view text_;
  size_t at_ = 0;
};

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

// A JSON string of at most kMaxQuotedBytes of text, so that what parsed formats within the limit.
constexpr size_t kMaxQuotedBytes = 256;

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : std::string_view(text).substr(0, kMaxQuotedBytes)) {
    if (c == '"' || c == '\\') out.push_back('\\');
    if (static_cast<unsigned char>(c) >= 0x20) out.push_back(c);
  }
  return out + "\"";
}

}  // namespace

FlatJson ParseFlatJson(std::string_view text) { return FlatJsonParser(text).Parse(); }

std::string FormatDiscoveryRequest(const DiscoveryRequest& request) {
  return fmt::format(
      "{{\"controller_type\":{},\"controller_name\":{},\"d2c_port\":{},\"arstream2_client_stream_"
      "port\":{},"
      "\"arstream2_client_control_port\":{}}}",
      Quoted(request.controller_type), Quoted(request.controller_name), request.d2c_port,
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
