#include "drivers/tello/tello_state.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <map>

namespace amaius {
namespace {

constexpr double kDegree = M_PI / 180.0;

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r' ||
                           text.back() == '\n')) {
    text.remove_suffix(1);
  }
  return text;
}

bool ToDouble(std::string_view text, double& out) {
  const auto result = std::from_chars(text.data(), text.data() + text.size(), out);
  return result.ec == std::errc() && result.ptr == text.data() + text.size() && std::isfinite(out);
}

double VelocityScale(TelloVelocityUnit unit) {  // metres per second of one wire unit
  return unit == TelloVelocityUnit::kDecimetresPerSecond ? 0.1 : 0.01;
}

}  // namespace

TelloParseResult ParseTelloState(std::string_view datagram) {
  if (datagram.size() > 1024) return {std::nullopt, "longer than any state string"};
  std::map<std::string_view, std::string_view> fields;
  while (!datagram.empty()) {
    const size_t end = datagram.find(';');
    const std::string_view pair = Trim(datagram.substr(0, end));
    datagram = end == std::string_view::npos ? std::string_view() : datagram.substr(end + 1);
    if (pair.empty()) continue;
    const size_t colon = pair.find(':');
    if (colon == std::string_view::npos) continue;  // e.g. a lone "ok"
    fields[Trim(pair.substr(0, colon))] = Trim(pair.substr(colon + 1));
  }
  TelloState state;
  std::string error;
  auto number = [&](std::string_view key, auto& out, bool required) {
    const auto it = fields.find(key);
    if (it == fields.end()) {
      if (required && error.empty()) error = fmt::format("no '{}'", key);
      return;
    }
    double value = 0;
    if (!ToDouble(it->second, value) || std::abs(value) > 1e7) {
      if (error.empty()) error = fmt::format("'{}' is not a number: '{}'", key, it->second);
      return;
    }
    using T = std::remove_reference_t<decltype(out)>;
    out = static_cast<T>(std::is_integral_v<T> ? std::lround(value) : value);
  };
  number("pitch", state.pitch_deg, true);
  number("roll", state.roll_deg, true);
  number("yaw", state.yaw_deg, true);
  number("vgx", state.vgx, true);
  number("vgy", state.vgy, true);
  number("vgz", state.vgz, true);
  number("h", state.h_cm, true);
  number("bat", state.battery_percent, true);
  number("templ", state.templ_c, false);
  number("temph", state.temph_c, false);
  number("tof", state.tof_cm, false);
  number("baro", state.baro_m, false);
  number("time", state.motor_time_s, false);
  number("agx", state.agx_mg, false);
  number("agy", state.agy_mg, false);
  number("agz", state.agz_mg, false);
  if (fields.count("mid") != 0) {
    int mid = -1;
    number("mid", mid, false);
    state.mission_pad = mid;
  }
  if (!error.empty()) return {std::nullopt, error};
  return {state, ""};
}

std::string FormatTelloState(const TelloState& s) {
  std::string text;
  if (s.mission_pad) text = fmt::format("mid:{};x:-100;y:-100;z:-100;mpry:-1,-1,-1;", *s.mission_pad);
  text += fmt::format(
      "pitch:{};roll:{};yaw:{};vgx:{};vgy:{};vgz:{};templ:{};temph:{};tof:{};h:{};bat:{};"
      "baro:{:.2f};time:{};agx:{:.2f};agy:{:.2f};agz:{:.2f};\r\n",
      s.pitch_deg, s.roll_deg, s.yaw_deg, s.vgx, s.vgy, s.vgz, s.templ_c, s.temph_c, s.tof_cm,
      s.h_cm, s.battery_percent, s.baro_m, s.motor_time_s, s.agx_mg, s.agy_mg, s.agz_mg);
  return text;
}

TelemetrySample ToTelemetry(const TelloState& state, Timestamp arrival, TelloVelocityUnit unit) {
  TelemetrySample sample;
  sample.t = arrival;
  const double scale = VelocityScale(unit);
  sample.velocity_forward_m_s = state.vgx * scale;
  sample.velocity_left_m_s = -state.vgy * scale;
  sample.velocity_up_m_s = -state.vgz * scale;
  sample.roll_rad = state.roll_deg * kDegree;
  sample.pitch_rad = -state.pitch_deg * kDegree;
  sample.yaw_rad = -state.yaw_deg * kDegree;
  sample.height_m = state.h_cm * 0.01;
  if (state.tof_cm > 0 && state.tof_cm < kTelloTofOutOfRangeCm) sample.range_m = state.tof_cm * 0.01;
  sample.battery_percent = state.battery_percent;
  sample.flying_state = state.motor_time_s > 0 || state.h_cm > 0 ? FlyingState::kFlying : FlyingState::kLanded;
  return sample;
}

TelloState ToTelloState(const TelemetrySample& sample, TelloVelocityUnit unit) {
  TelloState state;
  const double scale = VelocityScale(unit);
  state.vgx = static_cast<int>(std::lround(sample.velocity_forward_m_s / scale));
  state.vgy = static_cast<int>(std::lround(-sample.velocity_left_m_s / scale));
  state.vgz = static_cast<int>(std::lround(-sample.velocity_up_m_s / scale));
  state.roll_deg = static_cast<int>(std::lround(sample.roll_rad / kDegree));
  state.pitch_deg = static_cast<int>(std::lround(-sample.pitch_rad / kDegree));
  // The Tello reports yaw in -180..180.
  state.yaw_deg = static_cast<int>(std::lround(std::remainder(-sample.yaw_rad, 2 * M_PI) / kDegree));
  state.h_cm = static_cast<int>(std::lround(sample.height_m * 100));
  state.tof_cm = sample.range_m ? static_cast<int>(std::lround(*sample.range_m * 100)) : 6553;
  state.battery_percent = static_cast<int>(std::lround(sample.battery_percent));
  state.templ_c = 62;
  state.temph_c = 65;
  state.agz_mg = -1000;
  return state;
}

}  // namespace amaius
