// kill -9 of amaiusd mid-flight, then a restart: the new amaiusd recovers the survey from its
// journal (with a torn last record, as a crash mid-write leaves it) and its report holds every
// object the live map had confirmed before the journal's last flushed second.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "journal/journal_replay.h"
#include "sim/scene.h"
#include "sim/survey_render.h"

extern char** environ;

namespace amaius {
namespace {

namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

// A shell command run as its own process (exec'd, so its pid is the command's).
pid_t Spawn(const std::string& command) {
  const std::string exec = "exec " + command;
  const char* argv[] = {"sh", "-c", exec.c_str(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    return -1;
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

struct StampedLine {
  SteadyClock::time_point at;
  std::string text;
};

// The live map's objects (id -> class, centre) as a client saw them up to a time.
std::map<int64_t, std::pair<std::string, Eigen::Vector3d>> ObjectsSeenBy(
    const std::vector<StampedLine>& lines, SteadyClock::time_point until) {
  std::map<int64_t, std::pair<std::string, Eigen::Vector3d>> objects;
  const auto put = [&](const YAML::Node& o) {
    const YAML::Node c = o["centre_m"];
    objects[o["id"].as<int64_t>()] = {o["class"].as<std::string>(),
                                      {c[0].as<double>(), c[1].as<double>(), c[2].as<double>()}};
  };
  for (const StampedLine& line : lines) {
    if (line.at > until) break;
    const YAML::Node message = YAML::Load(line.text);
    const std::string type = message["type"].as<std::string>("");
    if (type == "snapshot") {
      objects.clear();
      for (const YAML::Node& o : message["objects"]) put(o);
    } else if (type == "object") {
      if (message["op"].as<std::string>() == "removed") {
        objects.erase(message["id"].as<int64_t>());
      } else {
        put(message["object"]);
      }
    }
  }
  return objects;
}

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
  std::mutex lines_mutex;
  std::vector<StampedLine> lines;
  std::this_thread::sleep_for(std::chrono::seconds(3));
  std::thread tail([&] {
    FILE* client =
        popen((amaius + " client tail --connect 127.0.0.1:35900 2>/dev/null").c_str(), "r");
    if (client == nullptr) return;
    char buffer[1 << 16];
    while (std::fgets(buffer, sizeof buffer, client) != nullptr) {
      std::lock_guard lock(lines_mutex);
      lines.push_back({SteadyClock::now(), buffer});
    }
    pclose(client);
  });
  std::this_thread::sleep_until(started + std::chrono::seconds(20));
  const auto killed_at = SteadyClock::now();
  ASSERT_EQ(kill(first, SIGKILL), 0);
  const int first_status = Wait(first);
  EXPECT_TRUE(WIFSIGNALED(first_status));
  tail.join();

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
  const journal::JournalContents journal = journal::ReadJournal(journal_file);
  EXPECT_TRUE(journal.stop_reason.empty()) << "the torn end is cut off: " << journal.stop_reason;
  ASSERT_TRUE(journal.end);
  EXPECT_EQ(journal.end->how, "recovered");
  EXPECT_GT(journal.telemetry.size(), 100u);
  EXPECT_GT(journal.views.size(), 100u);

  const YAML::Node report = YAML::LoadFile((survey / "report.json").string());
  for (const auto& [id, object] : confirmed) {
    const auto& [class_name, centre] = object;
    double nearest_m = 1e9;
    for (const YAML::Node& o : report["objects"]) {
      if (o["class"].as<std::string>() != class_name) continue;
      const YAML::Node c = o["centre_m"];
      const Eigen::Vector3d at(c[0].as<double>(), c[1].as<double>(), c[2].as<double>());
      nearest_m = std::min(nearest_m, (at - centre).norm());
    }
    EXPECT_LT(nearest_m, 0.5) << "live object " << id << " (" << class_name
                              << ") not in the recovered report";
  }
}

}  // namespace
}  // namespace amaius
