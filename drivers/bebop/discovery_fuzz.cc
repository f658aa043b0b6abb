// libFuzzer target: any text is a flat JSON object or an error with a reason; a reply that parses
// formats back to one that parses to the same ports.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "drivers/bebop/discovery.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const amaius::FlatJson json = amaius::ParseFlatJson(text);
  if (json.error.empty() == false && !json.members.empty()) std::abort();
  std::string error;
  if (const auto reply = amaius::ParseDiscoveryReply(text, error)) {
    const auto again = amaius::ParseDiscoveryReply(amaius::FormatDiscoveryReply(*reply), error);
    if (!again || again->c2d_port != reply->c2d_port || again->stream_port != reply->stream_port)
      std::abort();
  } else if (error.empty()) {
    std::abort();
  }
  if (const auto request = amaius::ParseDiscoveryRequest(text, error)) {
    const auto again =
        amaius::ParseDiscoveryRequest(amaius::FormatDiscoveryRequest(*request), error);
    if (!again || again->d2c_port != request->d2c_port) std::abort();
  }
  return 0;
}
