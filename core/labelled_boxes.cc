#include "core/labelled_boxes.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace amaius {

std::vector<GroundTruthBox> ReadGroundTruthCsv(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path.string());
  std::string line;
  std::getline(file, line);
  if (line.rfind("image,class,x,y,w,h", 0) != 0) {
    throw std::runtime_error(path.string() + ":1: expected the header image,class,x,y,w,h,...");
  }
  std::vector<GroundTruthBox> boxes;
  for (int number = 2; std::getline(file, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    try {
      if (fields.size() < 6) throw std::invalid_argument("too few columns");
      boxes.push_back({fields[0], fields[1],
                       cv::Rect2f(std::stof(fields[2]), std::stof(fields[3]),
                                  std::stof(fields[4]), std::stof(fields[5])),
                       fields.size() >= 12 && fields[11] == "1"});
    } catch (const std::logic_error&) {
      throw std::runtime_error(fmt::format("{}:{}: malformed row '{}'", path.string(), number, line));
    }
  }
  return boxes;
}

}  // namespace amaius
