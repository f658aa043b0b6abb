#include "detect/darknet_cfg.h"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace amaius {
namespace {

struct Section {
  std::string type;
  int line = 0;
  std::map<std::string, std::string> values;
};

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t\r");
  const size_t end = text.find_last_not_of(" \t\r");
  return begin == std::string::npos ? "" : text.substr(begin, end - begin + 1);
}

}  // namespace

DarknetCfg ReadDarknetCfg(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path.string());
  std::vector<Section> sections;
  std::string line;
  for (int number = 1; std::getline(file, line); ++number) {
    line = Trim(line.substr(0, line.find_first_of("#;")));
    if (line.empty()) continue;
    if (line.front() == '[' && line.back() == ']') {
      sections.push_back({line.substr(1, line.size() - 2), number, {}});
    } else if (const size_t equals = line.find('='); equals != std::string::npos && !sections.empty()) {
      sections.back().values[Trim(line.substr(0, equals))] = Trim(line.substr(equals + 1));
    } else {
      throw std::runtime_error(fmt::format("{}:{}: expected [section] or key=value", path.string(), number));
    }
  }
  if (sections.empty() || (sections[0].type != "net" && sections[0].type != "network")) {
    throw std::runtime_error(path.string() + ": the first section must be [net]");
  }
  auto integer = [&](const Section& section, const std::string& key, int fallback) {
    const auto it = section.values.find(key);
    if (it == section.values.end()) return fallback;
    try {
      return std::stoi(it->second);
    } catch (const std::logic_error&) {
      throw std::runtime_error(fmt::format("{}:{}: [{}] {}: expected an integer, got '{}'",
                                           path.string(), section.line, section.type, key, it->second));
    }
  };

  DarknetCfg cfg;
  cfg.input_size = {integer(sections[0], "width", 0), integer(sections[0], "height", 0)};
  cfg.channels = integer(sections[0], "channels", 3);
  if (cfg.input_size.width <= 0 || cfg.input_size.height <= 0) {
    throw std::runtime_error(path.string() + ": [net] needs width and height");
  }
  // Output channels of every layer, to size convolutions that follow routes.
  std::vector<int> channels_out;
  int channels = cfg.channels;
  for (size_t i = 1; i < sections.size(); ++i) {
    const Section& section = sections[i];
    const int index = static_cast<int>(i) - 1;
    if (section.type == "convolutional") {
      const int filters = integer(section, "filters", 1);
      const int size = integer(section, "size", 1);
      const int groups = std::max(1, integer(section, "groups", 1));
      const bool batch_norm = integer(section, "batch_normalize", 0) != 0;
      cfg.weight_count += (batch_norm ? 4 : 1) * static_cast<int64_t>(filters) +
                          static_cast<int64_t>(filters) * (channels / groups) * size * size;
      channels = filters;
    } else if (section.type == "route") {
      std::stringstream layers(section.values.count("layers") ? section.values.at("layers") : "");
      int sum = 0;
      for (std::string item; std::getline(layers, item, ',');) {
        int layer = 0;
        try {
          layer = std::stoi(item);
        } catch (const std::logic_error&) {
          layer = index;  // reported below
        }
        if (layer < 0) layer += index;
        if (layer < 0 || layer >= index) {
          throw std::runtime_error(fmt::format("{}:{}: [route] layer '{}' does not exist", path.string(),
                                               section.line, Trim(item)));
        }
        sum += channels_out[static_cast<size_t>(layer)];
      }
      channels = sum / std::max(1, integer(section, "groups", 1));
    } else if (section.type == "yolo" || section.type == "region") {
      ++cfg.yolo_layers;
    }
    channels_out.push_back(channels);
  }
  return cfg;
}

void CheckDarknetWeights(const DarknetCfg& cfg, const std::filesystem::path& weights) {
  std::error_code error;
  const auto bytes = std::filesystem::file_size(weights, error);
  if (error) throw std::runtime_error("cannot read " + weights.string());
  const auto floats = static_cast<uintmax_t>(cfg.weight_count) * 4;
  if (bytes != floats + 20 && bytes != floats + 16) {
    throw std::runtime_error(fmt::format(
        "{} has {} bytes but its cfg needs {} weights ({} bytes with the header): wrong or "
        "truncated weights file",
        weights.string(), bytes, cfg.weight_count, floats + 20));
  }
}

}  // namespace amaius
