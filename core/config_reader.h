// Reads YAML settings into plain structs and validates them: unknown keys, wrong types and
// out-of-range values become errors that name the file, the line, the key and what was expected.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace amaius {

// Every configuration problem; what() lists all of them, one per line.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses YAML text from source (a file name, for messages); empty text is an empty map.
// Throws ConfigError.
YAML::Node ParseYaml(const std::string& text, const std::string& source);

// Reads and parses a YAML file. Throws ConfigError.
YAML::Node LoadYamlFile(const std::filesystem::path& path);

// Applies "section.key=value" (value in YAML syntax) to root. Throws ConfigError.
// Returns the dotted key so readers can say the value came from the command line.
std::string ApplyOverride(YAML::Node& root, std::string_view assignment);

class ConfigReader {
 public:
  // source names the file in messages; overridden holds the keys set on the command line.
  ConfigReader(const YAML::Node& map, std::string source, std::set<std::string> overridden = {});

  // Each Read leaves value unchanged when the key is absent.
  void Read(std::string_view key, bool& value);
  void Read(std::string_view key, int& value, int min, int max);
  void Read(std::string_view key, double& value, double min, double max);
  void Read(std::string_view key, std::string& value);
  void ReadChoice(std::string_view key, std::string& value,
                  std::initializer_list<std::string_view> choices);
  void Read(std::string_view key, std::vector<std::string>& value);
  void Read(std::string_view key, std::vector<double>& value, size_t size);

  // A list of [x, y] pairs with at least min_count entries.
  void Read(std::string_view key, std::vector<Eigen::Vector2d>& points, size_t min_count);

  // Whether key is present (lists replace their defaults only then).
  bool Has(std::string_view key) {
    const YAML::Node node = Get(key);
    return node.IsDefined() && !node.IsNull();
  }
  // Reads a list of maps, item i with bind(ConfigReader&, size_t i); keys name items "key[i]".
  template <typename Bind>
  void List(std::string_view key, Bind&& bind) {
    const YAML::Node node = Get(key);
    if (!node.IsDefined() || node.IsNull()) return;
    if (!node.IsSequence()) {
      Error(node, key, "a list");
      return;
    }
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string item_key = std::string(key) + "[" + std::to_string(i) + "]";
      if (!node[i].IsMap()) {
        Error(node[i], item_key, "a map");
        continue;
      }
      ConfigReader child(shared_, node[i], FullKey(item_key));
      bind(child, i);
      child.CheckUnknownKeys();
    }
  }

  // Reads a nested map with bind(ConfigReader&).
  template <typename Bind>
  void Section(std::string_view key, Bind&& bind) {
    ConfigReader child = Child(key);
    if (!child.map_.IsMap()) return;
    bind(child);
    child.CheckUnknownKeys();
  }

  // Records an error for a check the reader cannot express (e.g. a matrix that is not a rotation).
  void Fail(std::string_view key, std::string_view expected);

  // Reports unknown keys at the top level and throws ConfigError if anything failed.
  void Finish();

 private:
  struct Shared {
    std::string source;
    std::set<std::string> overridden;
    std::vector<std::string> errors;
  };
  ConfigReader(std::shared_ptr<Shared> shared, const YAML::Node& map, std::string prefix);

  ConfigReader Child(std::string_view key);
  // The node for key, or an undefined node when absent; marks the key as known.
  YAML::Node Get(std::string_view key);
  std::string FullKey(std::string_view key) const;
  std::string Where(const YAML::Node& node, const std::string& full_key) const;
  void Error(const YAML::Node& node, std::string_view key, std::string_view expected);
  void CheckUnknownKeys();

  std::shared_ptr<Shared> shared_;
  YAML::Node map_;  // not a map when the section is absent
  std::string prefix_;
  std::set<std::string, std::less<>> known_;
};

}  // namespace amaius
