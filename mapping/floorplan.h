// The floor plan a person reads: occupied cells, free space, unknown, the objects with their
// labels, passages coloured by the ADA verdict with their clear width written, turning
// spaces, hazards, a scale bar, the axes and a legend. As SVG and as PNG.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "mapping/survey_mapper.h"

namespace amaius {

std::string FloorplanSvg(const SurveyMap& map);
cv::Mat FloorplanImage(const SurveyMap& map, double pixels_per_m = 100);

}  // namespace amaius
