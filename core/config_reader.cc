#include "core/config_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

namespace amaius {
namespace {

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
  if (node.IsSequence()) return "a list";
  return "a map";
}

template <typename T>
bool Decode(const YAML::Node& node, T& out) {
  return node.IsScalar() && YAML::convert<T>::decode(node, out);
}

std::string Join(const std::vector<std::string>& lines) {
  std::string all;
  for (const auto& line : lines) {
    if (!all.empty()) all += '\n';
    all += line;
  }
  return all;
}

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}: invalid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ConfigError(fmt::format("{}:{}: expected a map of settings, got {}", source,
                                  root.Mark().line + 1, Describe(root)));
  }
  return root;
}

YAML::Node LoadYamlFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::string text;
  if (file) text.assign(std::istreambuf_iterator<char>(file), {});
  if (!file.is_open() || file.bad() || std::filesystem::is_directory(path)) {
    throw ConfigError(fmt::format("{}: cannot read the file", path.string()));
  }
  return ParseYaml(text, path.string());
}

std::string ApplyOverride(YAML::Node& root, std::string_view assignment) {
  const size_t equals = assignment.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw ConfigError(fmt::format("command line: '{}': expected KEY=VALUE", assignment));
  }
  std::string key(assignment.substr(0, equals));
  const std::string text(assignment.substr(equals + 1));
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("command line: {}: invalid value '{}': {}", key, text, e.msg));
  }
  std::vector<std::string> parts;
  std::stringstream stream(key);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  // YAML::Node assignment rebinds handles, so walk with fresh lookups instead of a cursor.
  std::vector<YAML::Node> path{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = path.back()[parts[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap()) {
      throw ConfigError(fmt::format("command line: {}: '{}' is not a section", key, parts[i]));
    }
    if (!next.IsMap()) path.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
    path.push_back(path.back()[parts[i]]);
  }
  path.back()[parts.back()] = value;
  return key;
}

ConfigReader::ConfigReader(const YAML::Node& map, std::string source, std::set<std::string> overridden)
    : shared_(std::make_shared<Shared>(Shared{std::move(source), std::move(overridden), {}})),
      map_(map) {}

ConfigReader::ConfigReader(std::shared_ptr<Shared> shared, const YAML::Node& map, std::string prefix)
    : shared_(std::move(shared)), map_(map), prefix_(std::move(prefix)) {}

std::string ConfigReader::FullKey(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : fmt::format("{}.{}", prefix_, key);
}

std::string ConfigReader::Where(const YAML::Node& node, const std::string& full_key) const {
  for (std::string key = full_key;; key = key.substr(0, key.rfind('.'))) {
    if (shared_->overridden.count(key) != 0) return "command line";
    if (key.find('.') == std::string::npos) break;
  }
  const int line = node.IsDefined() ? node.Mark().line : -1;
  return line >= 0 ? fmt::format("{}:{}", shared_->source, line + 1) : shared_->source;
}

void ConfigReader::Error(const YAML::Node& node, std::string_view key, std::string_view expected) {
  const std::string full_key = FullKey(key);
  shared_->errors.push_back(fmt::format("{}: {}: expected {}, got {}", Where(node, full_key),
                                        full_key, expected, Describe(node)));
}

void ConfigReader::Fail(std::string_view key, std::string_view expected) {
  Error(Get(key), key, expected);
}

YAML::Node ConfigReader::Get(std::string_view key) {
  known_.emplace(key);
  if (!map_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  // operator[] on a const node never inserts.
  const YAML::Node& map = map_;
  return map[std::string(key)];
}

ConfigReader ConfigReader::Child(std::string_view key) {
  YAML::Node node = Get(key);
  // An absent key is an invalid node: test IsDefined before anything else.
  if (!node.IsDefined() || node.IsNull()) return ConfigReader(shared_, YAML::Node(), FullKey(key));
  if (!node.IsMap()) {
    Error(node, key, "a map");
    return ConfigReader(shared_, YAML::Node(), FullKey(key));
  }
  return ConfigReader(shared_, node, FullKey(key));
}

void ConfigReader::Read(std::string_view key, bool& value) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  if (!Decode(node, value)) Error(node, key, "true or false");
}

