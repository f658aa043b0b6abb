// A passage's verdict for one mobility profile.
#pragma once

namespace amaius {

enum class Verdict { kPass, kPinch, kFail };

inline const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass:
      return "pass";
    case Verdict::kPinch:
      return "pinch";
    case Verdict::kFail:
      return "fail";
  }
  return "?";
}

}  // namespace amaius
