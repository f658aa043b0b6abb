#include "slam/map_export.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace amaius::slam {
namespace {

void Finish(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const auto k = static_cast<size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

}  // namespace

void WritePly(const MapSnapshot& snapshot, const std::filesystem::path& path) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\ncomment amaius SLAM map " << snapshot.map_index
      << (snapshot.metric ? " (metric, z up)" : " (arbitrary scale)") << "\nelement vertex "
      << snapshot.points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty int id\nproperty int "
         "observations\nend_header\n";
  for (const auto& p : snapshot.points)
    out << fmt::format("{:.4f} {:.4f} {:.4f} {} {}\n", p.position_world.x(), p.position_world.y(),
                       p.position_world.z(), p.id, p.observations);
  Finish(out, path);
}

void WriteScaleHistory(const SlamSummary& summary, const std::filesystem::path& path) {
  std::ofstream out(path);
  out << "t_s,scale,scale_sigma_relative,rotation_spread_deg,keyframes,applied\n";
  for (const ScaleRecord& r : summary.scale)
    out << fmt::format("{:.3f},{:.5f},{:.5f},{:.3f},{},{}\n", r.t_s, r.scale, r.scale_sigma,
                       r.rotation_spread_deg, r.keyframes, r.applied ? 1 : 0);
  Finish(out, path);
}

std::string FormatSummary(const SlamSummary& s, bool metric) {
  const int64_t after_init = s.frames - s.before_initialisation;
  const double tracked_share =
      after_init > 0 ? static_cast<double>(s.tracked) / static_cast<double>(after_init) : 0;
  std::string out;
  out += fmt::format("frames: {}\n", s.frames);
  out += fmt::format("initialised_frame: {}\n", s.initialised_frame);
  out += fmt::format("initialised_t_s: {:.3f}\n", s.initialised_t_s);
  out += fmt::format("tracked: {}\n", s.tracked);
  out += fmt::format("lost: {}\n", s.lost);
  out += fmt::format("tracked_after_initialisation: {:.4f}\n", tracked_share);
  out += fmt::format("relocalisations: {}\n", s.relocalisations);
  out += fmt::format("relocalisations_refused: {}\n", s.relocalisations_refused);
  out += fmt::format("scale_contradictions: {}\n", s.scale_contradictions);
  out += fmt::format("young_maps_discarded: {}\n", s.young_maps_discarded);
  out += fmt::format("maps_joined: {}\n", s.maps_joined);
  out += fmt::format("loops_closed: {}\n", s.loops_closed);
  out += fmt::format("loop_points_fused: {}\n", s.loop_points_fused);
  out += fmt::format("finish_ms: {:.0f}\n", s.finish_ms);
  out += fmt::format("maps: {}\n", s.maps);
  out += fmt::format("keyframes: {}\n", s.keyframes);
  out += fmt::format("points: {}\n", s.points);
  out += fmt::format("metric: {}\n", metric);
  if (!s.scale.empty()) {
    const ScaleRecord& last = s.scale.back();
    out += fmt::format("scale_estimates: {}\n", s.scale.size());
    out += fmt::format("scale_final: {:.5f}\n", last.scale);
    out += fmt::format("scale_sigma_relative: {:.5f}\n", last.scale_sigma);
    out += fmt::format("scale_corrections_refused: {}\n", s.scale_corrections_refused);
    out += fmt::format("video_delay_s: {:.3f}\n", s.video_delay_s);
  }
  out += fmt::format("tracking_ms_median: {:.2f}\n", Percentile(s.tracking_ms, 0.5));
  out += fmt::format("tracking_ms_p95: {:.2f}\n", Percentile(s.tracking_ms, 0.95));
  out += fmt::format("local_mapping_ms_median: {:.1f}\n", Percentile(s.mapping.keyframe_ms, 0.5));
  int max_queue = 0;
  for (int q : s.mapping.queue_length) max_queue = std::max(max_queue, q);
  out += fmt::format("keyframe_queue_max: {}\n", max_queue);
  out +=
      fmt::format("points_created: {}\npoints_culled: {}\npoints_fused: {}\nkeyframes_culled: {}\n",
                  s.mapping.points_created, s.mapping.points_culled, s.mapping.points_fused,
                  s.mapping.keyframes_culled);
  return out;
}

}  // namespace amaius::slam
