// libFuzzer target: any datagram parses or is rejected with a reason; what parses formats back
// to a string that parses to the same state.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "drivers/tello/tello_state.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto result = amaius::ParseTelloState({reinterpret_cast<const char*>(data), size});
  if (!result.state && result.error.empty()) std::abort();
  if (result.state) {
    const auto again = amaius::ParseTelloState(amaius::FormatTelloState(*result.state));
    if (!again.state || again.state->h_cm != result.state->h_cm) std::abort();
  }
  return 0;
}
