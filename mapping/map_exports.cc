#include "mapping/map_exports.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mapping/floorplan.h"

namespace amaius {
namespace {

constexpr double kEarthRadiusM = 6378137.0;

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out;
}

std::string Vec(const Eigen::Vector2d& v) { return fmt::format("[{:.4f}, {:.4f}]", v.x(), v.y()); }
std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("[{:.4f}, {:.4f}, {:.4f}]", v.x(), v.y(), v.z());
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string() + " (disk full?)");
}

std::string Stages(const RefinementStages& s) {
  return fmt::format(R"({{"raw": {}, "valid": {}, "merged": {}, "reported": {}}})", s.raw, s.valid,
                     s.merged, s.reported);
}

}  // namespace

Eigen::Vector2d ToWgs84(const Eigen::Vector2d& xy_m, const MappingSettings& settings) {
  const double theta = settings.rotation_deg * M_PI / 180;
  const double east = xy_m.x() * std::cos(theta) + xy_m.y() * std::sin(theta);
  const double north = -xy_m.x() * std::sin(theta) + xy_m.y() * std::cos(theta);
  const double lat0 = settings.origin_latitude_deg * M_PI / 180;
  return {settings.origin_longitude_deg + east / (kEarthRadiusM * std::cos(lat0)) * 180 / M_PI,
          settings.origin_latitude_deg + north / kEarthRadiusM * 180 / M_PI};
}

std::string ObjectJson(const ObjectVolume& o, int64_t id) {
  return fmt::format(
      R"({{"id": {}, "class": "{}", "centre_m": {}, "size_m": {}, "yaw_rad": {:.4f}, "confidence": {:.3f}, )"
      R"("observations": {}, "first_seen_s": {:.3f}, "last_seen_s": {:.3f}, "points": {}}})",
      id, Escape(o.class_name), Vec(o.box.centre_m), Vec(o.box.size_m), o.box.yaw_rad, o.confidence, o.appearances,
      o.first_seen_s, o.last_seen_s, o.point_ids.size());
}

std::string PassageJson(const PassageReport& p) {
  std::vector<std::string> verdicts, limiters;
  for (const auto& v : p.verdicts) {
    verdicts.push_back(fmt::format(R"({{"profile": "{}", "verdict": "{}", "narrow_length_m": {:.3f}}})",
                                   Escape(v.profile), VerdictName(v.verdict), v.narrow_length_m));
  }
  for (const auto& l : p.limiters) {
    limiters.push_back(fmt::format(R"({{"object": {}, "width_gained_m": {:.3f}}})", l.object, l.width_gained_m));
  }
  return fmt::format(
      R"({{"name": "{}", "declared": {}, "from_m": {}, "to_m": {}, "length_m": {:.3f}, "clear_width_m": {:.4f}, )"
      R"("narrowest_m": {}, "verdicts": [{}], "limiting_objects": [{}]}})",
      Escape(p.name), p.declared, Vec(p.from_m), Vec(p.to_m), p.length_m, p.clear_width_m, Vec(p.narrowest_m),
      fmt::join(verdicts, ", "), fmt::join(limiters, ", "));
}

std::string HazardJson(const Hazard& h) {
  return fmt::format(R"({{"object": {}, "kind": "protruding", "underside_m": {:.3f}, "protrusion_m": {:.3f}}})",
                     h.object, h.underside_m, h.protrusion_m);
}

std::string ReportJson(const SurveyMap& map, const SurveyMetadata& meta,
                       const MappingSettings& settings) {
  std::vector<std::string> objects, passages, hazards, turning;
  for (const ObjectVolume& o : map.objects().objects) objects.push_back(ObjectJson(o, o.id));
  for (const PassageReport& p : map.access.passages) passages.push_back(PassageJson(p));
  for (const Hazard& h : map.access.hazards) hazards.push_back(HazardJson(h));
  for (const TurningSpace& t : map.access.turning_spaces) {
    turning.push_back(fmt::format(R"({{"centre_m": {}, "clear_diameter_m": {:.3f}}})",
                                  Vec(t.centre_m), t.clear_diameter_m));
  }
  const FloorPlane& floor = map.access.floor;
  return fmt::format(
      R"({{"schema": "amaius.report/1",)"
      "\n"
      R"( "survey": {{"source": "{}", "poses": "{}", "detections": "{}", "created_utc": "{}", "duration_s": {:.2f}, "frames": {}, "refinement": "{}"}},)"
      "\n"
      R"( "frame": {{"units": "m", "z": "up, gravity-aligned", "floor": {{"found": {}, "height_m": {:.4f}, "tilt_deg": {:.3f}, "inliers": {}}}, "georeference": {}}},)"
      "\n"
      R"( "stages": {{"volumes_built": {}, "detections_without_points": {}, "detections_on_floor": {}, "paper": {}, "amaius": {}}},)"
      "\n"
      R"( "objects": [{}],)"
      "\n"
      R"( "passages": [{}],)"
      "\n"
      R"( "hazards": [{}],)"
      "\n"
      R"( "turning_spaces": [{}]}})"
      "\n",
      Escape(meta.source), meta.poses, Escape(meta.detections), meta.created_utc, map.duration_s,
      map.frames, map.paper_chosen ? "paper" : "amaius", floor.found, floor.c, floor.TiltDeg(),
      floor.inliers,
      settings.georeference
          ? fmt::format(
                R"({{"latitude_deg": {:.8f}, "longitude_deg": {:.8f}, "rotation_deg": {}}})",
                settings.origin_latitude_deg, settings.origin_longitude_deg, settings.rotation_deg)
          : "null",
      map.volumes.volumes, map.volumes.without_points, map.volumes.on_floor,
      Stages(map.paper.stages),
      Stages(map.amaius.stages), fmt::join(objects, ",\n  "), fmt::join(passages, ",\n  "),
      fmt::join(hazards, ", "), fmt::join(turning, ", "));
}

