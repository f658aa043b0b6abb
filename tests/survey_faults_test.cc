// The live survey under link faults, against the Tello emulator over loopback: 10 % of the
// datagrams lost, and a 3 s silence mid-flight (the survey goes on, the map keeps its objects,
// tracking comes back).
#include <gtest/gtest.h>

#include <fstream>

#include "core/tum_trajectory.h"
#include "daemon/survey_eval.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "tests/live_survey_util.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

struct LiveSurvey {
  fs::path flight, out;
  int status = -1;
  std::string output;  // the survey's stdout and stderr
  std::vector<StampedLine> updates;
  SteadyClock::time_point started;
};

// The emulator's and the survey's port options for a drone, from a base port.
std::pair<std::string, std::string> PortOptions(const std::string& drone, int base) {
  const auto port = [base](int offset) { return std::to_string(base + offset); };
  if (drone == "tello") {
    return {" --port " + port(0) + " --state-port " + port(1) + " --video-port " + port(2),
            " --set tello.address=127.0.0.1 --set tello.command_port=" + port(0) +
                " --set tello.state_port=" + port(1) + " --set tello.video_port=" + port(2) +
                " --set tello.reply_timeout_s=0.3"};
  }
  return {" --port " + port(0) + " --c2d-port " + port(1) + " --stream-port " + port(2),
          " --set bebop.address=127.0.0.1 --set bebop.discovery_port=" + port(0) +
              " --set bebop.d2c_port=" + port(4) + " --set bebop.stream_port=" + port(5) +
              " --set bebop.control_port=" + port(6)};
}

// A flight through a built-in scene (the narrow passage unless named) streamed with the
// emulator's faults, surveyed for survey_s with a client tailing the map.
LiveSurvey Survey(const std::string& name, const std::string& drone, const std::string& faults,
                  int ports, int survey_s, const std::string& scene_name = "narrow_passage") {
  const fs::path dir = fs::temp_directory_path() / ("amaius_survey_faults_" + name);
  fs::remove_all(dir);
  const fs::path flight = dir / "flight";
  const Scene scene =
      LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + scene_name + ".yaml");
  RenderSurvey(
      scene,
      LoadCameraProfile(
          ResolveCameraProfilePath(drone == "tello" ? "tello" : "bebop2", DefaultConfigDir())),
      {.drone = drone == "tello" ? Drone::kTello : Drone::kBebop, .duration_s = survey_s + 4.0},
      flight);
  const std::string amaius = AMAIUS_BINARY;
  const auto [emulator_ports, survey_ports] = PortOptions(drone, ports);
  const std::string server = std::to_string(ports + 10);
  const pid_t emulator =
      Spawn(amaius + " sim " + drone + " --recording " + flight.string() + emulator_ports + " " +
            faults + " --duration " + std::to_string(survey_s + 10) + " --log-level warn > " +
            (dir / "emulator.txt").string() + " 2>&1");
  LiveSurvey live;
  live.flight = flight;
  live.out = dir / "out";
  live.started = SteadyClock::now();
  const pid_t survey = Spawn(
      amaius + " survey --drone " + drone + " --out " + live.out.string() + " --duration " +
      std::to_string(survey_s) + survey_ports + " --set server.port=" + server +
      " --set survey.map_period_s=2 --log-level warn > " + (dir / "survey.txt").string() + " 2>&1");
  std::this_thread::sleep_for(std::chrono::seconds(2));
  StampedTail tail(amaius + " client tail --connect 127.0.0.1:" + server);
  const int status = Wait(survey);
  live.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  tail.Join();
  live.updates = tail.lines();
  kill(emulator, SIGTERM);
  Wait(emulator);
  std::ifstream output(dir / "survey.txt");
  live.output.assign(std::istreambuf_iterator<char>(output), {});
  return live;
}

// Tello video has no sequence numbers: a lost datagram cuts a frame short or joins two, the
// decoder conceals and drops what it cannot show, and H.264's references carry the damage on;
// the survey goes on with the frames that decode and writes everything it has.
TEST(SurveyFaults, TenPercentOfTheTellosDatagramsLost) {
  const LiveSurvey live = Survey("loss", "tello", "--loss 10", 36889, 16);
  ASSERT_EQ(live.status, 0) << live.output;
  for (const char* file :
       {"report.json", "floorplan.svg", "occupancy.pgm", "map.ply", "trajectory.txt"})
    EXPECT_TRUE(fs::exists(live.out / file)) << file;
  const YAML::Node summary = YAML::LoadFile((live.out / "summary.yaml").string());
  EXPECT_GT(summary["frames"].as<int>(), 100) << live.output;
  EXPECT_GT(summary["tracked"].as<int>(), 10) << live.output;
  const size_t video = live.output.find("video: ");
  ASSERT_NE(video, std::string::npos) << live.output;
  unsigned long long decoded = 0, dropped = 0;
  ASSERT_EQ(std::sscanf(live.output.c_str() + video, "video: %llu frames decoded, %llu dropped",
                        &decoded, &dropped),
            2);
  EXPECT_GT(dropped, 0u) << "the damaged frames are counted";
}

