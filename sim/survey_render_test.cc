// A render is a function of its scene and seed: every file the same bytes each time, also when
// two renders run at once (tests and benchmarks render their flights afresh and compare runs).
#include "sim/survey_render.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "core/settings.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

std::string Bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SurveyRender, TheSameSeedGivesTheSameBytesEvenWhenRendersRunAtOnce) {
  const Scene scene = LoadScene(fs::path(AMAIUS_SOURCE_DIR) / "sim/scenes/lab_room.yaml");
  const CameraProfile camera =
      LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()));
  SurveyRenderOptions options;
  options.seed = 5;
  options.duration_s = 4;
  const fs::path root = fs::temp_directory_path() / fmt::format("amaius-render-{}", ::getpid());
  fs::remove_all(root);
  std::thread other([&] { RenderSurvey(scene, camera, options, root / "a"); });
  RenderSurvey(scene, camera, options, root / "b");
  other.join();
  int files = 0;
  for (const auto& entry : fs::directory_iterator(root / "a")) {
    ++files;
    const std::string a = Bytes(entry.path());
    ASSERT_FALSE(a.empty()) << entry.path();
    EXPECT_TRUE(a == Bytes(root / "b" / entry.path().filename())) << entry.path().filename();
  }
  EXPECT_GE(files, 6);
  fs::remove_all(root);
}

}  // namespace
}  // namespace amaius
