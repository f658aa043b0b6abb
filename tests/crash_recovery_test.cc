// kill -9 of amaiusd mid-flight, then a restart: the new amaiusd recovers the survey from its
// journal (with a torn last record, as a crash mid-write leaves it) and its report holds every
// object the live map had confirmed before the journal's last flushed second.
#include <gtest/gtest.h>

#include <fstream>

#include "journal/journal_replay.h"
#include "sim/scene.h"
#include "sim/survey_render.h"
#include "tests/live_survey_util.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

TEST(CrashRecovery, KillNineThenRestartRecoversEveryConfirmedObject) {
  const fs::path dir = fs::temp_directory_path() / "amaius_crash_recovery";
  fs::remove_all(dir);
  const fs::path flight = dir / "flight", surveys = dir / "surveys";
  const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/narrow_passage.yaml");
  RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir())),
               {.drone = Drone::kTello, .duration_s = 24}, flight);
  const std::string amaius = AMAIUS_BINARY, amaiusd = AMAIUSD_BINARY;
  const std::string settings =
      " --set tello.address=127.0.0.1 --set tello.command_port=35889 --set tello.state_port=35890"
      " --set tello.video_port=35891 --set tello.reply_timeout_s=0.3 --set server.port=35900"
      " --set survey.map_period_s=2 --set survey.out_dir=" +
      surveys.string();
  const pid_t emulator = Spawn(amaius + " sim tello --recording " + flight.string() +
                               " --port 35889 --state-port 35890 --video-port 35891 --duration 60"
                               " --log-level warn > " +
                               (dir / "emulator.txt").string() + " 2>&1");
  ASSERT_GT(emulator, 0);
  const auto started = SteadyClock::now();
  const pid_t first = Spawn(amaiusd + settings + " > " + (dir / "first.txt").string() + " 2>&1");
  ASSERT_GT(first, 0);

  // A client follows the live map, each line stamped as it arrives.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  StampedTail tail(amaius + " client tail --connect 127.0.0.1:35900");
  std::this_thread::sleep_until(started + std::chrono::seconds(20));
  const auto killed_at = SteadyClock::now();
  ASSERT_EQ(kill(first, SIGKILL), 0);
  const int first_status = Wait(first);
  EXPECT_TRUE(WIFSIGNALED(first_status));
  tail.Join();
  const std::vector<StampedLine> lines = tail.lines();

  const auto confirmed = ObjectsSeenBy(lines, killed_at - std::chrono::milliseconds(1500));
  ASSERT_FALSE(confirmed.empty()) << "the live map confirmed no object before the kill; "
                                  << lines.size() << " lines from the server";
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(surveys)) folders.push_back(entry.path());
  ASSERT_EQ(folders.size(), 1u);
  const fs::path survey = folders[0];
  const fs::path journal_file = survey / "journal.amj";
  ASSERT_TRUE(fs::exists(journal_file));
  EXPECT_FALSE(fs::exists(survey / "report.json"));
  EXPECT_FALSE(journal::ReadJournal(journal_file).end);
  {  // A crash in the middle of a write leaves half a record.
    std::ofstream torn(journal_file, std::ios::app | std::ios::binary);
    torn.write("\x40\x00\x00\x00\x03\x12\x34", 7);
  }

  // The restarted service finds the unfinished survey and finalizes it before surveying again.
  const pid_t second = Spawn(amaiusd + settings + " > " + (dir / "second.txt").string() + " 2>&1");
  ASSERT_GT(second, 0);
  for (int i = 0; i < 600 && !fs::exists(survey / "report.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  kill(second, SIGTERM);
  EXPECT_EQ(Wait(second), 0);
  kill(emulator, SIGTERM);
  Wait(emulator);

  for (const char* file :
       {"report.json", "floorplan.svg", "occupancy.pgm", "map.ply", "map.geojson", "trajectory.txt",
        "trajectory_kf.txt", "summary.yaml", "telemetry.csv"})
    EXPECT_TRUE(fs::exists(survey / file)) << file;
  EXPECT_TRUE(PlyHoldsObjects(survey / "map.ply"));
  const journal::JournalContents journal = journal::ReadJournal(journal_file);
  EXPECT_TRUE(journal.stop_reason.empty()) << "the torn end is cut off: " << journal.stop_reason;
  ASSERT_TRUE(journal.end);
  EXPECT_EQ(journal.end->how, "recovered");
  EXPECT_GT(journal.telemetry.size(), 100u);
  EXPECT_GT(journal.views.size(), 100u);

  const YAML::Node report = YAML::LoadFile((survey / "report.json").string());
  for (const auto& [id, object] : confirmed) {
    EXPECT_LT(NearestInReport(report, object), 0.5)
        << "live object " << id << " (" << object.class_name << ") not in the recovered report";
  }
}

}  // namespace
}  // namespace amaius
