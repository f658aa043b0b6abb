// The amaius binary end to end: exit statuses, messages, and a real detect run on a clip the
// binary makes itself.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "core/detections_csv.h"
#include "core/telemetry_csv.h"
#include "core/tum_trajectory.h"
#include "drivers/video/video_file_reader.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

Result Amaius(const std::string& arguments) {
  const std::string command = std::string(AMAIUS_BINARY) + " " + arguments + " 2>&1";
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  size_t read = 0;
  while ((read = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), read);
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

fs::path Scratch() {
  fs::path dir = fs::temp_directory_path() / "amaius_cli_test";
  fs::create_directories(dir);
  return dir;
}

TEST(Cli, HelpListsTheCommands) {
  const Result result = Amaius("--help");
  EXPECT_EQ(result.status, 0);
  EXPECT_THAT(result.output, HasSubstr("detect"));
  EXPECT_THAT(result.output, HasSubstr("sim"));
  EXPECT_THAT(result.output, HasSubstr("map"));
}

TEST(Cli, DetectHelpDescribesEveryOption) {
  const Result result = Amaius("detect --help");
  EXPECT_EQ(result.status, 0);
  for (const char* option :
       {"--video FILE", "--images DIR", "--out CSV", "--gt CSV", "--model NAME", "--annotated FILE",
        "--every N", "--config FILE", "--log-level LEVEL", "--log-file FILE", "--set KEY=VALUE"}) {
    EXPECT_THAT(result.output, HasSubstr(option));
  }
}

TEST(Cli, BadUsageExitsWithTwo) {
  EXPECT_EQ(Amaius("").status, 2);
  EXPECT_EQ(Amaius("fly").status, 2);
  const Result no_input = Amaius("detect");
  EXPECT_EQ(no_input.status, 2);
  EXPECT_THAT(no_input.output, HasSubstr("give one of --video or --images"));
  EXPECT_THAT(Amaius("detect --video x.mp4 --out a.csv --bogus").output,
              HasSubstr("unknown option --bogus"));
}

TEST(Cli, MissingVideoNamesIt) {
  const Result result =
      Amaius("detect --video /nonexistent/flight.mp4 --out " + (Scratch() / "x.csv").string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.output, HasSubstr("/nonexistent/flight.mp4"));
}

TEST(Cli, BadSettingsExitWithTwoAndSayWhere) {
  const fs::path config = Scratch() / "bad.yaml";
  std::ofstream(config) << "detector:\n  workers: many\n";
  const Result from_file = Amaius("detect --images . --config " + config.string());
  EXPECT_EQ(from_file.status, 2);
  EXPECT_THAT(from_file.output, HasSubstr("bad.yaml:2: detector.workers: expected an integer"));
  const Result from_flag = Amaius("detect --images . --set detector.nms_iou_threshold=2");
  EXPECT_EQ(from_flag.status, 2);
  EXPECT_THAT(from_flag.output, HasSubstr("command line: detector.nms_iou_threshold"));
}

TEST(Cli, FinalizeSaysWhatIsWrongWithTheJournal) {
  const fs::path dir = Scratch() / "finalize";
  fs::create_directories(dir);
  fs::remove(dir / "journal.amj");
  Result result = Amaius("finalize " + dir.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.output, HasSubstr("journal.amj: no journal there"));
  std::ofstream(dir / "journal.amj") << "not a journal";
  result = Amaius("finalize " + dir.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.output, HasSubstr("not an amaius journal"));
  std::ofstream(dir / "journal.amj", std::ios::binary) << std::string("AMAIUSJ\x01", 8);
  result = Amaius("finalize " + dir.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.output, HasSubstr("does not begin with its survey record"));
  EXPECT_FALSE(fs::exists(dir / "report.json"));
}

TEST(Cli, MissingModelListsThePathsTried) {
  const Result result = Amaius("detect --images . --model yolov9-imaginary");
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.output, HasSubstr("yolov9-imaginary.{cfg,weights}"));
  EXPECT_THAT(result.output, HasSubstr("fetch-models"));
}