std::string GeoJson(const SurveyMap& map, const MappingSettings& settings) {
  const auto point = [&](const Eigen::Vector2d& xy) {
    const Eigen::Vector2d p = settings.georeference ? ToWgs84(xy, settings) : xy;
    return settings.georeference ? fmt::format("[{:.8f}, {:.8f}]", p.x(), p.y()) : Vec(p);
  };
  std::vector<std::string> features;
  for (const ObjectVolume& o : map.objects().objects) {
    std::vector<std::string> ring;
    const auto corners = o.box.FootprintCorners();
    for (size_t i = 0; i <= 4; ++i) ring.push_back(point(corners[i % 4]));
    features.push_back(fmt::format(
        R"({{"type": "Feature", "geometry": {{"type": "Polygon", "coordinates": [[{}]]}}, )"
        R"("properties": {{"kind": "object", "id": {}, "class": "{}", "height_m": {:.3f}}}}})",
        fmt::join(ring, ", "), o.id, Escape(o.class_name), o.box.size_m.z()));
  }
  for (const PassageReport& p : map.access.passages) {
    const std::string verdict = p.verdicts.empty() ? "" : VerdictName(p.verdicts.front().verdict);
    features.push_back(fmt::format(
        R"({{"type": "Feature", "geometry": {{"type": "LineString", "coordinates": [{}, {}]}}, )"
        R"("properties": {{"kind": "passage", "name": "{}", "clear_width_m": {:.4f}, "verdict": "{}"}}}})",
        point(p.from_m), point(p.to_m), Escape(p.name), p.clear_width_m, verdict));
  }
  for (const TurningSpace& t : map.access.turning_spaces) {
    features.push_back(
        fmt::format(R"({{"type": "Feature", "geometry": {{"type": "Point", "coordinates": {}}}, )"
                    R"("properties": {{"kind": "turning space", "clear_diameter_m": {:.3f}}}}})",
                    point(t.centre_m), t.clear_diameter_m));
  }
  return fmt::format(R"({{"type": "FeatureCollection", "crs_note": "{}", "features": [{}]}})"
                     "\n",
                     settings.georeference ? "WGS84 longitude, latitude" : "local metres, z up",
                     fmt::join(features, ",\n "));
}

void WriteSurvey(const SurveyMap& map, const SurveyMetadata& meta, const MappingSettings& settings,
                 const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  WriteText(out / "report.json", ReportJson(map, meta, settings));
  WriteText(out / "map.geojson", GeoJson(map, settings));
  WriteText(out / "floorplan.svg", FloorplanSvg(map));
  if (!cv::imwrite((out / "floorplan.png").string(), FloorplanImage(map))) {
    throw std::runtime_error("cannot write " + (out / "floorplan.png").string());
  }
  // ROS map_server: row 0 is the top (largest y); 0 occupied, 254 free, 205 unknown.
  const OccupancyGrid& grid = map.access.grid;
  cv::Mat1b pgm(grid.state.size(), static_cast<uint8_t>(205));
  pgm.setTo(254, grid.state == kFree);
  pgm.setTo(0, grid.state == kOccupied);
  cv::flip(pgm, pgm, 0);
  if (!cv::imwrite((out / "occupancy.pgm").string(), pgm)) {
    throw std::runtime_error("cannot write " + (out / "occupancy.pgm").string());
  }
  WriteText(
      out / "occupancy.yaml",
      fmt::format("image: occupancy.pgm\nresolution: {}\norigin: [{:.4f}, {:.4f}, 0.0]\nnegate: 0\n"
                  "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
                  grid.cell_m, grid.origin_m.x(), grid.origin_m.y()));
  std::string ply = fmt::format(
      "ply\nformat ascii 1.0\ncomment amaius map points, object -1: none\nelement vertex {}\n"
      "property float x\nproperty float y\nproperty float z\nproperty int object\nend_header\n",
      map.points_world.size());
  for (size_t i = 0; i < map.points_world.size(); ++i) {
    const Eigen::Vector3d& p = map.points_world[i];
    ply += fmt::format("{:.4f} {:.4f} {:.4f} {}\n", p.x(), p.y(), p.z(), map.point_objects[i]);
  }
  WriteText(out / "map.ply", ply);
}

}  // namespace amaius
