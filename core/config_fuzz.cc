// libFuzzer target: any bytes as a settings file must load or raise ConfigError, nothing else.
#include <cstdint>
#include <string>

#include "core/config_reader.h"
#include "core/settings.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    amaius::ParseSettings(text, "fuzz.yaml");
  } catch (const amaius::ConfigError&) {
  }
  return 0;
}
