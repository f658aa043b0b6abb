// A recording with its video cut out between two times (the telemetry kept whole), as a
// radio link that drops the video for a while leaves it: for testing what happens after.
#pragma once

#include <filesystem>

namespace amaius {

// Writes `source` to `dir` without the video units that arrived from from_s to to_s (seconds
// after the first unit); the other files (meta.yaml's fields, ground truth) are copied.
// Throws std::runtime_error when a file cannot be read or written.
void WriteWithVideoBlackout(const std::filesystem::path& source, const std::filesystem::path& dir,
                            double from_s, double to_s);

}  // namespace amaius
