// amaius survey end to end over loopback, for each drone's emulator streaming a simulated flight:
// the link, the SLAM, the detector and the mapper run live, a client tails the map updates,
// another listens to the UDP telemetry, and on --duration every export is written and reads back.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <thread>

#include "core/settings.h"
#include "core/tum_trajectory.h"
#include "journal/journal_replay.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "tests/live_survey_util.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

struct DroneCase {
  std::string drone;
  Drone sim_drone;
  std::string camera;
  std::string emulator_ports;  // amaius sim DRONE options
  std::string link_ports;      // the matching settings of amaius survey
  std::string server_port;
  std::string telemetry_port;
};

void PrintTo(const DroneCase& drone, std::ostream* out) { *out << drone.drone; }

// What a survey writes of its map when it ends.
constexpr const char* kMapExports[] = {"report.json",   "floorplan.svg",  "floorplan.png",
                                       "occupancy.pgm", "occupancy.yaml", "map.ply",
                                       "map.geojson"};

class Survey : public ::testing::TestWithParam<DroneCase> {};

// The drone's emulator streaming a rendered flight for some seconds.
FILE* StartEmulator(const DroneCase& drone, const fs::path& flight, int seconds) {
  return popen((std::string(AMAIUS_BINARY) + " sim " + drone.drone + " --recording " +
                flight.string() + " " + drone.emulator_ports + " --duration " +
                std::to_string(seconds) + " --log-level warn 2>&1")
                   .c_str(),
               "r");
}

TEST_P(Survey, MapsALiveFlightAndWritesEveryExport) {
  const DroneCase& drone = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("amaius_survey_" + drone.drone);
  fs::remove_all(dir);
  const fs::path source = dir / "flight", out = dir / "out";
  const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/narrow_passage.yaml");
  RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath(drone.camera, DefaultConfigDir())),
               {.drone = drone.sim_drone, .duration_s = 16}, source);

  const std::string amaius = AMAIUS_BINARY;
  FILE* emulator = StartEmulator(drone, source, 22);
  ASSERT_NE(emulator, nullptr);
  // And a lightweight client listens to its UDP telemetry.
  const fs::path datagrams = dir / "telemetry.jsonl";
  FILE* listener = popen((amaius + " client telemetry --listen " + drone.telemetry_port +
                          " --lines 10 > " + datagrams.string() + " 2>&1")
                             .c_str(),
                         "r");
  ASSERT_NE(listener, nullptr);
  FILE* survey =
      popen((amaius + " survey --drone " + drone.drone + " --duration 16 --out " + out.string() +
             " " + drone.link_ports + " --set server.port=" + drone.server_port +
             " --set server.telemetry_to=[127.0.0.1:" + drone.telemetry_port +
             "] --log-level warn > " + (dir / "survey.txt").string() + " 2>&1")
                .c_str(),
            "r");
  ASSERT_NE(survey, nullptr);
  // A client follows the map live while the survey runs.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const fs::path tail = dir / "tail.jsonl";
  const int client_status =
      std::system((amaius + " client tail --connect 127.0.0.1:" + drone.server_port +
                   " --lines 30 > " + tail.string() + " 2>&1")
                      .c_str());
  const int status = pclose(survey);
  pclose(emulator);
  EXPECT_EQ(pclose(listener), 0);
  std::ifstream telemetry(datagrams);
  int telemetry_lines = 0;
  for (std::string datagram; std::getline(telemetry, datagram); ++telemetry_lines) {
    EXPECT_NE(datagram.find(R"("link": {"connected": )"), std::string::npos) << datagram;
  }
  EXPECT_EQ(telemetry_lines, 10);
  ASSERT_EQ(status, 0);
  ASSERT_EQ(client_status, 0);
  std::ifstream lines(tail);
  std::string line;
  std::map<std::string, int> types;
  while (std::getline(lines, line)) {
    const size_t at = line.find(R"("type": ")");
    if (at != std::string::npos) ++types[line.substr(at + 9, line.find('"', at + 9) - at - 9)];
  }
  EXPECT_EQ(types["hello"], 1);
  EXPECT_EQ(types["snapshot"], 1);
  EXPECT_GT(types["pose"] + types["status"], 10);

  for (const char* file : kMapExports) EXPECT_TRUE(fs::exists(out / file)) << file;
  for (const char* file : {"trajectory.txt", "trajectory_kf.txt", "summary.yaml"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  EXPECT_TRUE(PlyHoldsObjects(out / "map.ply"));
  const YAML::Node report = YAML::LoadFile((out / "report.json").string());
  EXPECT_EQ(report["schema"].as<std::string>(), "amaius.report/1");
  EXPECT_TRUE(report["objects"].IsSequence());
  EXPECT_TRUE(report["passages"].IsSequence());
  // The SLAM tracked the live stream: a good share of the 16 s at 30 fps (frames a busy stage
  // could not take were dropped, latest wins).
  const Trajectory frames = ReadTumTrajectory(out / "trajectory.txt");
  EXPECT_GT(frames.size(), 100u);
  const YAML::Node summary = YAML::LoadFile((out / "summary.yaml").string());
  EXPECT_GE(summary["keyframes"].as<int>(), 5);
  // The journal of a survey that stopped cleanly ends with its end record.
  const journal::JournalContents journal = journal::ReadJournal(out / "journal.amj");
  ASSERT_TRUE(journal.end);
  EXPECT_EQ(journal.end->how, "finished");
  EXPECT_TRUE(journal.stop_reason.empty());
  EXPECT_GT(journal.views.size(), 100u);
  ASSERT_TRUE(journal.survey);
  EXPECT_EQ(journal.survey->drone, drone.drone);
}

// A minute of a scene's flight (its whole flight, seed 1) streamed live: the survey meets the
// mapping's SLAM + YOLO bounds against the flight's ground truth, as `amaius eval survey`
// scores it.
void ExpectAMinuteWithinTheBounds(const DroneCase& drone, const std::string& scene_name) {
  const fs::path dir =
      fs::temp_directory_path() / ("amaius_survey_minute_" + scene_name + "_" + drone.drone);
  fs::remove_all(dir);
  const fs::path source = dir / "flight", out = dir / "out";
  const Scene scene =
      LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + scene_name + ".yaml");
  const SurveyRenderStats rendered = RenderSurvey(
      scene, LoadCameraProfile(ResolveCameraProfilePath(drone.camera, DefaultConfigDir())),
      {.drone = drone.sim_drone, .seed = 1}, source);
  const int flight_s = static_cast<int>(std::ceil(rendered.duration_s));
  ASSERT_GE(flight_s, 55);

  const std::string amaius = AMAIUS_BINARY;
  FILE* emulator = StartEmulator(drone, source, flight_s + 8);
  ASSERT_NE(emulator, nullptr);
  // The survey lasts the flight, rounded up: the emulator loops its recording, and its video
  // begins 0.1-1.2 s after the survey starts, so it sees at most a few frames of the next lap.
  // Past the end the drone seems to jump back to where it took off (a run that saw 2 s of that
  // split its map in three, ATE 31 cm).
  const int survey_status =
      std::system((amaius + " survey --drone " + drone.drone + " --duration " +
                   std::to_string(flight_s) + " --out " + out.string() + " " + drone.link_ports +
                   " --set server.port=" + drone.server_port + " --log-level warn > " +
                   (dir / "survey.txt").string() + " 2>&1")
                      .c_str());
  pclose(emulator);
  ASSERT_EQ(survey_status, 0);
  for (const char* file : kMapExports) EXPECT_TRUE(fs::exists(out / file)) << file;

  const fs::path scores = dir / "eval.json";
  ASSERT_EQ(std::system((amaius + " eval survey --flight " + source.string() + " --survey " +
                         out.string() + " --json > " + scores.string())
                            .c_str()),
            0);
  const YAML::Node eval = YAML::LoadFile(scores.string());
  const YAML::Node all = eval["objects"]["all"];
  bool scored = false;
  for (const YAML::Node& score : all["scores"]) {
    if (score["threshold_m"].as<double>() != 0.5) continue;
    scored = true;
    EXPECT_GE(score["precision"].as<double>(), 0.85) << drone.drone;
    EXPECT_GE(score["recall"].as<double>(), 0.85) << drone.drone;
  }
  EXPECT_TRUE(scored);
  EXPECT_LE(eval["objects"]["duplicate_rate"].as<double>(), 0.10);
  ASSERT_EQ(eval["passages"]["passages"].size(), 1u);
  for (const YAML::Node& passage : eval["passages"]["passages"]) {
    ASSERT_TRUE(passage["found"].as<bool>()) << passage["name"].as<std::string>();
    EXPECT_LE(std::abs(passage["error_m"].as<double>()), 0.10);
  }
  // The trajectory is metric: the telemetry fixed the scale.
  EXPECT_LT(eval["trajectory_se3"]["ate_m"]["rmse"].as<double>(), 0.20);
}

