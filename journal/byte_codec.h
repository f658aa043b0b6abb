// Little-endian encoding of the journal's fields. ByteReader checks every read against what is
// left and throws JournalFormatError, so a damaged payload is refused, never misread.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace amaius::journal {

struct JournalFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}

  template <typename T>
  requires std::is_arithmetic_v<T>
  void Put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));  // the platforms amaius runs on are little-endian
    out_.append(bytes, sizeof(T));
  }
  void PutString(const std::string& text) {
    Put(static_cast<uint32_t>(text.size()));
    out_.append(text);
  }

 private:
  std::string& out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}

  template <typename T>
  requires std::is_arithmetic_v<T> T Get() {
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  std::string GetString() {
    const uint32_t size = Get<uint32_t>();
    Need(size);
    std::string text(reinterpret_cast<const char*>(bytes_.data() + offset_), size);
    offset_ += size;
    return text;
  }
  // A count of items of at least item_bytes each, checked against what is left.
  size_t GetCount(size_t item_bytes) {
    const uint32_t count = Get<uint32_t>();
    if (item_bytes > 0 && count > (bytes_.size() - offset_) / item_bytes)
      throw JournalFormatError("a count of " + std::to_string(count) +
                               " items is more than the record holds");
    return count;
  }
  size_t left() const { return bytes_.size() - offset_; }

 private:
  void Need(size_t n) const {
    if (n > bytes_.size() - offset_)
      throw JournalFormatError("the record ends " + std::to_string(n - (bytes_.size() - offset_)) +
                               " bytes early");
  }
  std::span<const uint8_t> bytes_;
  size_t offset_ = 0;
};

}  // namespace amaius::journal
