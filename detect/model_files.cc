#include "detect/model_files.h"

#include <fmt/format.h>

#include <cstdlib>

namespace amaius {
namespace {

namespace fs = std::filesystem;

bool HasBoth(const fs::path& cfg, const fs::path& weights) {
  std::error_code error;
  return fs::is_regular_file(cfg, error) && fs::is_regular_file(weights, error);
}

}  // namespace

std::vector<fs::path> ModelSearchPath(const std::string& model_dir_setting) {
  std::vector<fs::path> folders;
  if (!model_dir_setting.empty()) folders.emplace_back(model_dir_setting);
  if (const char* env = std::getenv("AMAIUS_MODELS"); env != nullptr && *env != '\0') {
    folders.emplace_back(env);
  }
  folders.emplace_back(AMAIUS_MODEL_DIR);
  return folders;
}

ModelFiles FindModel(const std::string& model, const std::string& model_dir_setting) {
  std::vector<std::string> tried;
  if (fs::path(model).extension() == ".cfg") {
    ModelFiles files{fs::path(model).stem().string(), model, fs::path(model).replace_extension(".weights")};
    if (HasBoth(files.cfg, files.weights)) return files;
    tried.push_back(files.cfg.string() + " + " + files.weights.string());
  } else {
    for (const fs::path& folder : ModelSearchPath(model_dir_setting)) {
      std::vector<fs::path> candidates{folder, folder / model};
      std::error_code error;
      for (const auto& entry : fs::directory_iterator(folder, error)) {
        if (entry.is_directory(error) && entry.path().filename() != model) {
          candidates.push_back(entry.path());
        }
      }
      for (const fs::path& dir : candidates) {
        ModelFiles files{model, dir / (model + ".cfg"), dir / (model + ".weights")};
        if (HasBoth(files.cfg, files.weights)) return files;
      }
      tried.push_back((folder / (model + ".{cfg,weights}")).string() + " (and its subfolders)");
    }
  }
  throw ModelNotFound(fmt::format(
      "detector model '{}' not found; tried:\n  {}\nRun scripts/fetch-models, set "
      "detector.model_dir or AMAIUS_MODELS to a folder holding {}.cfg and {}.weights, or pass "
      "--model PATH.cfg",
      model, fmt::join(tried, "\n  "), model, model));
}

}  // namespace amaius
