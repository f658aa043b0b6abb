// The files of an accessibility survey (docs/report-schema.md describes report.json):
//   report.json      objects, passages with verdicts, hazards, turning spaces, stage counts,
//                    survey metadata (schema amaius.report/1)
//   map.ply          the map points, each with the id of the object it lies in (-1 none)
//   occupancy.pgm/.yaml  the grid in the ROS map_server format
//   map.geojson      footprints, passages, turning spaces, hazards: local metres, or WGS84
//                    when the settings give a georeference
//   floorplan.svg/.png   see floorplan.h
#pragma once

#include <filesystem>
#include <string>

#include "core/settings.h"
#include "mapping/survey_mapper.h"

namespace amaius {

struct SurveyMetadata {
  std::string source;  // the recording or simulator folder
  std::string poses;   // groundtruth or slam
  std::string detections;
  std::string created_utc;
};

// One object, passage or hazard as report.json and the live protocol write it; id replaces
// the object's own (the live map keeps ids stable across rebuilds).
std::string ObjectJson(const ObjectVolume& object, int64_t id);
std::string PassageJson(const PassageReport& passage);
std::string HazardJson(const Hazard& hazard);

std::string ReportJson(const SurveyMap& map, const SurveyMetadata& meta,
                       const MappingSettings& settings);
std::string GeoJson(const SurveyMap& map, const MappingSettings& settings);

// Local metres (east, north after the configured rotation) to WGS84 longitude, latitude.
Eigen::Vector2d ToWgs84(const Eigen::Vector2d& xy_m, const MappingSettings& settings);

// Writes every file into out (created). Throws std::runtime_error naming a file that could not
// be written whole.
void WriteSurvey(const SurveyMap& map, const SurveyMetadata& meta, const MappingSettings& settings,
                 const std::filesystem::path& out);

}  // namespace amaius
