// Mapping end to end on a simulated flight through the narrow passage, with ground-truth poses
// and oracle detections, through the runner that `amaius map` uses; then scored with the
// evaluators of `amaius eval objects` and `amaius eval passages`.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "daemon/map_runner.h"
#include "sim/map_file.h"
#include "sim/map_metrics.h"
#include "sim/scene.h"
#include "sim/survey_render.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

TEST(MappingOnSimulatedFlight, FindsTheChairsJudgesThePassageAndWritesTheExports) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("amaius-mapping-flight-{}", ::getpid());
  fs::remove_all(dir);
  const Scene scene = LoadScene(fs::path(AMAIUS_SOURCE_DIR) / "sim/scenes/narrow_passage.yaml");
  SurveyRenderOptions render;
  render.seed = 3;
  render.duration_s = 25;  // past the chairs
  const fs::path config = AMAIUS_CONFIG_DIR;
  const CameraProfile camera = LoadCameraProfile(ResolveCameraProfilePath("tello", config));
  RenderSurvey(scene, camera, render, dir);

  const Settings settings = LoadSettings(config / "amaius.yaml");
  const MapRunOptions options = GroundTruthOptions(dir);
  const MapRun run = RunMapping(dir, settings, camera, options);
  EXPECT_GT(run.map.volumes.volumes, 50);
  EXPECT_EQ(run.map.paper.stages.raw, run.map.amaius.stages.raw);  // the same volumes, both ways

  const MapFile truth = ReadMapFile(dir / "objects.json");
  const auto& classes = settings.detector.obstacle_classes;
  const ObjectMetrics amaius = EvaluateObjects(truth, ObjectsAsMapFile(run.map.amaius), classes);
  const ObjectMetrics paper = EvaluateObjects(truth, ObjectsAsMapFile(run.map.paper), classes);
  const auto chairs =
      std::find_if(amaius.per_class.begin(), amaius.per_class.end(),
                   [](const ObjectClassMetrics& m) { return m.class_name == "chair"; });
  ASSERT_NE(chairs, amaius.per_class.end());
  EXPECT_EQ(chairs->scores[1].true_positives, 2);  // within 0.5 m
  EXPECT_LE(amaius.duplicate_rate, paper.duplicate_rate);
  EXPECT_GE(amaius.all.scores[1].f1, paper.all.scores[1].f1);

  // The passage fails (750 mm) and the map says so, its width within a regression bound.
  const PassageMetrics passages = EvaluatePassages(truth, PassagesAsMapFile(run.map));
  ASSERT_EQ(passages.passages.size(), 1u);
  ASSERT_TRUE(passages.passages[0].found);
  EXPECT_EQ(WidthVerdict(passages.passages[0].estimated_width_m), Verdict::kFail);
  EXPECT_LT(std::abs(passages.passages[0].error_m), 0.15);
  const PassageReport& route = run.map.access.passages.front();
  ASSERT_TRUE(route.declared);
  ASSERT_FALSE(route.limiters.empty());  // a chair narrows it
  const auto& limiter = run.map.amaius.objects.at(static_cast<size_t>(route.limiters[0].object));
  EXPECT_EQ(limiter.class_name, "chair");

  WriteSurvey(run.map, run.meta, settings.mapping, dir / "out");
  const MapFile report = ReadMapFile(dir / "out/report.json");  // what `amaius eval` reads
  EXPECT_EQ(report.objects.size(), run.map.amaius.objects.size());
  for (const char* file : {"map.ply", "floorplan.svg", "floorplan.png", "occupancy.pgm",
                           "occupancy.yaml", "map.geojson"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / file)) << file;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace amaius
