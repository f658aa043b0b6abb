// Appends records to a survey journal. Appending only encodes into memory; Flush writes what is
// buffered with one write and (by default) fdatasync. A failed write (a full disk, an I/O error)
// is logged and counted, the file is cut back to its last whole record and the records stay
// buffered for the next flush, up to a limit past which the oldest are dropped and counted.
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>

#include "journal/journal_records.h"

namespace amaius::journal {

struct JournalWriterOptions {
  bool sync = true;                       // fdatasync after each write
  size_t max_buffered_bytes = 64u << 20;  // kept across failed writes
};

struct JournalStats {
  uint64_t records = 0, bytes_written = 0, flushes = 0;
  uint64_t failed_flushes = 0, records_dropped = 0;
  double flush_ms_total = 0, flush_ms_max = 0;
  std::string last_error;
};

class JournalWriter {
 public:
  // Creates the journal (with its magic) or appends to an existing one. Throws std::runtime_error.
  JournalWriter(const std::filesystem::path& path, JournalWriterOptions options = {});
  ~JournalWriter();  // flushes
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  // Thread-safe.
  void Append(const Record& record);
  // Writes and syncs what is buffered; false when that failed (the records stay buffered).
  bool Flush();
  JournalStats stats() const;
  // How many times buffered records were dropped; a state written as changes must then be
  // written whole again.
  uint64_t drops() const;

 private:
  std::filesystem::path path_;
  JournalWriterOptions options_;
  int fd_ = -1;
  uint64_t good_bytes_ = 0;  // the file's size up to its last whole record

  mutable std::mutex buffer_mutex_;
  std::string buffer_;
  uint64_t buffered_records_ = 0, drops_ = 0;
  JournalStats stats_;

  std::mutex flush_mutex_;  // one flush at a time
};

}  // namespace amaius::journal
