#include "drivers/bebop/arcommands.h"

#include <fmt/format.h>

#include <cstring>
#include <limits>
#include <stdexcept>

namespace amaius {
namespace {

using A = ArgType;

size_t Width(ArgType type) {
  switch (type) {
    case A::kU8:
    case A::kI8:
      return 1;
    case A::kU16:
    case A::kI16:
      return 2;
    case A::kU32:
    case A::kI32:
    case A::kEnum:
    case A::kFloat:
      return 4;
    case A::kDouble:
      return 8;
    case A::kString:
      return 0;
  }
  return 0;
}

bool Signed(ArgType type) {
  return type == A::kI8 || type == A::kI16 || type == A::kI32 || type == A::kEnum;
}

void PutLe(std::vector<uint8_t>& out, uint64_t bits, size_t bytes) {
  for (size_t i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(bits >> (8 * i)));
}

uint64_t GetLe(const uint8_t* in, size_t bytes) {
  uint64_t bits = 0;
  for (size_t i = 0; i < bytes; ++i) bits |= static_cast<uint64_t>(in[i]) << (8 * i);
  return bits;
}

}  // namespace

const std::vector<CommandSpec>& CommandTable() {
  // PCMD's last argument is timestampAndSeqNum in current arsdk-xml; older clients send a float
  // psi there (node-bebop 0.6.0). Both are 4 bytes; amaius sends the u32.
  static const std::vector<CommandSpec> table = {
      {BebopCommand::kFlatTrim, "Piloting.FlatTrim", 1, 0, 0, {}},
      {BebopCommand::kTakeOff, "Piloting.TakeOff", 1, 0, 1, {}},
      {BebopCommand::kPcmd,
       "Piloting.PCMD",
       1,
       0,
       2,
       {A::kU8, A::kI8, A::kI8, A::kI8, A::kI8, A::kU32}},
      {BebopCommand::kLanding, "Piloting.Landing", 1, 0, 3, {}},
      {BebopCommand::kEmergency, "Piloting.Emergency", 1, 0, 4, {}},
      {BebopCommand::kFlyingStateChanged, "PilotingState.FlyingStateChanged", 1, 4, 1, {A::kEnum}},
      {BebopCommand::kPositionChanged,
       "PilotingState.PositionChanged",
       1,
       4,
       4,
       {A::kDouble, A::kDouble, A::kDouble}},
      {BebopCommand::kSpeedChanged,
       "PilotingState.SpeedChanged",
       1,
       4,
       5,
       {A::kFloat, A::kFloat, A::kFloat}},
      {BebopCommand::kAttitudeChanged,
       "PilotingState.AttitudeChanged",
       1,
       4,
       6,
       {A::kFloat, A::kFloat, A::kFloat}},
      {BebopCommand::kAltitudeChanged, "PilotingState.AltitudeChanged", 1, 4, 8, {A::kDouble}},
      {BebopCommand::kCameraOrientationV2, "Camera.OrientationV2", 1, 1, 1, {A::kFloat, A::kFloat}},
      {BebopCommand::kVideoEnable, "MediaStreaming.VideoEnable", 1, 21, 0, {A::kU8}},
      {BebopCommand::kVideoEnableChanged,
       "MediaStreamingState.VideoEnableChanged",
       1,
       22,
       0,
       {A::kEnum}},
      {BebopCommand::kAllStates, "Common.AllStates", 0, 4, 0, {}},
      {BebopCommand::kAllStatesChanged, "CommonState.AllStatesChanged", 0, 5, 0, {}},
      {BebopCommand::kAllSettings, "Settings.AllSettings", 0, 2, 0, {}},
      {BebopCommand::kAllSettingsChanged, "SettingsState.AllSettingsChanged", 0, 3, 0, {}},
      {BebopCommand::kCurrentDate, "Common.CurrentDate", 0, 4, 1, {A::kString}},
      {BebopCommand::kCurrentTime, "Common.CurrentTime", 0, 4, 2, {A::kString}},
      {BebopCommand::kBatteryStateChanged, "CommonState.BatteryStateChanged", 0, 5, 1, {A::kU8}},
  };
  return table;
}

const CommandSpec& Spec(BebopCommand command) {
  for (const CommandSpec& spec : CommandTable()) {
    if (spec.command == command) return spec;
  }
  throw std::logic_error("a BebopCommand without a table row");
}

std::vector<uint8_t> EncodeCommand(BebopCommand command, const std::vector<ArgValue>& args) {
  const CommandSpec& spec = Spec(command);
  if (args.size() != spec.args.size()) {
    throw std::invalid_argument(
        fmt::format("{}: {} arguments, expected {}", spec.name, args.size(), spec.args.size()));
  }
  std::vector<uint8_t> out = {spec.project, spec.class_id, static_cast<uint8_t>(spec.command_id),
                              static_cast<uint8_t>(spec.command_id >> 8)};
  for (size_t i = 0; i < args.size(); ++i) {
    const ArgType type = spec.args[i];
    const auto wrong = [&](const char* what) {
      return std::invalid_argument(fmt::format("{}: argument {} {}", spec.name, i, what));
    };
    if (type == A::kString) {
      const auto* text = std::get_if<std::string>(&args[i]);
      if (!text) throw wrong("must be a string");
      out.insert(out.end(), text->begin(), text->end());
      out.push_back(0);
    } else if (type == A::kFloat || type == A::kDouble) {
      const auto* value = std::get_if<double>(&args[i]);
      if (!value) throw wrong("must be a number");
      if (type == A::kFloat) {
        const float f = static_cast<float>(*value);
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        PutLe(out, bits, 4);
      } else {
        uint64_t bits;
        std::memcpy(&bits, &*value, 8);
        PutLe(out, bits, 8);
      }
    } else {
      const auto* value = std::get_if<int64_t>(&args[i]);
      if (!value) throw wrong("must be an integer");
      const size_t bits = 8 * Width(type);
      const int64_t low = Signed(type) ? -(int64_t{1} << (bits - 1)) : 0;
      const int64_t high = Signed(type) ? (int64_t{1} << (bits - 1)) - 1 : (int64_t{1} << bits) - 1;
      if (*value < low || *value > high) throw wrong("out of range");
      PutLe(out, static_cast<uint64_t>(*value), Width(type));
    }
  }
  return out;
}

DecodeResult DecodeCommand(std::span<const uint8_t> payload) {
  DecodeResult result;
  if (payload.size() < 4) {
    result.error = fmt::format("{} bytes, less than a command header", payload.size());
    return result;
  }
  const uint16_t id = static_cast<uint16_t>(payload[2] | payload[3] << 8);
  const CommandSpec* spec = nullptr;
  for (const CommandSpec& row : CommandTable()) {
    if (row.project == payload[0] && row.class_id == payload[1] && row.command_id == id)
      spec = &row;
  }
  if (!spec) {
    result.status = DecodeStatus::kUnknown;
    result.error = fmt::format("command {}.{}.{} not in the table", payload[0], payload[1], id);
    return result;
  }
  ArCommand command{spec->command, {}};
  size_t offset = 4;
  for (size_t i = 0; i < spec->args.size(); ++i) {
    const ArgType type = spec->args[i];
    const uint8_t* at = payload.data() + offset;
    const size_t left = payload.size() - offset;
    if (type == A::kString) {
      const void* nul = std::memchr(at, 0, left);
      if (!nul) {
        result.error = fmt::format("{}: argument {} has no NUL", spec->name, i);
        return result;
      }
      const size_t length = static_cast<size_t>(static_cast<const uint8_t*>(nul) - at);
      command.args.emplace_back(std::string(reinterpret_cast<const char*>(at), length));
      offset += length + 1;
      continue;
    }
    const size_t width = Width(type);
    if (left < width) {
      result.error =
          fmt::format("{}: argument {} needs {} bytes, {} left", spec->name, i, width, left);
      return result;
    }
    const uint64_t bits = GetLe(at, width);
    if (type == A::kFloat) {
      float f;
      const uint32_t narrow = static_cast<uint32_t>(bits);
      std::memcpy(&f, &narrow, 4);
      command.args.emplace_back(static_cast<double>(f));
    } else if (type == A::kDouble) {
      double d;
      std::memcpy(&d, &bits, 8);
      command.args.emplace_back(d);
    } else if (Signed(type)) {
      const uint64_t sign = uint64_t{1} << (8 * width - 1);
      command.args.emplace_back(static_cast<int64_t>((bits ^ sign) - sign));
    } else {
      command.args.emplace_back(static_cast<int64_t>(bits));
    }
    offset += width;
  }
  result.status = DecodeStatus::kOk;
  result.command = std::move(command);
  return result;
}

}  // namespace amaius
