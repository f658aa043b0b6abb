// Mapping accuracy on the built-in scenes (3 seeds each, whole flights), ground-truth poses and
// oracle detections: objects (precision, recall, F1 at 0.5 m, duplicate rate) for both
// refinement modes side by side on the same volumes, and passages (clear-width error, verdict).
#include <fmt/format.h>

#include <cstdio>

#include "bench/sim_flights.h"
#include "daemon/map_runner.h"
#include "sim/map_file.h"
#include "sim/map_metrics.h"

int main() {
  using namespace amaius;
  const Settings settings = LoadSettings(DefaultConfigDir() / "amaius.yaml");
  const CameraProfile camera =
      LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()));
  std::printf("%-16s %4s  %-28s %-28s %s\n", "scene", "seed", "paper P/R/F1@0.5 dup",
              "amaius P/R/F1@0.5 dup", "passages: true -> estimated width (verdicts)");
  for (const char* scene : {"lab_room", "office_corridor", "narrow_passage"}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const auto dir = bench::RenderOnce(scene, seed, 60);
      const MapFile truth = ReadMapFile(dir / "objects.json");
      const MapRunOptions options = GroundTruthOptions(dir);
      const MapRun run = RunMapping(dir, settings, camera, options);
      std::string modes;
      for (const Refinement* r : {&run.map.paper, &run.map.amaius}) {
        const ObjectMetrics m =
            EvaluateObjects(truth, ObjectsAsMapFile(*r), settings.detector.obstacle_classes);
        const ThresholdScore& s = m.all.scores[1];
        modes += fmt::format("{:.2f}/{:.2f}/{:.2f} {:.3f} ({:>2})       ", s.precision, s.recall,
                             s.f1, m.duplicate_rate, m.all.estimated);
      }
      std::string passages;
      for (const PassageMatch& p : EvaluatePassages(truth, PassagesAsMapFile(run.map)).passages) {
        passages += p.found ? fmt::format(" {:.3f}->{:.3f} ({:+.3f}, {}->{})", p.true_width_m,
                                          p.estimated_width_m, p.error_m,
                                          VerdictName(WidthVerdict(p.true_width_m)),
                                          VerdictName(WidthVerdict(p.estimated_width_m)))
                            : fmt::format(" {:.3f} missed", p.true_width_m);
      }
      std::printf("%-16s %4llu  %s%s\n", scene, static_cast<unsigned long long>(seed),
                  modes.c_str(), passages.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
