#include "sim/video_blackout.h"

#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>

#include "drivers/recording/recording.h"

namespace amaius {

namespace fs = std::filesystem;

void WriteWithVideoBlackout(const fs::path& source, const fs::path& dir, double from_s,
                            double to_s) {
  const Recording recording = ReadRecording(source);
  // The recording's own files are written anew; meta.yaml's counts come from the writer.
  const std::set<std::string> rewritten{"video.h264", "video_index.csv", "telemetry.csv",
                                        "meta.yaml"};
  RecordingWriter writer(dir);
  const double start_s = recording.video.empty() ? 0 : ToSeconds(recording.video.front().t);
  for (const RecordedUnit& unit : recording.video) {
    const double t_s = ToSeconds(unit.t) - start_s;
    if (t_s < from_s || t_s >= to_s) writer.AddVideo(unit.bytes, unit.t);
  }
  for (const TelemetrySample& sample : recording.telemetry) writer.AddTelemetry(sample);
  std::map<std::string, std::string> meta;
  if (fs::exists(source / "meta.yaml")) {
    for (const auto& field : YAML::LoadFile((source / "meta.yaml").string())) {
      const std::string key = field.first.as<std::string>();
      if (field.second.IsScalar() && key != "frames" && key != "telemetry_samples")
        meta[key] = field.second.as<std::string>();
    }
  }
  writer.Close(meta);
  for (const fs::directory_entry& entry : fs::directory_iterator(source))
    if (entry.is_regular_file() && !rewritten.count(entry.path().filename().string()))
      fs::copy_file(entry.path(), dir / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
}

}  // namespace amaius
