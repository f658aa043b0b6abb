// libFuzzer target: any datagram splits into frames that lie inside it, or stops with a reason;
// the frames re-encode to the datagram's prefix they came from.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "drivers/bebop/arnetwork.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const amaius::SplitResult split = amaius::SplitFrames({data, size});
  std::vector<uint8_t> again;
  for (const amaius::NetworkFrame& frame : split.frames) {
    if (frame.payload.data() < data || frame.payload.data() + frame.payload.size() > data + size)
      std::abort();
    amaius::AppendFrame(again, frame.type, frame.buffer, frame.sequence, frame.payload);
  }
  if (again.size() > size || !std::equal(again.begin(), again.end(), data)) std::abort();
  if (split.error.empty() && again.size() != size) std::abort();
  return 0;
}
