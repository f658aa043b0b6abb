// SLAM accuracy, one table: each built-in scene and seed (60 s Tello flights from the
// simulator): frames tracked after initialisation, initialisation delay after the drone
// starts moving, ATE after Sim(3) and after SE(3) alignment, scale error, gravity error; then
// relocalisation after a 2 s video blackout, the stationary EuRoC excerpt and KITTI 07
// (median of 5 runs). Flights render once into $TMPDIR/amaius-bench.
//   slam_accuracy_bench [scene ...]   (default: all built-in scenes; "none" skips them)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bench/sim_flights.h"
#include "core/tum_trajectory.h"
#include "daemon/slam_runner.h"
#include "sim/trajectory_metrics.h"
#include "sim/video_blackout.h"

namespace {

using namespace amaius;
using bench::BenchDir;
using bench::RenderOnce;
namespace fs = std::filesystem;

// When the drone first moves 5 cm or turns its heading by 3 degrees (a hovering drone's roll
// and pitch sway by more than that; they are not motion, and give the camera no baseline).
double MotionStart(const Trajectory& truth) {
  const auto heading_rad = [](const StampedPose& p) {
    const Eigen::Vector3d axis = p.world_from_cam.linear().col(2);
    return std::atan2(axis.y(), axis.x());
  };
  for (const StampedPose& p : truth) {
    const double moved =
        (p.world_from_cam.translation() - truth.front().world_from_cam.translation()).norm();
    const double turned = std::abs(std::remainder(heading_rad(p) - heading_rad(truth.front()),
                                                  2 * M_PI));
    if (moved > 0.05 || turned > 3 * M_PI / 180) return p.t_s;
  }
  return truth.back().t_s;
}

double TrackedShare(const slam::SlamSummary& s) {
  const double after = static_cast<double>(s.frames - s.before_initialisation);
  return after > 0 ? static_cast<double>(s.tracked) / after : 0;
}

void Flights(const std::vector<std::string>& scenes, const Settings& settings) {
  std::printf("%-16s %4s %8s %9s %10s %10s %9s %9s %4s %6s %6s\n", "scene", "seed", "tracked",
              "init_s", "ate_sim3", "ate_se3", "scale_err", "gravity", "maps", "joined", "reloc");
  for (const std::string& scene : scenes) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const fs::path dir = RenderOnce(scene, seed, 60);
      const CameraProfile camera = RecordingCamera(dir, settings, DefaultConfigDir());
      const SlamRun run = RunSlamOnRecording(dir, settings, camera, {});
      const Trajectory truth = ReadTumTrajectory(dir / "groundtruth.txt");
      try {
        const auto sim3 = EvaluateTrajectory(truth, run.frames, Alignment::kSim3, 0.02, 0, {});
        const auto se3 = EvaluateTrajectory(truth, run.frames, Alignment::kSe3, 0.02, 0, {});
        std::printf("%-16s %4llu %7.1f%% %8.2fs %8.2fcm %8.2fcm %8.2f%% %7.2fdeg %4d %6d %6lld\n",
                    scene.c_str(), static_cast<unsigned long long>(seed),
                    100 * TrackedShare(run.summary),
                    run.summary.initialised_t_s - MotionStart(truth), 100 * sim3.ate_m.rmse,
                    100 * se3.ate_m.rmse, 100 * std::abs(sim3.ground_truth_from_estimate.scale - 1),
                    se3.gravity_error_deg, run.summary.maps, run.summary.maps_joined,
                    static_cast<long long>(run.summary.relocalisations));
      } catch (const std::runtime_error& e) {
        std::printf("%-16s %4llu failed: %s\n", scene.c_str(),
                    static_cast<unsigned long long>(seed), e.what());
      }
      std::fflush(stdout);
    }
  }
}

