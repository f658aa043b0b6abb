#include "core/flat_json.h"

#include <fmt/format.h>

#include <cctype>

namespace amaius {
namespace {

class FlatJsonParser {
 public:
  FlatJsonParser(std::string_view text, size_t max_bytes) : text_(text), max_bytes_(max_bytes) {}

  FlatJson Parse() {
    FlatJson result;
    if (text_.size() > max_bytes_)
      return Fail(result, fmt::format("{} bytes, more than {}", text_.size(), max_bytes_));
    Skip();
    if (!Take('{')) return Fail(result, "expected '{'");
    Skip();
    if (Take('}')) return Finish(result);
    while (true) {
      Skip();
      std::string key, value;
      if (!String(key)) return Fail(result, "expected a member name");
      Skip();
      if (!Take(':')) return Fail(result, "expected ':' after \"" + key + "\"");
      Skip();
      if (!Value(value)) return Fail(result, "bad value for \"" + key + "\"");
      if (result.members.size() >= 64) return Fail(result, "more than 64 members");
      result.members[key] = value;
      Skip();
      if (Take('}')) return Finish(result);
      if (!Take(',')) return Fail(result, "expected ',' or '}'");
    }
  }

 private:
  FlatJson& Fail(FlatJson& result, const std::string& why) {
    result.members.clear();
    result.error = fmt::format("{} at byte {}", why, at_);
    return result;
  }
  FlatJson& Finish(FlatJson& result) {
    Skip();
    if (at_ != text_.size()) return Fail(result, "text after the object");
    return result;
  }
  void Skip() {
    while (at_ < text_.size() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r'))
      ++at_;
  }
  bool Take(char c) {
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  bool String(std::string& out) {
    if (!Take('"')) return false;
    while (at_ < text_.size()) {
      const char c = text_[at_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (at_ >= text_.size()) return false;
      const char escaped = text_[at_++];
      switch (escaped) {
        case '"':
        case '\\':
        case '/':
          out.push_back(escaped);
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'u':  // kept as written: amaius only reads ports and names
          if (text_.size() - at_ < 4) return false;
          for (size_t i = 0; i < 4; ++i) {
            if (!std::isxdigit(static_cast<unsigned char>(text_[at_ + i]))) return false;
          }
          out.append("\\u").append(text_.substr(at_, 4));
          at_ += 4;
          break;
        default:
          return false;
      }
    }
    return false;
  }
  bool Value(std::string& out) {
    if (at_ < text_.size() && text_[at_] == '"') return String(out);
    const size_t start = at_;
    while (at_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[at_])) ||
                                  text_[at_] == '-' || text_[at_] == '+' || text_[at_] == '.')) {
      ++at_;
    }
    out = std::string(text_.substr(start, at_ - start));
    return !out.empty();
  }

  std::string_view text_;
  size_t max_bytes_;
  size_t at_ = 0;
};

}  // namespace

FlatJson ParseFlatJson(std::string_view text, size_t max_bytes) {
  return FlatJsonParser(text, max_bytes).Parse();
}

std::string JsonString(std::string_view text, size_t max_bytes) {
  std::string out = "\"";
  for (const char c : text.substr(0, max_bytes)) {
    if (c == '"' || c == '\\') out.push_back('\\');
    if (static_cast<unsigned char>(c) >= 0x20) out.push_back(c);
  }
  return out + "\"";
}

}  // namespace amaius