TEST(CliWithModels, DetectsTheBicycleInEveryFrameAndWritesTheAnnotatedVideo) {
  const fs::path dir = Scratch();
  const Result clip = Amaius(
      "sim stills /usr/share/darknet/data/dog.jpg --size 480x360 --fps 10 "
      "--seconds-per-image 1 --out " +
      (dir / "clip.mp4").string());
  ASSERT_EQ(clip.status, 0) << clip.output;
  const Result detect = Amaius("detect --video " + (dir / "clip.mp4").string() + " --out " +
                               (dir / "detections.csv").string() + " --annotated " +
                               (dir / "annotated.mp4").string());
  ASSERT_EQ(detect.status, 0) << detect.output;
  EXPECT_THAT(detect.output, HasSubstr("10 frames"));

  const DetectionsCsv csv = ReadDetectionsCsv(dir / "detections.csv");
  EXPECT_TRUE(csv.errors.empty());
  std::set<int64_t> frames_with_bicycle;
  for (const Detection& d : csv.detections) {
    EXPECT_NE(d.class_name, "dog");  // not an obstacle class
    if (d.class_name == "bicycle") frames_with_bicycle.insert(d.frame_index);
  }
  EXPECT_EQ(frames_with_bicycle.size(), 10u);
  EXPECT_NEAR(ToSeconds(csv.detections.back().t), 0.9, 1e-3);

  VideoFileReader annotated(dir / "annotated.mp4");
  int frames = 0;
  while (annotated.Next()) ++frames;
  EXPECT_EQ(frames, 10);
}

TEST(CliWithModels, EveryNthFrameOnly) {
  const fs::path dir = Scratch();
  ASSERT_EQ(Amaius("sim stills /usr/share/darknet/data/dog.jpg --size 480x360 --fps 10 "
                   "--seconds-per-image 1 --out " +
                   (dir / "clip2.mp4").string())
                .status,
            0);
  ASSERT_EQ(Amaius("detect --every 3 --video " + (dir / "clip2.mp4").string() + " --out " +
                   (dir / "every3.csv").string())
                .status,
            0);
  const DetectionsCsv csv = ReadDetectionsCsv(dir / "every3.csv");
  ASSERT_FALSE(csv.detections.empty());
  for (const Detection& d : csv.detections) EXPECT_EQ(d.frame_index % 3, 0);
}

