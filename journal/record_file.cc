#include "journal/record_file.h"

#include <fmt/format.h>

#include <boost/crc.hpp>

#include "journal/byte_codec.h"

namespace amaius::journal {

uint32_t Crc32(uint8_t type, std::span<const uint8_t> payload) {
  boost::crc_32_type crc;
  crc.process_byte(type);
  crc.process_bytes(payload.data(), payload.size());
  return crc.checksum();
}

void AppendRecord(std::string& out, uint8_t type, std::string_view payload) {
  const auto bytes = std::span(reinterpret_cast<const uint8_t*>(payload.data()), payload.size());
  ByteWriter writer(out);
  writer.Put(static_cast<uint32_t>(payload.size()));
  writer.Put(type);
  writer.Put(Crc32(type, bytes));
  out.append(payload);
}

RecordScan ScanRecords(std::span<const uint8_t> file) {
  if (file.size() < kFileMagic.size() ||
      std::string_view(reinterpret_cast<const char*>(file.data()), kFileMagic.size()) != kFileMagic)
    throw JournalFormatError("not an amaius journal (version 1): its first 8 bytes differ");
  RecordScan scan;
  uint64_t offset = kFileMagic.size();
  scan.valid_bytes = offset;
  while (offset < file.size()) {
    const uint64_t left = file.size() - offset;
    if (left < kRecordHeaderBytes) {
      scan.stop_reason = fmt::format("a record header cut short at byte {} ({} of {} bytes)",
                                     offset, left, kRecordHeaderBytes);
      break;
    }
    ByteReader header(file.subspan(offset, kRecordHeaderBytes));
    const uint32_t size = header.Get<uint32_t>();
    const uint8_t type = header.Get<uint8_t>();
    const uint32_t crc = header.Get<uint32_t>();
    if (size > kMaxPayloadBytes) {
      scan.stop_reason = fmt::format("a record at byte {} claims {} bytes", offset, size);
      break;
    }
    if (size > left - kRecordHeaderBytes) {
      scan.stop_reason = fmt::format("a record at byte {} cut short ({} of {} payload bytes)",
                                     offset, left - kRecordHeaderBytes, size);
      break;
    }
    const auto payload = file.subspan(offset + kRecordHeaderBytes, size);
    if (Crc32(type, payload) != crc) {
      scan.stop_reason = fmt::format("a record at byte {} fails its checksum", offset);
      break;
    }
    scan.records.push_back({type, payload, offset});
    offset += kRecordHeaderBytes + size;
    scan.valid_bytes = offset;
  }
  return scan;
}

}  // namespace amaius::journal
