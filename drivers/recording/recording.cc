#include "drivers/recording/recording.h"

#include <fmt/format.h>

#include <cstdio>
#include <iterator>

namespace amaius {

namespace {

// The folder, created first: the member files open in it.
std::filesystem::path Created(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

RecordingWriter::RecordingWriter(const std::filesystem::path& dir)
    : dir_(Created(dir)),
      video_(dir / "video.h264", std::ios::binary),
      index_(dir / "video_index.csv", "frame,t_s,offset_bytes,size_bytes"),
      telemetry_(dir / "telemetry.csv") {
  if (!video_) throw std::runtime_error("cannot create " + (dir / "video.h264").string());
}

void RecordingWriter::AddVideo(std::span<const uint8_t> access_unit, Timestamp arrival) {
  video_.write(reinterpret_cast<const char*>(access_unit.data()), static_cast<std::streamsize>(access_unit.size()));
  index_.stream() << fmt::format("{},{:.6f},{},{}\n", frames_, ToSeconds(arrival), offset_, access_unit.size());
  offset_ += static_cast<int64_t>(access_unit.size());
  ++frames_;
}

void RecordingWriter::Flush() {
  video_.flush();
  index_.stream().flush();
  telemetry_.Flush();
  if (!video_ || !index_.stream()) throw std::runtime_error("writing the recording in " + dir_.string() + " failed (disk full?)");
}

void RecordingWriter::Close(const std::map<std::string, std::string>& meta) {
  Flush();
  std::ofstream file(dir_ / "meta.yaml");
  for (const auto& [key, value] : meta) file << key << ": " << value << '\n';
  file << "frames: " << frames_ << "\ntelemetry_samples: " << telemetry_samples_ << '\n';
  file.flush();
  if (!file) throw std::runtime_error("writing meta.yaml in " + dir_.string() + " failed");
  video_.close();
  index_.Close();
  telemetry_.Close();
}

Recording ReadRecording(const std::filesystem::path& dir) {
  std::ifstream video(dir / "video.h264", std::ios::binary);
  std::ifstream index(dir / "video_index.csv");
  if (!video || !index) throw std::runtime_error("not a recording: " + dir.string() + " lacks video.h264 or video_index.csv");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(video)), {});
  Recording recording;
  std::string line;
  std::getline(index, line);
  for (int number = 2; std::getline(index, line); ++number) {
    long long frame = 0, offset = 0, size = 0;
    double t = 0;
    if (std::sscanf(line.c_str(), "%lld,%lf,%lld,%lld", &frame, &t, &offset, &size) != 4 || offset < 0 ||
        size < 0 || static_cast<uint64_t>(offset) + static_cast<uint64_t>(size) > bytes.size()) {
      // A recording cut short ends with a row whose bytes never reached the disk.
      recording.errors.push_back(fmt::format("{}:{}: '{}' is not a unit of video.h264", (dir / "video_index.csv").string(), number, line));
      continue;
    }
    recording.video.push_back({FromSeconds(t), std::vector<uint8_t>(bytes.begin() + offset, bytes.begin() + offset + size)});
  }
  TelemetryCsv telemetry = ReadTelemetryCsv(dir / "telemetry.csv");
  recording.telemetry = std::move(telemetry.samples);
  recording.errors.insert(recording.errors.end(), telemetry.errors.begin(), telemetry.errors.end());
  return recording;
}

}  // namespace amaius
