// Flat JSON objects: what the drones' handshakes and the live protocol's client requests are.
// Members are strings, numbers or literals (kept as text); nested objects and arrays are refused.
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace amaius {

struct FlatJson {
  std::map<std::string, std::string> members;  // strings unescaped, numbers and literals as written
  std::string error;                           // empty when it parsed
};

// Bad syntax, nesting, more than 64 members or more than max_bytes of input: an error.
FlatJson ParseFlatJson(std::string_view text, size_t max_bytes = 4096);

// text as a JSON string (quoted, escaped, control characters left out), cut at max_bytes.
std::string JsonString(std::string_view text, size_t max_bytes = 256);

}  // namespace amaius
