// What a Darknet .cfg says about its network: the input size and how many weights it needs,
// so that a weights file of the wrong size is a clear error before OpenCV reads it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core/types.hpp>

namespace amaius {

struct DarknetCfg {
  cv::Size input_size;       // [net] width x height
  int channels = 3;          // [net] channels
  int64_t weight_count = 0;  // floats in the .weights file after its header
  int yolo_layers = 0;       // [yolo] / [region] output layers
};

// Throws std::runtime_error naming the file and line of what it cannot understand.
DarknetCfg ReadDarknetCfg(const std::filesystem::path& cfg);

// Throws std::runtime_error when the weights file's size does not fit the cfg (a 16- or 20-byte
// header, then weight_count floats).
void CheckDarknetWeights(const DarknetCfg& cfg, const std::filesystem::path& weights);

}  // namespace amaius
