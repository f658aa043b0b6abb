// Simulator rendering speed at 960x720 (Tello) on one core, per built-in scene: rasterising,
// the lens distortion remap, and the image effects, separately and together.
#include <opencv2/core/utility.hpp>

#include "bench/bench_util.h"
#include "core/camera_profile.h"
#include "core/settings.h"
#include "sim/distorted_camera.h"
#include "sim/flight.h"
#include "sim/image_effects.h"
#include "sim/rasterizer.h"
#include "sim/scene_mesh.h"

namespace amaius {
namespace {

struct Setup {
  Scene scene;
  Mesh mesh;
  CameraProfile camera;
};

const Setup& SceneSetup(const std::string& name) {
  static std::map<std::string, Setup> setups;
  auto it = setups.find(name);
  if (it != setups.end()) return it->second;
  Setup setup;
  setup.scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + name + ".yaml");
  setup.mesh = BuildSceneMesh(setup.scene, ObjectPhotos(DataDir() / "detection"));
  setup.camera = LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()));
  return setups.emplace(name, std::move(setup)).first->second;
}

enum Stage { kRasterise = 1, kDistort = 2, kEffects = 4, kAll = 7 };

void Render(benchmark::State& state, const char* scene_name, int stages) {
  cv::setNumThreads(1);
  const Setup& setup = SceneSetup(scene_name);
  const Flight flight(setup.scene.flight, setup.scene.wobble, 1);
  const DistortedCamera camera(setup.camera);
  Rasterizer rasterizer(camera.canvas());
  ImageEffects effects(cv::Size(setup.camera.width_px, setup.camera.height_px), {}, 1);
  cv::Mat canvas, depth, bgr;
  rasterizer.Render(setup.mesh, Eigen::Isometry3d::Identity(), canvas, depth);
  camera.Distort(canvas, bgr);
  std::vector<double> seconds;
  double t_s = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d cam_from_world =
        (flight.At(t_s).world_from_body * setup.camera.body_from_cam).inverse();
    t_s = std::fmod(t_s + 0.25, flight.duration_s());
    const auto start = std::chrono::steady_clock::now();
    if (stages & kRasterise) rasterizer.Render(setup.mesh, cam_from_world, canvas, depth);
    if (stages & kDistort) camera.Distort(canvas, bgr);
    if (stages & kEffects) effects.Apply(t_s, {3, 1}, bgr);
    seconds.push_back(bench::Since(start));
  }
  bench::ReportLatency(state, seconds);
}

BENCHMARK_CAPTURE(Render, office_corridor_all, "office_corridor", kAll)->Iterations(60)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Render, office_corridor_rasterise, "office_corridor", kRasterise)->Iterations(60)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Render, office_corridor_distort, "office_corridor", kDistort)->Iterations(60)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Render, office_corridor_effects, "office_corridor", kEffects)->Iterations(60)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Render, lab_room_all, "lab_room", kAll)->Iterations(60)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Render, narrow_passage_all, "narrow_passage", kAll)->Iterations(60)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace amaius

BENCHMARK_MAIN();
