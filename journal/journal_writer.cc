#include "journal/journal_writer.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/logging.h"
#include "core/time.h"

namespace amaius::journal {
namespace {

// Writes all of bytes; the error text when that failed.
std::string WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return std::strerror(errno);
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return "";
}

}  // namespace

JournalWriter::JournalWriter(const std::filesystem::path& path, JournalWriterOptions options)
    : path_(path), options_(options) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0640);
  if (fd_ < 0)
    throw std::runtime_error(
        fmt::format("cannot open the journal {}: {}", path.string(), std::strerror(errno)));
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  good_bytes_ = size > 0 ? static_cast<uint64_t>(size) : 0;
  if (good_bytes_ == 0) {
    if (const std::string error = WriteAll(fd_, kFileMagic); !error.empty()) {
      ::close(fd_);
      throw std::runtime_error(
          fmt::format("cannot write the journal {}: {}", path.string(), error));
    }
    good_bytes_ = kFileMagic.size();
  }
}

JournalWriter::~JournalWriter() {
  Flush();
  ::close(fd_);
}

void JournalWriter::Append(const Record& record) {
  const std::string framed = Framed(record);
  std::lock_guard lock(buffer_mutex_);
  buffer_ += framed;
  ++buffered_records_;
  ++stats_.records;
}

bool JournalWriter::Flush() {
  std::lock_guard flushing(flush_mutex_);
  std::string bytes;
  uint64_t records = 0;
  {
    std::lock_guard lock(buffer_mutex_);
    bytes.swap(buffer_);
    std::swap(records, buffered_records_);
  }
  if (bytes.empty()) return true;
  const Timestamp start = Clock::Now();
  std::string error = WriteAll(fd_, bytes);
  if (error.empty() && options_.sync && ::fdatasync(fd_) != 0) error = std::strerror(errno);
  const double ms = ToSeconds(Clock::Now() - start) * 1e3;

  std::lock_guard lock(buffer_mutex_);
  ++stats_.flushes;
  stats_.flush_ms_total += ms;
  stats_.flush_ms_max = std::max(stats_.flush_ms_max, ms);
  if (error.empty()) {
    good_bytes_ += bytes.size();
    stats_.bytes_written += bytes.size();
    if (stats_.failed_flushes > 0 && !stats_.last_error.empty()) {
      ModuleLogger("journal")->info("{}: writing again ({} failed writes so far)", path_.string(),
                                    stats_.failed_flushes);
      stats_.last_error.clear();
    }
    return true;
  }
  // Whatever part of it reached the file is cut off so that the file ends on a whole record.
  if (::ftruncate(fd_, static_cast<off_t>(good_bytes_)) != 0)
    error += fmt::format("; and cutting it back to {} bytes failed: {}", good_bytes_,
                         std::strerror(errno));
  if (stats_.last_error.empty())
    ModuleLogger("journal")->error("{}: write of {} bytes failed: {}; the records stay buffered",
                                   path_.string(), bytes.size(), error);
  ++stats_.failed_flushes;
  stats_.last_error = error;
  bytes += buffer_;  // the older records first
  buffer_.swap(bytes);
  buffered_records_ += records;
  if (buffer_.size() > options_.max_buffered_bytes) {
    ModuleLogger("journal")->error("{}: {} records ({} bytes) could not be written and are dropped",
                                   path_.string(), buffered_records_, buffer_.size());
    stats_.records_dropped += buffered_records_;
    buffer_.clear();
    buffered_records_ = 0;
    ++drops_;
  }
  return false;
}

JournalStats JournalWriter::stats() const {
  std::lock_guard lock(buffer_mutex_);
  return stats_;
}

uint64_t JournalWriter::drops() const {
  std::lock_guard lock(buffer_mutex_);
  return drops_;
}

}  // namespace amaius::journal
