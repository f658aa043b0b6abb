// The SLAM on real data and on a simulated flight, end to end through the runner that
// `amaius slam` uses.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>

#include "core/telemetry_csv.h"
#include "core/tum_trajectory.h"
#include "daemon/slam_runner.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "sim/trajectory_metrics.h"
#include "sim/video_blackout.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

const fs::path kData = AMAIUS_DATA_DIR;

Settings Defaults() { return LoadSettings(fs::path(AMAIUS_CONFIG_DIR) / "amaius.yaml"); }

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("amaius-slam-test-{}-{}", name, ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

CameraProfile TelloCamera() {
  return LoadCameraProfile(ResolveCameraProfilePath("tello", fs::path(AMAIUS_CONFIG_DIR)));
}

// The first duration_s of the lab room's Tello flight, rendered into dir.
void RenderFlight(const std::string& scene_name, uint64_t seed, double duration_s,
                  const fs::path& dir) {
  const Scene scene =
      LoadScene(fs::path(AMAIUS_SOURCE_DIR) / "sim/scenes" / (scene_name + ".yaml"));
  SurveyRenderOptions options;
  options.seed = seed;
  options.duration_s = duration_s;
  RenderSurvey(scene, TelloCamera(), options, dir);
}

void RenderLabFlight(uint64_t seed, double duration_s, const fs::path& dir) {
  RenderFlight("lab_room", seed, duration_s, dir);
}

TEST(SlamOnKitti, InitialisesEarlyTracksEveryFrameAndStaysAccurate) {
  Settings settings = Defaults();
  settings.slam.features = 2000;  // as for KITTI's 1241x376 in ORB-SLAM2
  const fs::path kitti = kData / "kitti07";
  const SlamRun run =
      RunSlamOnImages(kitti / "rgb.txt", settings, LoadCameraFile(kitti / "intrinsics.txt"), {});
  EXPECT_GE(run.summary.initialised_frame, 0);
  EXPECT_LE(run.summary.initialised_frame, 10);
  EXPECT_EQ(run.summary.lost, 0);
  EXPECT_EQ(run.summary.tracked, run.summary.frames - run.summary.before_initialisation);
  const Trajectory truth = ReadTumTrajectory(kitti / "groundtruth_tum_0-159.txt");
  const auto ate = EvaluateTrajectory(truth, run.keyframes, Alignment::kSim3, 0.01, 0, {});
  EXPECT_LT(ate.ate_m.rmse, 0.35);    // ORB-SLAM2 measured 0.285 m (median of 5) on these frames
  EXPECT_FALSE(run.snapshot.metric);  // no telemetry: the scale stays free
}

TEST(SlamOnEuroc, MakesNoMapFromACameraThatDoesNotMove) {
  const fs::path cam = kData / "euroc_v101_excerpt/mav0/cam0";
  const fs::path dir = TempDir("euroc");
  const SlamRun run =
      RunSlamOnImages(WriteEurocImageList(cam, dir), Defaults(), LoadEurocCamera(cam), {});
  EXPECT_EQ(run.summary.frames, 95);
  if (run.summary.initialised_frame >= 0) {
    // A map from noise alone must not pretend the camera moved.
    for (const StampedPose& p : run.frames)
      EXPECT_LT(
          (p.world_from_cam.translation() - run.frames.front().world_from_cam.translation()).norm(),
          0.005);
  }
  EXPECT_EQ(run.summary.initialised_frame, -1);
  fs::remove_all(dir);
}

TEST(SlamOnSimulatedFlight, IsMetricAndGravityAligned) {
  const fs::path dir = TempDir("flight");
  // Most of the first lap round the lab.
  RenderLabFlight(3, 25, dir);
  const CameraProfile camera = TelloCamera();
  const SlamRun run = RunSlamOnRecording(dir, Defaults(), camera, {});
  ASSERT_GE(run.summary.initialised_frame, 0);
  EXPECT_LT(run.summary.initialised_t_s, 2.0 + 3.0);  // the flight hovers 2 s, then moves
  EXPECT_TRUE(run.snapshot.metric);
  const double after_init =
      static_cast<double>(run.summary.frames - run.summary.before_initialisation);
  // Every frame here; runs once varied with the order of pointers (87 % tracked in one) and
  // are repeatable now (checked below). What this test guards is the metric, gravity-aligned
  // map; the tracking figures are measured by slam_accuracy_bench.
  EXPECT_GT(static_cast<double>(run.summary.tracked) / after_init, 0.85);
  // Guards against regressions; the figures to judge by come from slam_accuracy_bench on whole
  // flights.
  const Trajectory truth = ReadTumTrajectory(dir / "groundtruth.txt");
  const auto sim3 = EvaluateTrajectory(truth, run.frames, Alignment::kSim3, 0.02, 0, {});
  const auto se3 = EvaluateTrajectory(truth, run.frames, Alignment::kSe3, 0.02, 0, {});
  EXPECT_LT(sim3.ate_m.rmse, 0.08);
  EXPECT_LT(se3.ate_m.rmse, 0.12);  // no scale in the alignment: a wrong scale shows
  EXPECT_LT(std::abs(sim3.ground_truth_from_estimate.scale - 1), 0.10);
  EXPECT_LT(se3.gravity_error_deg, 1.0);
  // The outputs amaius slam writes.
  WriteSlamOutputs(run, dir / "out");
  for (const char* file :
       {"trajectory_kf.txt", "trajectory.txt", "map.ply", "scale.csv", "summary.yaml"})
    EXPECT_TRUE(fs::exists(dir / "out" / file)) << file;
  EXPECT_EQ(ReadTumTrajectory(dir / "out/trajectory.txt").size(), run.frames.size());
  // Offline runs are repeatable: the same frames give the same trajectory, to the bit.
  SlamRunOptions first_frames;
  first_frames.max_frames = 300;
  const SlamRun a = RunSlamOnRecording(dir, Defaults(), camera, first_frames);
  const SlamRun b = RunSlamOnRecording(dir, Defaults(), camera, first_frames);
  ASSERT_FALSE(a.frames.empty());
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i)
    ASSERT_TRUE(a.frames[i].world_from_cam.matrix() == b.frames[i].world_from_cam.matrix())
        << "frame " << i;
  fs::remove_all(dir);
}

