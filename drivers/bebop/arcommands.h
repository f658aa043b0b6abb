// ARCommands, the Bebop's command payloads: u8 project, u8 class, u16 LE command, then the
// arguments, little-endian (enum = i32, string NUL-terminated). The ids and argument lists of
// every command amaius speaks live in one table (arcommands.cc), from Parrot's arsdk-xml
// (common.xml is project 0, ardrone3.xml project 1).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace amaius {

enum class BebopCommand {
  kFlatTrim,
  kTakeOff,
  kPcmd,
  kLanding,
  kEmergency,
  kFlyingStateChanged,
  kPositionChanged,
  kSpeedChanged,
  kAttitudeChanged,
  kAltitudeChanged,
  kCameraOrientationV2,
  kVideoEnable,
  kVideoEnableChanged,
  kAllStates,
  kAllStatesChanged,
  kAllSettings,
  kAllSettingsChanged,
  kCurrentDate,
  kCurrentTime,
  kBatteryStateChanged,
};

enum class ArgType : uint8_t { kU8, kI8, kU16, kI16, kU32, kI32, kEnum, kFloat, kDouble, kString };

struct CommandSpec {
  BebopCommand command;
  const char* name;  // Class.Command as in arsdk-xml
  uint8_t project;
  uint8_t class_id;
  uint16_t command_id;
  std::vector<ArgType> args;
};

const std::vector<CommandSpec>& CommandTable();
const CommandSpec& Spec(BebopCommand command);

// Integers (all widths and enums), floating point (float and double) or strings.
using ArgValue = std::variant<int64_t, double, std::string>;

struct ArCommand {
  BebopCommand command;
  std::vector<ArgValue> args;

  int64_t Int(size_t i) const { return std::get<int64_t>(args.at(i)); }
  double Real(size_t i) const { return std::get<double>(args.at(i)); }
  const std::string& Text(size_t i) const { return std::get<std::string>(args.at(i)); }
};

// The payload of a command. Throws std::invalid_argument when the arguments do not match the
// table (count, kind, or an integer out of its type's range).
std::vector<uint8_t> EncodeCommand(BebopCommand command, const std::vector<ArgValue>& args = {});

enum class DecodeStatus { kOk, kUnknown, kMalformed };

struct DecodeResult {
  DecodeStatus status = DecodeStatus::kMalformed;
  std::optional<ArCommand> command;  // set when kOk
  std::string error;                 // why, when not kOk
};

// Decodes one payload. Commands outside the table are kUnknown (the drone sends many amaius does
// not use); a payload shorter than its arguments or a string without its NUL is kMalformed.
// Bytes after the last known argument are ignored (newer firmware may append arguments).
DecodeResult DecodeCommand(std::span<const uint8_t> payload);

}  // namespace amaius