void Blackout(const Settings& settings) {
  const fs::path source = RenderOnce("lab_room", 1, 60);
  constexpr double kFromS = 36, kToS = 38;  // in the second lap, over ground the first filmed
  const fs::path dir = source.string() + "_blackout_36_38";
  WriteWithVideoBlackout(source, dir, kFromS, kToS);
  const CameraProfile camera =
      LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()));
  double first_after_s = -1, tracked_after_s = -1, start_s = -1;
  SlamRunOptions options;
  options.on_frame = [&](const Frame& frame, const slam::TrackResult& result, const slam::Slam&) {
    const double t = ToSeconds(frame.t);
    if (start_s < 0) start_s = t;
    if (t - start_s >= kToS && first_after_s < 0) first_after_s = t;
    if (first_after_s >= 0 && tracked_after_s < 0 && result.state == slam::TrackingState::kOk)
      tracked_after_s = t;
  };
  const SlamRun run = RunSlamOnRecording(dir, settings, camera, options);
  std::printf(
      "slam_blackout_2s lab_room resumed_after_s=%.3f relocalisations=%lld maps=%d (target <= 1 "
      "s)\n",
      tracked_after_s >= 0 ? tracked_after_s - first_after_s : -1.0,
      static_cast<long long>(run.summary.relocalisations), run.summary.maps);
}

void Euroc(const Settings& settings) {
  const fs::path cam = fs::path(AMAIUS_DATA_DIR) / "euroc_v101_excerpt/mav0/cam0";
  const SlamRun run = RunSlamOnImages(WriteEurocImageList(cam, BenchDir() / "euroc"), settings,
                                      LoadEurocCamera(cam), {});
  double spread_m = 0;
  for (const StampedPose& p : run.frames)
    spread_m = std::max(
        spread_m,
        (p.world_from_cam.translation() - run.frames.front().world_from_cam.translation()).norm());
  std::printf(
      "slam_euroc_stationary frames=%lld initialised=%s tracked=%lld movement_m=%.4f (target: no "
      "map, or under 5 mm)\n",
      static_cast<long long>(run.summary.frames), run.summary.initialised_frame >= 0 ? "yes" : "no",
      static_cast<long long>(run.summary.tracked), spread_m);
}

void Kitti(Settings settings) {
  const fs::path kitti = fs::path(AMAIUS_DATA_DIR) / "kitti07";
  settings.slam.features = 2000;
  const Trajectory truth = ReadTumTrajectory(kitti / "groundtruth_tum_0-159.txt");
  std::vector<double> keyframe_ate, frame_ate, tracking_median;
  for (int i = 0; i < 5; ++i) {
    std::vector<double> tracking;
    SlamRunOptions options;
    options.on_frame = [&](const Frame&, const slam::TrackResult& r, const slam::Slam&) {
      tracking.push_back(r.tracking_ms);
    };
    const SlamRun run = RunSlamOnImages(kitti / "rgb.txt", settings,
                                        LoadCameraFile(kitti / "intrinsics.txt"), options);
    const double kf =
        EvaluateTrajectory(truth, run.keyframes, Alignment::kSim3, 0.01, 0, {}).ate_m.rmse;
    const double all =
        EvaluateTrajectory(truth, run.frames, Alignment::kSim3, 0.01, 0, {}).ate_m.rmse;
    std::sort(tracking.begin(), tracking.end());
    std::printf(
        "slam_kitti07 run=%d initialised_frame=%lld tracked=%lld/%lld keyframes=%zu ate_kf_m=%.3f "
        "ate_all_m=%.3f tracking_median_ms=%.1f\n",
        i + 1, static_cast<long long>(run.summary.initialised_frame),
        static_cast<long long>(run.summary.tracked),
        static_cast<long long>(run.summary.frames - run.summary.before_initialisation),
        run.keyframes.size(), kf, all, tracking[tracking.size() / 2]);
    std::fflush(stdout);
    keyframe_ate.push_back(kf);
    frame_ate.push_back(all);
    tracking_median.push_back(tracking[tracking.size() / 2]);
  }
  for (auto* v : {&keyframe_ate, &frame_ate, &tracking_median}) std::sort(v->begin(), v->end());
  std::printf(
      "slam_kitti07 median_of_5 ate_kf_m=%.3f (range %.3f-%.3f) ate_all_m=%.3f "
      "tracking_median_ms=%.1f (target <= 0.35 m; ORB-SLAM2 0.285 m)\n",
      keyframe_ate[2], keyframe_ate.front(), keyframe_ate.back(), frame_ate[2], tracking_median[2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenes{"lab_room", "office_corridor", "narrow_passage"};
  if (argc > 1) scenes.assign(argv + 1, argv + argc);
  if (scenes.size() == 1 && scenes[0] == "none") scenes.clear();
  const Settings settings = LoadSettings(DefaultConfigDir() / "amaius.yaml");
  if (!scenes.empty()) Flights(scenes, settings);
  Blackout(settings);
  Euroc(settings);
  Kitti(settings);
  return 0;
}
