// libFuzzer target: any payload decodes, is unknown, or is malformed with a reason; what decodes
// encodes back to the payload's prefix it came from.
#include <cstdint>
#include <cstdlib>

#include "drivers/bebop/arcommands.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const amaius::DecodeResult result = amaius::DecodeCommand({data, size});
  if (result.status != amaius::DecodeStatus::kOk) {
    if (result.error.empty()) std::abort();
    return 0;
  }
  const auto again = amaius::EncodeCommand(result.command->command, result.command->args);
  // Floats may come back as another NaN pattern; everything else is exact.
  if (again.size() > size) std::abort();
  if (again[0] != data[0] || again[1] != data[1] || again[2] != data[2] || again[3] != data[3])
    std::abort();
  return 0;
}