// RTP numbers its packets: the Bebop's depacketiser knows what was lost, hands on each damaged
// unit with what arrived, and the SLAM keeps tracking: of the ~210 frames that reach it (the
// damaged ones are dropped), 76-96 are tracked in runs here; more than a quarter of them must be.
TEST(SurveyFaults, TenPercentOfTheBebopsDatagramsLost) {
  const LiveSurvey live = Survey("bebop_loss", "bebop", "--loss 10", 37089, 16);
  ASSERT_EQ(live.status, 0) << live.output;
  EXPECT_TRUE(fs::exists(live.out / "report.json"));
  unsigned long long units = 0, damaged = 0;
  const size_t link = live.output.find("video units");
  ASSERT_NE(link, std::string::npos) << live.output;
  const size_t comma = live.output.rfind(", ", link);
  ASSERT_EQ(std::sscanf(live.output.c_str() + comma + 2, "%llu video units (%llu damaged", &units,
                        &damaged),
            2);
  EXPECT_GT(damaged, 0u) << live.output;
  const YAML::Node summary = YAML::LoadFile((live.out / "summary.yaml").string());
  EXPECT_GT(summary["tracked"].as<int>(), 55) << live.output;
}

// A 3 s silence (video and telemetry) while the drone flies on: the SLAM relocalises in the map
// it had, so the whole flight, both sides of the gap, fits one alignment to the ground truth,
// and the final map keeps what was mapped before the gap. (Which of those objects survive is
// the mapper's call: later views may carve away a false detection.) The corridor's flight, the
// gap 14 s in: the narrow passage's first map, begun from the sway of the hover at the start,
// is refuted by the telemetry and begun again 4.5 s in, and then its first objects came a few
// seconds too late for a gap 10 s in (or, kept, that map was off by 40 % of scale).
TEST(SurveyFaults, AThreeSecondGapKeepsTheMapAndTrackingComesBack) {
  constexpr int kGapFromS = 14;
  const LiveSurvey live =
      Survey("gap", "tello", "--silent-from " + std::to_string(kGapFromS) + " --silent-for 3",
             36989, 26, "office_corridor");
  ASSERT_EQ(live.status, 0) << live.output;
  ASSERT_FALSE(ObjectsSeenBy(live.updates, live.started + std::chrono::seconds(kGapFromS)).empty())
      << "no object mapped before the gap";
  // The trajectory has the gap, and frames tracked after it.
  const Trajectory frames = ReadTumTrajectory(live.out / "trajectory.txt");
  size_t after_gap = 0;
  double gap_from_s = 0;
  for (size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].t_s - frames[i - 1].t_s > 2.5) {
      after_gap = frames.size() - i;
      gap_from_s = frames[i - 1].t_s;
    }
  }
  EXPECT_GT(after_gap, 60u) << "frames tracked after the gap; " << frames.size() << " in all";
  const SurveyEvaluation evaluation = EvaluateSurvey(live.flight, live.out);
  EXPECT_GT(evaluation.frames_matched, frames.size() * 9 / 10);
  EXPECT_LT(evaluation.sim3.ate_m.rmse, 0.10) << FormatText(evaluation);
  const YAML::Node report = YAML::LoadFile((live.out / "report.json").string());
  int kept = 0;
  for (const YAML::Node& o : report["objects"])
    if (o["first_seen_s"].as<double>() < gap_from_s) ++kept;
  EXPECT_GT(kept, 0) << "the final map has no object first seen before the gap";
  // The recorded survey mapped again with other settings: none seen often enough, no object.
  EXPECT_GT(evaluation.objects.all.estimated, 0);
  MappingSettings strict;
  strict.min_observations = 100000;
  EXPECT_EQ(EvaluateSurvey(live.flight, live.out, {}, strict).objects.all.estimated, 0);
}

}  // namespace
}  // namespace amaius