TEST(SlamOnSimulatedFlight, PlacesTheFramesThatWaitedForParallaxOnceItHasAMap) {
  const fs::path dir = TempDir("waiting");
  RenderLabFlight(1, 8, dir);  // it hovers 2 s, then moves
  int64_t initialised_frame = -1;
  std::vector<int64_t> earlier;
  std::map<int64_t, size_t> points_at_start;  // of each frame placed at the start
  size_t rematched = 0, with_more_points = 0;
  SlamRunOptions options;
  options.on_frame = [&](const Frame& frame, const slam::TrackResult& result, const slam::Slam&) {
    if (!result.initialised) {
      // Matched again once the map has grown: more of its points each.
      for (const slam::TrackResult& e : result.earlier) {
        ++rematched;
        with_more_points += e.points.size() > points_at_start[e.frame_index] ? 1 : 0;
      }
      return;
    }
    initialised_frame = frame.index;
    for (const slam::TrackResult& e : result.earlier) {
      earlier.push_back(e.frame_index);
      points_at_start[e.frame_index] = e.points.size();
      EXPECT_TRUE(e.has_pose);
      EXPECT_GE(e.points.size(), 50u) << "frame " << e.frame_index;
    }
  };
  const SlamRun run = RunSlamOnRecording(dir, Defaults(), TelloCamera(), options);
  ASSERT_GT(initialised_frame, 30);
  // The first view's frame and every one after it, in order.
  ASSERT_FALSE(earlier.empty());
  for (size_t i = 1; i < earlier.size(); ++i) EXPECT_EQ(earlier[i], earlier[i - 1] + 1);
  EXPECT_EQ(earlier.back(), initialised_frame - 1);
  EXPECT_EQ(run.summary.before_initialisation, earlier.front());
  EXPECT_EQ(run.summary.tracked + run.summary.lost, run.summary.frames - earlier.front());
  // In the trajectory, and placed as well as the frames after them.
  const Trajectory truth = ReadTumTrajectory(dir / "groundtruth.txt");
  const auto sim3 = EvaluateTrajectory(truth, run.frames, Alignment::kSim3, 0.02, 0, {});
  const double initialised_t_s = run.summary.initialised_t_s;
  int before = 0;
  for (const StampedPose& estimate : run.frames) {
    if (estimate.t_s >= initialised_t_s) break;
    ++before;
    const auto nearest = std::min_element(truth.begin(), truth.end(), [&](auto& a, auto& b) {
      return std::abs(a.t_s - estimate.t_s) < std::abs(b.t_s - estimate.t_s);
    });
    const Eigen::Vector3d placed =
        sim3.ground_truth_from_estimate * Eigen::Vector3d(estimate.world_from_cam.translation());
    EXPECT_LT((placed - nearest->world_from_cam.translation()).norm(), 0.03)
        << "t " << estimate.t_s;
  }
  EXPECT_EQ(before, static_cast<int>(earlier.size()));  // each once
  EXPECT_GT(rematched, earlier.size() / 2);
  EXPECT_EQ(with_more_points, rematched);
  fs::remove_all(dir);
}

