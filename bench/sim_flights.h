// Simulator flights for the SLAM benches, rendered once into $TMPDIR/amaius-bench.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "sim/scene.h"
#include "sim/survey_render.h"

namespace amaius::bench {

inline std::filesystem::path BenchDir() {
  return std::filesystem::temp_directory_path() / "amaius-bench";
}

// A built-in scene's Tello flight (its first duration_s), rendered unless already there. The
// folder's name carries a hash of the scene file, so an edited scene is rendered anew.
inline std::filesystem::path RenderOnce(const std::string& scene_name, uint64_t seed,
                                        double duration_s) {
  const auto scene_file =
      std::filesystem::path(AMAIUS_SOURCE_DIR) / "sim/scenes" / (scene_name + ".yaml");
  std::ifstream in(scene_file, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto dir = BenchDir() / fmt::format("{}_{}_{:.0f}s_{:08x}", scene_name, seed, duration_s,
                                            std::hash<std::string>{}(text) & 0xffffffffu);
  if (std::filesystem::exists(dir / "meta.yaml")) return dir;
  const Scene scene = LoadScene(scene_file);
  SurveyRenderOptions options;
  options.seed = seed;
  options.duration_s = duration_s;
  RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir())),
               options, dir);
  return dir;
}

}  // namespace amaius::bench
