// Journal files after a crash are outside bytes: reading them must never crash or misread.
#include <cstddef>
#include <cstdint>
#include <span>

#include "journal/byte_codec.h"
#include "journal/journal_replay.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const amaius::journal::JournalContents contents =
        amaius::journal::ReplayJournal(std::span(data, size));
    if (contents.valid_bytes > size) __builtin_trap();
  } catch (const amaius::journal::JournalFormatError&) {
  }
  return 0;
}