TEST(SlamOnSimulatedFlight, TracksARefutedMapsFramesAgainFromTheNextMapsStart) {
  // The corridor's seed 3 starts a map from the hover's sway that the telemetry refutes a few
  // seconds on; that map's frames, and those before it, are placed by the next map, tracked
  // back from its first keyframe.
  const fs::path dir = TempDir("refuted");
  RenderFlight("office_corridor", 3, 10, dir);
  int64_t discarded_frame = -1, initialised_frame = -1;
  std::vector<int64_t> earlier;
  SlamRunOptions options;
  options.on_frame = [&](const Frame& frame, const slam::TrackResult& result, const slam::Slam&) {
    if (result.map_discarded && discarded_frame < 0) discarded_frame = frame.index;
    if (!result.initialised || discarded_frame < 0 || initialised_frame >= 0) return;
    initialised_frame = frame.index;
    for (const slam::TrackResult& e : result.earlier) earlier.push_back(e.frame_index);
  };
  const SlamRun run = RunSlamOnRecording(dir, Defaults(), TelloCamera(), options);
  ASSERT_EQ(run.summary.young_maps_discarded, 1);
  ASSERT_GT(initialised_frame, discarded_frame);
  ASSERT_FALSE(earlier.empty());
  for (size_t i = 1; i < earlier.size(); ++i) EXPECT_EQ(earlier[i], earlier[i - 1] + 1);
  EXPECT_EQ(earlier.back(), initialised_frame - 1);
  EXPECT_LT(earlier.front(), discarded_frame - 90);  // 3 s of the refuted map's
  EXPECT_EQ(run.summary.tracked + run.summary.lost + run.summary.before_initialisation,
            run.summary.frames);
  EXPECT_EQ(run.summary.before_initialisation, earlier.front());
  // Placed as well as the frames after them.
  const Trajectory truth = ReadTumTrajectory(dir / "groundtruth.txt");
  const auto sim3 = EvaluateTrajectory(truth, run.frames, Alignment::kSim3, 0.02, 0, {});
  ASSERT_EQ(sim3.pairs, run.frames.size());
  EXPECT_LT(sim3.ate_m.max, 0.05);
  fs::remove_all(dir);
}

TEST(SlamOnSimulatedFlight, RelocalisesInItsMapWithinASecondOfAVideoBlackout) {
  const fs::path dir = TempDir("blackout");
  RenderLabFlight(1, 40, dir / "flight");
  const CameraProfile camera = TelloCamera();
  // No video for 2 s (the telemetry goes on) while the drone flies 70 cm of its second lap and
  // turns about 25 degrees, past furniture its first lap filmed.
  constexpr double kFromS = 36, kToS = 38;
  WriteWithVideoBlackout(dir / "flight", dir / "blackout", kFromS, kToS);
  double start_s = -1, returned_s = -1, resumed_s = -1;
  int64_t frames_after = 0, tracked_after = 0;
  SlamRunOptions run_options;
  run_options.on_frame = [&](const Frame& frame, const slam::TrackResult& result,
                             const slam::Slam&) {
    const double t_s = ToSeconds(frame.t);
    if (start_s < 0) start_s = t_s;
    if (t_s - start_s < kToS) return;
    if (returned_s < 0) returned_s = t_s;
    ++frames_after;
    if (result.state != slam::TrackingState::kOk) return;
    ++tracked_after;
    if (resumed_s < 0) resumed_s = t_s;
  };
  const SlamRun run = RunSlamOnRecording(dir / "blackout", Defaults(), camera, run_options);
  ASSERT_GE(returned_s, 0);
  ASSERT_GE(resumed_s, 0) << "tracking never resumed";
  EXPECT_LE(resumed_s - returned_s, 1.0);
  EXPECT_GE(run.summary.relocalisations, 1);
  EXPECT_EQ(run.summary.maps, 1);  // found again in its own map, not a new one
  EXPECT_GT(static_cast<double>(tracked_after) / static_cast<double>(frames_after), 0.9);
  // Where it found itself again is where the camera was.
  const Trajectory truth = ReadTumTrajectory(dir / "flight/groundtruth.txt");
  const auto se3 = EvaluateTrajectory(truth, run.frames, Alignment::kSe3, 0.02, 0, {});
  EXPECT_LT(se3.ate_m.rmse, 0.12);
  fs::remove_all(dir);
}

