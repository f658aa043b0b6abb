// Finds a Darknet model's files. Lookup order for a model NAME: the detector.model_dir setting,
// then $AMAIUS_MODELS, then the project's models/ folder; each folder is searched for
// NAME.cfg + NAME.weights, directly and in NAME/ or any one subfolder. A model given as a path
// to a .cfg takes NAME.weights beside it.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace amaius {

struct ModelFiles {
  std::string name;
  std::filesystem::path cfg;
  std::filesystem::path weights;
};

// Thrown when no folder holds the model; what() names every path tried and how to fix it.
class ModelNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The folders searched for a model, in order (empty settings are skipped).
std::vector<std::filesystem::path> ModelSearchPath(const std::string& model_dir_setting);

ModelFiles FindModel(const std::string& model, const std::string& model_dir_setting);

}  // namespace amaius
