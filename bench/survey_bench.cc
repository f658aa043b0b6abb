// The live survey as it runs in the field, end to end: the Tello emulator streams a 60 s lab
// flight (looped, 30 fps, 960x720) over loopback to `amaius survey` (SLAM, detector, mapper,
// map server, journal), and a client reads its map updates. Prints:
//  - latency from a frame's arrival (its first datagram) to the client receiving the pose update
//    that reflects it, p50/p95, and the sustained rate of tracked frames;
//  - the survey's resident memory each minute, at the end, and its growth per minute;
//  - the journal's size and write time, and the time `amaius finalize` takes to recover it.
// AMAIUS_SURVEY_BENCH_S sets the flight's length (default 600 s).
#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/child_process.h"
#include "core/time.h"
#include "daemon/survey_recovery.h"
#include "sim/scene.h"
#include "sim/survey_render.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;
constexpr int kServerPort = 39900;

double RssMb(pid_t pid) {
  std::ifstream status(fmt::format("/proc/{}/status", pid));
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return 0;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1,
                         static_cast<size_t>(q * static_cast<double>(values.size() - 1) + 0.5))];
}

// Pose updates from the map server: the latency of each, from the frame's own time stamp (the
// monotonic clock both processes share) to now.
class PoseClient {
 public:
  explicit PoseClient(int port) : thread_([this, port] { Run(port); }) {}
  ~PoseClient() {
    stop_ = true;
    thread_.join();
  }
  std::vector<double> latencies_ms() {
    std::lock_guard lock(mutex_);
    return latencies_ms_;
  }
  // The live map's rebuild time, as the last status reported it.
  double map_rebuild_ms() {
    std::lock_guard lock(mutex_);
    return map_rebuild_ms_;
  }

 private:
  void Run(int port) {
    int fd = -1;
    for (int tries = 0; tries < 100 && !stop_; ++tries) {
      fd = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in address{};
      address.sin_family = AF_INET;
      address.sin_port = htons(static_cast<uint16_t>(port));
      address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0) break;
      ::close(fd);
      fd = -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (fd < 0) return;
    timeval timeout{0, 200000};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    std::string pending;
    char buffer[65536];
    while (!stop_) {
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      if (n == 0) break;
      if (n < 0) continue;
      const double now_s = ToSeconds(Clock::Now());
      pending.append(buffer, static_cast<size_t>(n));
      for (size_t end; (end = pending.find('\n')) != std::string::npos; pending.erase(0, end + 1)) {
        const std::string line = pending.substr(0, end);
        if (const size_t map = line.find(R"({"name": "map")"); map != std::string::npos) {
          const size_t mean = line.find(R"("mean_ms": )", map);
          const double ms = mean == std::string::npos ? 0 : std::atof(line.c_str() + mean + 11);
          std::lock_guard lock(mutex_);
          if (ms > 0) map_rebuild_ms_ = ms;
        }
        if (line.find(R"("type": "pose")") == std::string::npos) continue;
        const size_t at = line.find(R"("t_s": )");
        if (at == std::string::npos) continue;
        std::lock_guard lock(mutex_);
        latencies_ms_.push_back((now_s - std::atof(line.c_str() + at + 7)) * 1e3);
      }
    }
    ::close(fd);
  }
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<double> latencies_ms_;
  double map_rebuild_ms_ = 0;
  std::thread thread_;
};

std::string LineStartingWith(const fs::path& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string found;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) found = line;
  }
  return found;
}

