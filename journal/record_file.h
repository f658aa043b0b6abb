// The journal's framing. A file starts with the 8 bytes "AMAIUSJ" and a version byte (1); then
// records, each a 9-byte header (u32 payload size, u8 type, u32 CRC-32 of the type byte and the
// payload, little-endian) and its payload. A record whose header or payload is cut short or
// whose checksum disagrees ends the readable journal: what follows it is never interpreted.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace amaius::journal {

inline constexpr std::string_view kFileMagic{"AMAIUSJ\x01", 8};
inline constexpr size_t kRecordHeaderBytes = 9;
inline constexpr uint32_t kMaxPayloadBytes = 256u << 20;

uint32_t Crc32(uint8_t type, std::span<const uint8_t> payload);

// Appends one framed record to out.
void AppendRecord(std::string& out, uint8_t type, std::string_view payload);

struct RawRecord {
  uint8_t type = 0;
  std::span<const uint8_t> payload;  // into the scanned bytes
  uint64_t offset = 0;               // of its header in the file
};

struct RecordScan {
  std::vector<RawRecord> records;
  uint64_t valid_bytes = 0;  // the file up to the end of the last good record
  std::string stop_reason;   // why reading stopped before the end; empty when it did not
};

// The records of a whole journal file's bytes. Throws JournalFormatError when the file does not
// start with the journal's magic and version.
RecordScan ScanRecords(std::span<const uint8_t> file);

}  // namespace amaius::journal