// The lab's lap round the room, both drones in the default suite. Its ten objects leave room
// for one miss: the bench, seen little and from afar, is the one most often missed or misplaced.
TEST_P(Survey, AMinuteOfTheLabMeetsTheMappingBoundsLive) {
  ExpectAMinuteWithinTheBounds(GetParam(), "lab_room");
}

// Not yet in the default suite: a live run of the corridor still misses the bounds now and then
// (its four objects of the detector's classes leave no room for a miss), see the README. The
// Bebop's views of its table's west face can vote chair as much as table; the Tello can map a
// phantom bench between the chairs.
TEST_P(Survey, AMinuteOfTheCorridorMeetsTheMappingBoundsLive) {
  if (std::getenv("AMAIUS_LIVE_ACCURACY") == nullptr)
    GTEST_SKIP() << "the corridor's live minute, not yet met steadily: make test-live";
  ExpectAMinuteWithinTheBounds(GetParam(), "office_corridor");
}

INSTANTIATE_TEST_SUITE_P(
    Drones, Survey,
    ::testing::Values(DroneCase{"tello", Drone::kTello, "tello",
                                "--port 33889 --state-port 33890 --video-port 33891",
                                "--set tello.address=127.0.0.1 --set tello.command_port=33889 "
                                "--set tello.state_port=33890 "
                                "--set tello.video_port=33891 --set tello.reply_timeout_s=0.3",
                                "33900", "33910"},
                      DroneCase{"bebop", Drone::kBebop, "bebop2",
                                "--port 33944 --c2d-port 33945 --stream-port 33946",
                                "--set bebop.address=127.0.0.1 --set bebop.discovery_port=33944 "
                                "--set bebop.d2c_port=33948 "
                                "--set bebop.stream_port=33949 --set bebop.control_port=33950",
                                "33901", "33911"}),
    [](const ::testing::TestParamInfo<DroneCase>& param) { return param.param.drone; });

}  // namespace
}  // namespace amaius