void ConfigReader::Read(std::string_view key, int& value, int min, int max) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  int decoded = 0;
  if (!Decode(node, decoded) || decoded < min || decoded > max) {
    Error(node, key, fmt::format("an integer in [{}, {}]", min, max));
    return;
  }
  value = decoded;
}

void ConfigReader::Read(std::string_view key, double& value, double min, double max) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  double decoded = 0;
  if (!Decode(node, decoded) || !(decoded >= min && decoded <= max)) {
    Error(node, key, fmt::format("a number in [{}, {}]", min, max));
    return;
  }
  value = decoded;
}

void ConfigReader::Read(std::string_view key, std::string& value) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  if (node.IsNull()) {
    value.clear();
  } else if (node.IsScalar()) {
    value = node.Scalar();
  } else {
    Error(node, key, "a string");
  }
}

void ConfigReader::ReadChoice(std::string_view key, std::string& value,
                              std::initializer_list<std::string_view> choices) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  if (node.IsScalar()) {
    for (std::string_view choice : choices) {
      if (node.Scalar() == choice) {
        value = node.Scalar();
        return;
      }
    }
  }
  Error(node, key, fmt::format("one of {}", fmt::join(choices, ", ")));
}

void ConfigReader::Read(std::string_view key, std::vector<std::string>& value) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  if (!node.IsSequence()) {
    Error(node, key, "a list of strings");
    return;
  }
  std::vector<std::string> decoded;
  for (const YAML::Node& item : node) {
    if (!item.IsScalar()) {
      Error(item, key, "a list of strings");
      return;
    }
    decoded.push_back(item.Scalar());
  }
  value = std::move(decoded);
}

void ConfigReader::Read(std::string_view key, std::vector<double>& value, size_t size) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  const std::string expected = fmt::format("a list of {} finite numbers", size);
  if (!node.IsSequence() || node.size() != size) {
    Error(node, key, expected);
    return;
  }
  std::vector<double> decoded;
  for (const YAML::Node& item : node) {
    double number = 0;
    if (!Decode(item, number) || !std::isfinite(number)) {
      Error(item, key, expected);
      return;
    }
    decoded.push_back(number);
  }
  value = std::move(decoded);
}

void ConfigReader::Read(std::string_view key, std::vector<Eigen::Vector2d>& points,
                        size_t min_count) {
  const YAML::Node node = Get(key);
  if (!node.IsDefined()) return;
  const std::string expected = fmt::format("a list of at least {} [x, y] pairs", min_count);
  if (!node.IsSequence() || node.size() < min_count) {
    Error(node, key, expected);
    return;
  }
  std::vector<Eigen::Vector2d> decoded;
  for (const YAML::Node& item : node) {
    double x = 0, y = 0;
    if (!item.IsSequence() || item.size() != 2 || !Decode(item[0], x) || !Decode(item[1], y) ||
        !std::isfinite(x) || !std::isfinite(y)) {
      Error(item, key, expected);
      return;
    }
    decoded.emplace_back(x, y);
  }
  points = std::move(decoded);
}

void ConfigReader::CheckUnknownKeys() {
  if (!map_.IsMap()) return;
  for (const auto& entry : map_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (known_.count(key) != 0) continue;
    std::vector<std::string> known(known_.begin(), known_.end());
    shared_->errors.push_back(fmt::format("{}: unknown key '{}' (expected one of: {})",
                                          Where(entry.first, FullKey(key)), FullKey(key),
                                          fmt::join(known, ", ")));
  }
}

void ConfigReader::Finish() {
  CheckUnknownKeys();
  if (!shared_->errors.empty()) throw ConfigError(Join(shared_->errors));
}

}  // namespace amaius
