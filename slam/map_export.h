// Writing what the SLAM made: map points as PLY, the scale history as CSV and a summary.
#pragma once

#include <filesystem>
#include <string>

#include "slam/slam.h"

namespace amaius::slam {

// ASCII PLY: x y z (world, metres once metric) and the observation count per vertex.
// Throws std::runtime_error when the file cannot be written completely.
void WritePly(const MapSnapshot& snapshot, const std::filesystem::path& path);

// t_s,scale,scale_sigma_relative,rotation_spread_deg,keyframes,applied
void WriteScaleHistory(const SlamSummary& summary, const std::filesystem::path& path);

// A YAML summary: frames tracked, lost, relocalised, keyframes, points, timing, scale.
std::string FormatSummary(const SlamSummary& summary, bool metric);

}  // namespace amaius::slam
