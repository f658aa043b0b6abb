#include "detect/model_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>

namespace amaius {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path MakeModelFolder(const std::string& name, const std::string& model, bool in_subfolder) {
  fs::path folder = fs::temp_directory_path() / "amaius_model_files_test" / name;
  fs::remove_all(folder);
  const fs::path dir = in_subfolder ? folder / "zoo" : folder;
  fs::create_directories(dir);
  std::ofstream(dir / (model + ".cfg")) << "[net]\nwidth=320\nheight=320\n";
  std::ofstream(dir / (model + ".weights")) << "w";
  return folder;
}

class ModelFilesTest : public ::testing::Test {
 protected:
  void TearDown() override { unsetenv("AMAIUS_MODELS"); }
};

TEST_F(ModelFilesTest, SettingComesBeforeTheEnvironment) {
  const fs::path setting = MakeModelFolder("setting", "tiny", false);
  const fs::path env = MakeModelFolder("env", "tiny", false);
  setenv("AMAIUS_MODELS", env.c_str(), 1);
  EXPECT_EQ(FindModel("tiny", setting.string()).cfg, setting / "tiny.cfg");
  EXPECT_EQ(FindModel("tiny", "").cfg, env / "tiny.cfg");
}

TEST_F(ModelFilesTest, FindsModelsInASubfolder) {
  const fs::path folder = MakeModelFolder("nested", "tiny", true);
  const ModelFiles files = FindModel("tiny", folder.string());
  EXPECT_EQ(files.weights, folder / "zoo" / "tiny.weights");
  EXPECT_EQ(files.name, "tiny");
}

TEST_F(ModelFilesTest, FallsBackToTheNextFolder) {
  const fs::path empty = MakeModelFolder("empty", "other", false);
  const fs::path env = MakeModelFolder("env2", "tiny", false);
  setenv("AMAIUS_MODELS", env.c_str(), 1);
  EXPECT_EQ(FindModel("tiny", empty.string()).cfg, env / "tiny.cfg");
}

TEST_F(ModelFilesTest, MissingModelNamesEveryPathTried) {
  const fs::path setting = MakeModelFolder("missing", "other", false);
  setenv("AMAIUS_MODELS", "/nonexistent/env-models", 1);
  try {
    FindModel("yolov9", setting.string());
    FAIL() << "no error";
  } catch (const ModelNotFound& e) {
    EXPECT_THAT(e.what(), HasSubstr((setting / "yolov9.{cfg,weights}").string()));
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/env-models/yolov9.{cfg,weights}"));
    EXPECT_THAT(e.what(), HasSubstr(AMAIUS_MODEL_DIR));
    EXPECT_THAT(e.what(), HasSubstr("scripts/fetch-models"));
  }
}

TEST_F(ModelFilesTest, CfgPathTakesTheWeightsBesideIt) {
  const fs::path folder = MakeModelFolder("path", "tiny", false);
  EXPECT_EQ(FindModel((folder / "tiny.cfg").string(), "").weights, folder / "tiny.weights");
  fs::remove(folder / "tiny.weights");
  EXPECT_THROW(FindModel((folder / "tiny.cfg").string(), ""), ModelNotFound);
}

}  // namespace
}  // namespace amaius