TEST(SlamOnSimulatedFlight, JoinsTheMapBegunAfterABlackoutToTheOneBefore) {
  const fs::path dir = TempDir("join");
  RenderLabFlight(1, 25, dir / "flight");
  // 6 s without video early in the first lap, while the drone turns 90 degrees to face what it
  // has not filmed: tracking starts a new map, which the telemetry's dead reckoning across the
  // gap joins to the first once the flight is mapped. Begun while the drone turns, the new map
  // may be misshapen and begun again, 2 s later.
  constexpr double kFromS = 8, kToS = 14;
  WriteWithVideoBlackout(dir / "flight", dir / "blackout", kFromS, kToS);
  Settings settings = Defaults();
  settings.slam.join_maps_within_s = 12;  // the default joins across 2 s, less than this gap
  const SlamRun run = RunSlamOnRecording(dir / "blackout", settings, TelloCamera(), {});
  EXPECT_EQ(run.summary.maps, 2);
  EXPECT_EQ(run.summary.maps_joined, 1);
  EXPECT_TRUE(run.snapshot.metric);
  ASSERT_FALSE(run.frames.empty());
  // The render's first video unit is at 0 s: its frames' stamps are flight times.
  const auto after_gap = std::find_if(run.frames.begin(), run.frames.end(),
                                      [&](const StampedPose& p) { return p.t_s >= kToS; });
  ASSERT_GT(run.frames.end() - after_gap, 90) << "the later map's frames were lost in the join";
  ASSERT_NE(after_gap, run.frames.begin());
  // Both sides of the gap in one frame: the camera's move across it is the true one. The dead
  // reckoning alone knows it to about a centimetre a second over the 9-11 s from the first
  // map's last keyframe to the second's first; the later map's loops onto the earlier one's
  // places correct the join (held loosely, as the dead reckoning's), not bend the maps. The lab's
  // photos move the figures by a few centimetres (SE(3) 1.3-3.5 cm, the join 3-7.4 cm).
  const Trajectory truth = ReadTumTrajectory(dir / "flight/groundtruth.txt");
  const auto true_centre = [&](double t_s) {
    return std::min_element(truth.begin(), truth.end(),
                            [&](const StampedPose& a, const StampedPose& b) {
                              return std::abs(a.t_s - t_s) < std::abs(b.t_s - t_s);
                            })
        ->world_from_cam.translation();
  };
  const auto se3 = EvaluateTrajectory(truth, run.frames, Alignment::kSe3, 0.02, 0, {});
  EXPECT_GE(run.summary.loops_closed, 1);
  EXPECT_LT(se3.ate_m.rmse, 0.05);
  const StampedPose& before = *(after_gap - 1);
  const Eigen::Vector3d moved_m =
      se3.ground_truth_from_estimate.rotation *
      (after_gap->world_from_cam.translation() - before.world_from_cam.translation());
  EXPECT_LT((moved_m - (true_centre(after_gap->t_s) - true_centre(before.t_s))).norm(), 0.10);
  fs::remove_all(dir);
}

TEST(SlamOnSimulatedFlight, PutsRightTheScaleThatCreptThroughATurnWithFewPoints) {
  const fs::path dir = TempDir("creep");
  // The narrow passage with its bench and a plainer photo on the plant by the wall where the
  // drone turns round: through the turn (27-31 s) tracking holds on about 40 points a frame, and
  // the map's way back came out 1.7 times the way out, each leg true in itself. To 40 s, with
  // neither the scale watch nor the scale graph: Sim(3) ATE 61 cm, SE(3) 115 cm, scale off 64 %.
  // Which of the two puts it right hangs on a lost frame at the turn, and that on the last bits of
  // the attitude's rotation: the graph alone at the end (one map) 7.4 cm, 9.1 cm, 2.1 %; the
  // watch starting a new map at the turn 3.7 cm, 4.3 cm, 0.9 %.
  const Scene scene =
      LoadScene(fs::path(AMAIUS_SOURCE_DIR) / "tests/scenes/narrow_passage_bench.yaml");
  SurveyRenderOptions options;
  options.seed = 3;
  options.duration_s = 40;
  RenderSurvey(scene, TelloCamera(), options, dir);
  const SlamRun run = RunSlamOnRecording(dir, Defaults(), TelloCamera(), {});
  EXPECT_LE(run.summary.maps, 2);
  const Trajectory truth = ReadTumTrajectory(dir / "groundtruth.txt");
  EXPECT_GE(run.frames.size(), 0.98 * truth.size()) << "the frames at the turn were lost";
  const auto sim3 = EvaluateTrajectory(truth, run.frames, Alignment::kSim3, 0.02, 0, {});
  const auto se3 = EvaluateTrajectory(truth, run.frames, Alignment::kSe3, 0.02, 0, {});
  EXPECT_LT(sim3.ate_m.rmse, 0.10);
  EXPECT_LT(se3.ate_m.rmse, 0.12);
  EXPECT_LT(std::abs(sim3.ground_truth_from_estimate.scale - 1), 0.05);
  fs::remove_all(dir);
}

