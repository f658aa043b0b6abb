// libFuzzer target: the decoder must survive any byte stream split any way. The first byte
// picks the chunk size so splitting is fuzzed too.
#include <cstdint>

#include "drivers/video/video_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0] * 8;
  amaius::VideoDecoderOptions options;
  options.want_bgr = false;
  amaius::VideoDecoder decoder(options);
  auto sink = [](amaius::Frame&&) {};
  for (size_t offset = 1; offset < size; offset += chunk) {
    decoder.Feed({data + offset, std::min(chunk, size - offset)},
                 std::chrono::milliseconds(offset), sink);
  }
  decoder.Flush(sink);
  return 0;
}