TEST(CliSim, RendersASurveyInTheRecordingLayout) {
  const fs::path out = Scratch() / "narrow";
  fs::remove_all(out);
  const Result result = Amaius(
      std::string("sim render ") + AMAIUS_SOURCE_DIR +
      "/sim/scenes/narrow_passage.yaml --drone tello --duration 1 --seed 4 --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  for (const char* file :
       {"video.h264", "video_index.csv", "telemetry.csv", "meta.yaml", "groundtruth.txt",
        "objects.json", "visibility.csv", "oracle_detections.csv"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  VideoFileReader video(out / "video.h264");
  int frames = 0;
  while (auto frame = video.Next()) {
    EXPECT_EQ(frame->bgr.size(), cv::Size(960, 720));
    ++frames;
  }
  EXPECT_EQ(frames, 31);
  EXPECT_EQ(ReadTumTrajectory(out / "groundtruth.txt").size(), 31u);
  const TelemetryCsv telemetry = ReadTelemetryCsv(out / "telemetry.csv");
  EXPECT_TRUE(telemetry.errors.empty());
  EXPECT_EQ(telemetry.samples.size(), 11u);  // 10 Hz
  EXPECT_TRUE(ReadDetectionsCsv(out / "oracle_detections.csv").errors.empty());
  std::ifstream objects(out / "objects.json");
  const std::string json((std::istreambuf_iterator<char>(objects)), {});
  EXPECT_THAT(json, HasSubstr("\"clear_width_m\": 0.7500"));

  const Result bebop = Amaius(std::string("sim render ") + AMAIUS_SOURCE_DIR +
                              "/sim/scenes/narrow_passage.yaml --drone bebop --duration 1 --out " +
                              (Scratch() / "bebop").string());
  ASSERT_EQ(bebop.status, 0) << bebop.output;
  VideoFileReader bebop_video(Scratch() / "bebop" / "video.h264");
  const auto first = bebop_video.Next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->bgr.size(), cv::Size(856, 480));
  EXPECT_EQ(ReadTelemetryCsv(Scratch() / "bebop" / "telemetry.csv").samples.size(), 6u);  // 5 Hz
}

TEST(CliSim, EvaluatesAGroundTruthAgainstItself) {
  const fs::path out = Scratch() / "narrow_eval";
  ASSERT_EQ(Amaius(std::string("sim render ") + AMAIUS_SOURCE_DIR +
                   "/sim/scenes/narrow_passage.yaml --duration 1 --out " + out.string())
                .status,
            0);
  const Result objects = Amaius("eval objects --gt " + (out / "objects.json").string() + " --est " +
                                (out / "objects.json").string() + " --json");
  ASSERT_EQ(objects.status, 0) << objects.output;
  EXPECT_THAT(objects.output, HasSubstr("\"duplicate_rate\": 0.0000"));
  const Result traj = Amaius("eval traj --gt " + (out / "groundtruth.txt").string() + " --est " +
                             (out / "groundtruth.txt").string());
  ASSERT_EQ(traj.status, 0) << traj.output;
  EXPECT_THAT(traj.output, HasSubstr("pairs                31"));
  EXPECT_EQ(Amaius("eval passages --gt /nonexistent.json --est /nonexistent.json").status, 2);
}

TEST(CliMap, MapsASimulatorFolderAndTheEvaluatorsReadTheReport) {
  const fs::path out = Scratch() / "narrow_map";
  fs::remove_all(out);
  ASSERT_EQ(Amaius(std::string("sim render ") + AMAIUS_SOURCE_DIR +
                   "/sim/scenes/narrow_passage.yaml --duration 4 --quiet --out " + out.string())
                .status,
            0);
  const Result map =
      Amaius("map " + out.string() + " --poses groundtruth --detections oracle --routes " +
             (out / "objects.json").string() + " --quiet --out " + (out / "map").string());
  ASSERT_EQ(map.status, 0) << map.output;
  EXPECT_THAT(map.output, HasSubstr("paper   raw"));  // the stages of both modes, as Table I
  EXPECT_THAT(map.output, HasSubstr("amaius  raw"));
  EXPECT_THAT(map.output, HasSubstr("passage passage"));
  for (const char* file : {"report.json", "map.ply", "floorplan.svg", "floorplan.png",
                           "occupancy.pgm", "occupancy.yaml", "map.geojson"}) {
    EXPECT_TRUE(fs::exists(out / "map" / file)) << file;
  }
  const Result passages = Amaius("eval passages --gt " + (out / "objects.json").string() +
                                 " --est " + (out / "map/report.json").string());
  ASSERT_EQ(passages.status, 0) << passages.output;
  EXPECT_THAT(passages.output, HasSubstr("fail -> fail"));  // 750 mm, seen from the start

  const Result not_a_simulation = Amaius("map " + Scratch().string() +
                                         " --poses groundtruth --detections oracle "
                                         "--out " +
                                         (out / "x").string());
  EXPECT_EQ(not_a_simulation.status, 2);
  EXPECT_THAT(not_a_simulation.output, HasSubstr("meta.yaml"));
  EXPECT_THAT(Amaius("map " + out.string() + " --poses lidar --out x").output,
              HasSubstr("--poses"));
  EXPECT_THAT(
      Amaius("map " + out.string() + " --poses groundtruth --detections /nonexistent.csv --out " +
             (out / "x").string())
          .output,
      HasSubstr("/nonexistent.csv"));
}

}  // namespace
}  // namespace amaius