int Run() {
  const char* seconds_env = std::getenv("AMAIUS_SURVEY_BENCH_S");
  const int seconds = seconds_env ? std::max(20, std::atoi(seconds_env)) : 600;
  const fs::path dir = fs::temp_directory_path() / "amaius_survey_bench";
  const fs::path flight = dir / "flight", survey = dir / "survey";
  if (!fs::exists(flight / "groundtruth.txt")) {
    const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/lab_room.yaml");
    RenderSurvey(scene, LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir())),
                 {.drone = Drone::kTello, .duration_s = 60}, flight);
  }
  fs::remove_all(survey);
  const std::string amaius = AMAIUS_BINARY;
  const pid_t emulator =
      Spawn(fmt::format("{} sim tello --recording {} --port 39889 --state-port 39890 --video-port "
                        "39891 --duration {} "
                        "--log-level warn > {} 2>&1",
                        amaius, flight.string(), seconds + 30, (dir / "emulator.txt").string()));
  const pid_t surveying = Spawn(fmt::format(
      "{} survey --drone tello --out {} --duration {} --set tello.address=127.0.0.1 "
      "--set tello.command_port=39889 --set tello.state_port=39890 --set tello.video_port=39891 "
      "--set server.port={} --set server.pose_rate_hz=100 --log-level warn > {} 2>&1",
      amaius, survey.string(), seconds, kServerPort, (dir / "survey.txt").string()));
  if (emulator < 0 || surveying < 0) return 1;

  std::vector<double> rss_mb;  // at the end of each minute
  {
    PoseClient client(kServerPort);
    const auto start = std::chrono::steady_clock::now();
    for (int minute = 1; minute * 60 <= seconds; ++minute) {
      std::this_thread::sleep_until(start + std::chrono::seconds(60 * minute));
      rss_mb.push_back(RssMb(surveying));
      std::printf("minute %d rss_mb=%.0f\n", minute, rss_mb.back());
      std::fflush(stdout);
    }
    std::this_thread::sleep_until(start + std::chrono::seconds(seconds - 1));
    if (rss_mb.empty()) rss_mb.push_back(RssMb(surveying));
    Wait(surveying);
    const std::vector<double> latencies = client.latencies_ms();
    const std::string slam = LineStartingWith(dir / "survey.txt", "slam: ");
    long long frames = 0, tracked = 0;
    std::sscanf(slam.c_str(), "slam: %lld frames, %lld tracked", &frames, &tracked);
    std::printf(
        "survey_live_tello_960x720_30fps seconds=%d pose_updates=%zu "
        "frame_to_update_latency_p50_ms=%.1f "
        "p95_ms=%.1f decoded_frames=%lld tracked_fps=%.1f map_rebuild_ms_at_end=%.0f\n",
        seconds, latencies.size(), Quantile(latencies, 0.5), Quantile(latencies, 0.95), frames,
        static_cast<double>(tracked) / seconds, client.map_rebuild_ms());
  }
  kill(emulator, SIGTERM);
  Wait(emulator);

  double growth = 0;  // least-squares slope of RSS over the minutes after the first
  if (rss_mb.size() >= 3) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 1; i < rss_mb.size(); ++i) {
      const double x = static_cast<double>(i + 1);
      n += 1, sx += x, sy += rss_mb[i], sxx += x * x, sxy += x * rss_mb[i];
    }
    growth = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
  std::printf("survey_memory rss_mb_at_end=%.0f growth_mb_per_minute=%.1f\n", rss_mb.back(),
              growth);
  const auto journal_bytes = fs::file_size(survey / kJournalFile);
  std::printf("survey_journal bytes=%llu mb_per_minute=%.2f %s\n",
              static_cast<unsigned long long>(journal_bytes),
              static_cast<double>(journal_bytes) / 1e6 / (seconds / 60.0),
              LineStartingWith(dir / "survey.txt", "journal: ").c_str());

  // Recovery as after a crash: a copy of the journal, finalized.
  const fs::path recovered = dir / "recovered";
  fs::remove_all(recovered);
  fs::create_directories(recovered);
  fs::copy_file(survey / kJournalFile, recovered / kJournalFile);
  const Timestamp start = Clock::Now();
  const journal::JournalContents contents = journal::ReadJournal(recovered / kJournalFile);
  const double read_s = ToSeconds(Clock::Now() - start);
  const FinalizeReport report = FinalizeSurvey(recovered);
  const double finalize_s = ToSeconds(Clock::Now() - start) - read_s;
  std::printf(
      "survey_recovery records=%lld read_s=%.2f map_and_exports_s=%.2f total_s=%.2f objects=%zu\n",
      static_cast<long long>(contents.records), read_s, finalize_s, read_s + finalize_s,
      report.survey.map.objects().objects.size());
  return 0;
}

}  // namespace
}  // namespace amaius

int main() { return amaius::Run(); }
