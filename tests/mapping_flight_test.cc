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

TEST(MappingOnSimulatedFlight, FindsTheBenchJudgesThePassageAndWritesTheExports) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("amaius-mapping-flight-{}", ::getpid());
  fs::remove_all(dir);
  const Scene scene = LoadScene(fs::path(AMAIUS_SOURCE_DIR) / "sim/scenes/narrow_passage.yaml");
  SurveyRenderOptions render;
  render.seed = 3;
  render.duration_s = 25;  // past the bench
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
  const auto bench =
      std::find_if(amaius.per_class.begin(), amaius.per_class.end(),
                   [](const ObjectClassMetrics& m) { return m.class_name == "bench"; });
  ASSERT_NE(bench, amaius.per_class.end());
  EXPECT_EQ(bench->scores[1].true_positives, 1);  // within 0.5 m
  EXPECT_LE(amaius.duplicate_rate, paper.duplicate_rate);
  EXPECT_GE(amaius.all.scores[1].f1, paper.all.scores[1].f1);

  // The passage fails (750 mm) and the map says so; the width within a regression bound (this
  // flight measured 653 mm; the bench's volume reaches too far into the passage).
  const PassageMetrics passages = EvaluatePassages(truth, PassagesAsMapFile(run.map));
  ASSERT_EQ(passages.passages.size(), 1u);
  ASSERT_TRUE(passages.passages[0].found);
  EXPECT_EQ(WidthVerdict(passages.passages[0].estimated_width_m), Verdict::kFail);
  EXPECT_LT(std::abs(passages.passages[0].error_m), 0.15);
  const PassageReport& route = run.map.access.passages.front();
  ASSERT_TRUE(route.declared);
  ASSERT_FALSE(route.limiters.empty());  // the bench narrows it
  const auto& limiter = run.map.amaius.objects.at(static_cast<size_t>(route.limiters[0].object));
  EXPECT_EQ(limiter.class_name, "bench");
  // Moving it would gain 0.45 m; the map's box holds only part of the bench (seen end-on),
  // so the rest of its points stay behind as structure: the gain is not asserted yet.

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