// Rewrites the recording's telemetry, each sample by edit(seconds since the first, sample);
// returns the first sample's time.
double RewriteTelemetry(const fs::path& dir,
                        const std::function<void(double, TelemetrySample&)>& edit) {
  const TelemetryCsv telemetry = ReadTelemetryCsv(dir / "telemetry.csv");
  if (telemetry.samples.empty()) throw std::runtime_error("no telemetry in " + dir.string());
  const double start_s = ToSeconds(telemetry.samples.front().t);
  TelemetryCsvWriter writer(dir / "telemetry.csv");
  for (TelemetrySample sample : telemetry.samples) {
    edit(ToSeconds(sample.t) - start_s, sample);
    writer.Write(sample);
  }
  writer.Close();
  return start_s;
}

TEST(SlamOnSimulatedFlight, StartsANewMapWhereTheTelemetryContradictsItsScale) {
  const fs::path dir = TempDir("contradiction");
  RenderLabFlight(1, 16, dir);
  // From 12 s on, the velocities reported are three times the drone's: the map's path, at the
  // scale it has held since the start, covers a third of what the telemetry measures.
  constexpr double kFromS = 12;
  const double start_s = RewriteTelemetry(dir, [](double t_s, TelemetrySample& sample) {
    if (t_s < kFromS) return;
    sample.velocity_forward_m_s *= 3;
    sample.velocity_left_m_s *= 3;
  });
  double contradicted_s = -1;
  SlamRunOptions options;
  options.on_frame = [&](const Frame& frame, const slam::TrackResult& result, const slam::Slam&) {
    if (result.scale_contradicted && contradicted_s < 0)
      contradicted_s = ToSeconds(frame.t) - start_s;
  };
  const SlamRun run = RunSlamOnRecording(dir, Defaults(), TelloCamera(), options);
  ASSERT_GE(contradicted_s, 0) << "the map's scale was never contradicted";
  EXPECT_GT(contradicted_s, kFromS);
  EXPECT_LT(contradicted_s, kFromS + 2.0);  // the watch's window is a second of frames
  EXPECT_GE(run.summary.scale_contradictions, 1);
  EXPECT_GE(run.summary.maps, 2);
  fs::remove_all(dir);
}

TEST(SlamOnSimulatedFlight, BeginsAgainAYoungMapWhosePathTheTelemetryCannotFit) {
  const fs::path dir = TempDir("misshapen");
  RenderLabFlight(1, 10, dir);
  const SlamRun honest = RunSlamOnRecording(dir, Defaults(), TelloCamera(), {});
  EXPECT_EQ(honest.summary.young_maps_discarded, 0);
  EXPECT_TRUE(honest.snapshot.metric);
  // The velocities reported are the drone's turned 60 degrees in the horizontal: no scale fits
  // the map's path to the telemetry's.
  RewriteTelemetry(dir, [](double, TelemetrySample& sample) {
    const Eigen::Vector2d v =
        Eigen::Rotation2Dd(M_PI / 3) *
        Eigen::Vector2d(sample.velocity_forward_m_s, sample.velocity_left_m_s);
    sample.velocity_forward_m_s = v.x();
    sample.velocity_left_m_s = v.y();
  });
  double first_discarded_s = -1;
  SlamRunOptions options;
  options.on_frame = [&](const Frame& frame, const slam::TrackResult& result, const slam::Slam&) {
    if (result.map_discarded && first_discarded_s < 0) first_discarded_s = ToSeconds(frame.t);
  };
  const SlamRun run = RunSlamOnRecording(dir, Defaults(), TelloCamera(), options);
  ASSERT_GE(first_discarded_s, 0) << "no young map was discarded";
  EXPECT_GE(run.summary.young_maps_discarded, 1);
  // The discarded map's frames are not in the trajectory.
  if (!run.frames.empty()) {
    EXPECT_GE(run.frames.front().t_s, first_discarded_s);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace amaius
