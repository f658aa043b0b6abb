#include "daemon/command_line.h"

#include <fmt/format.h>

#include <charconv>
#include <optional>

namespace amaius {

CommandLine::CommandLine(std::string usage, std::string summary)
    : usage_(std::move(usage)), summary_(std::move(summary)) {
  Flag("help", "show this help and exit");
}

CommandLine& CommandLine::Flag(const std::string& name, const std::string& help) {
  specs_.push_back({name, "", help});
  return *this;
}

CommandLine& CommandLine::Option(const std::string& name, const std::string& value_name,
                                 const std::string& help, bool repeatable) {
  specs_.push_back({name, value_name, help, repeatable});
  return *this;
}

CommandLine& CommandLine::Positionals(const std::string& name, const std::string& help, int min,
                                      int max) {
  positional_name_ = name;
  positional_help_ = help;
  positional_min_ = min;
  positional_max_ = max;
  return *this;
}

const CommandLine::Spec* CommandLine::Find(const std::string& name) const {
  for (const Spec& spec : specs_) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

void CommandLine::Parse(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.size() < 3 || arg.rfind("--", 0) != 0) {
      positionals_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const size_t equals = name.find('='); equals != std::string::npos) {
      inline_value = name.substr(equals + 1);
      name.resize(equals);
    }
    const Spec* spec = Find(name);
    if (spec == nullptr) throw UsageError(fmt::format("unknown option --{}", name));
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError(fmt::format("--{} takes no value", name));
      values_[name].push_back("true");
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= args.size()) {
        throw UsageError(fmt::format("--{} needs a value ({})", name, spec->value_name));
      }
      inline_value = args[++i];
    }
    auto& values = values_[name];
    if (!values.empty() && !spec->repeatable) {
      throw UsageError(fmt::format("--{} given twice", name));
    }
    values.push_back(*inline_value);
  }
  if (Has("help")) return;
  const int count = static_cast<int>(positionals_.size());
  if (count < positional_min_ || (positional_max_ >= 0 && count > positional_max_)) {
    if (positional_max_ == 0) {
      throw UsageError(fmt::format("unexpected argument '{}'", positionals_.front()));
    }
    throw UsageError(fmt::format("expected {} {}", positional_min_ == positional_max_
                                                       ? std::to_string(positional_min_)
                                                       : fmt::format("at least {}", positional_min_),
                                 positional_name_));
  }
}

bool CommandLine::Has(const std::string& name) const { return values_.count(name) != 0; }

std::string CommandLine::Get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second.back();
}

std::vector<std::string> CommandLine::GetAll(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

int CommandLine::GetInt(const std::string& name, int fallback, int min, int max) const {
  if (!Has(name)) return fallback;
  const std::string text = Get(name);
  int value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() || value < min ||
      value > max) {
    throw UsageError(fmt::format("--{}: expected an integer in [{}, {}], got '{}'", name, min, max, text));
  }
  return value;
}

std::string CommandLine::Help() const {
  std::string text = fmt::format("usage: {}\n\n{}\n", usage_, summary_);
  if (!positional_name_.empty()) {
    text += fmt::format("\n  {:<26} {}\n", positional_name_, positional_help_);
  }
  text += "\noptions:\n";
  for (const Spec& spec : specs_) {
    const std::string left =
        spec.value_name.empty() ? "--" + spec.name : fmt::format("--{} {}", spec.name, spec.value_name);
    text += fmt::format("  {:<26} {}{}\n", left, spec.help, spec.repeatable ? " (repeatable)" : "");
  }
  return text;
}

}  // namespace amaius
