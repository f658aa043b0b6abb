// The live survey under link faults, against the Tello emulator over loopback: 10 % of the
// datagrams lost, and a 3 s silence mid-flight (the survey goes on, the map keeps its objects,
// tracking comes back).
#include <gtest/gtest.h>

#include <fstream>

#include "core/tum_trajectory.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "tests/live_survey_util.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

struct LiveSurvey {
  fs::path out;
  int status = -1;
  std::string output;  // the survey's stdout and stderr
  std::vector<StampedLine> updates;
  SteadyClock::time_point started;
};

// A flight through the narrow passage streamed with the emulator's faults, surveyed for
// survey_s with a client tailing the map.
LiveSurvey Survey(const std::string& name, const std::string& faults, int ports, int survey_s) {
  const fs::path dir = fs::temp_directory_path() / ("amaius_survey_faults_" + name);
  fs::remove_all(dir);
  const fs::path flight = dir / "flight";
  const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/narrow_passage.yaml");
  RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir())),
               {.drone = Drone::kTello, .duration_s = survey_s + 4.0}, flight);
  const std::string amaius = AMAIUS_BINARY;
  const std::string p0 = std::to_string(ports), p1 = std::to_string(ports + 1),
                    p2 = std::to_string(ports + 2), server = std::to_string(ports + 10);
  const pid_t emulator = Spawn(amaius + " sim tello --recording " + flight.string() + " --port " +
                               p0 + " --state-port " + p1 + " --video-port " + p2 + " " + faults +
                               " --duration " + std::to_string(survey_s + 10) +
                               " --log-level warn > " + (dir / "emulator.txt").string() + " 2>&1");
  LiveSurvey live;
  live.out = dir / "out";
  live.started = SteadyClock::now();
  const pid_t survey = Spawn(
      amaius + " survey --drone tello --out " + live.out.string() + " --duration " +
      std::to_string(survey_s) + " --set tello.address=127.0.0.1 --set tello.command_port=" + p0 +
      " --set tello.state_port=" + p1 + " --set tello.video_port=" + p2 +
      " --set tello.reply_timeout_s=0.3 --set server.port=" + server +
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

TEST(SurveyFaults, TenPercentOfTheDatagramsLost) {
  const LiveSurvey live = Survey("loss", "--loss 10", 36889, 16);
  ASSERT_EQ(live.status, 0) << live.output;
  for (const char* file :
       {"report.json", "floorplan.svg", "occupancy.pgm", "map.ply", "trajectory.txt"})
    EXPECT_TRUE(fs::exists(live.out / file)) << file;
  // The damaged frames are decoded with what arrived and tracked on.
  EXPECT_NE(live.output.find("damaged or dropped"), std::string::npos) << live.output;
  EXPECT_GT(ReadTumTrajectory(live.out / "trajectory.txt").size(), 100u) << live.output;
}

TEST(SurveyFaults, AThreeSecondGapKeepsTheMapAndTrackingComesBack) {
  const LiveSurvey live = Survey("gap", "--silent-from 10 --silent-for 3", 36989, 22);
  ASSERT_EQ(live.status, 0) << live.output;
  const auto before_gap = ObjectsSeenBy(live.updates, live.started + std::chrono::seconds(10));
  ASSERT_FALSE(before_gap.empty()) << "no object mapped before the gap";
  const YAML::Node report = YAML::LoadFile((live.out / "report.json").string());
  for (const auto& [id, object] : before_gap) {
    EXPECT_LT(NearestInReport(report, object), 0.5)
        << "object " << id << " (" << object.class_name
        << ") mapped before the gap is not in the final map";
  }
  // The trajectory has the gap, and frames tracked after it.
  const Trajectory frames = ReadTumTrajectory(live.out / "trajectory.txt");
  size_t after_gap = 0;
  for (size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].t_s - frames[i - 1].t_s > 2.5) after_gap = frames.size() - i;
  }
  EXPECT_GT(after_gap, 60u) << "frames tracked after the gap; " << frames.size() << " in all";
}

}  // namespace
}  // namespace amaius
