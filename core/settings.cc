#include "core/settings.h"

#include "core/config_reader.h"

namespace amaius {
namespace {

void Bind(ConfigReader& reader, LogSettings& log) {
  reader.ReadChoice("level", log.level, {"trace", "debug", "info", "warn", "error", "critical", "off"});
  reader.Read("file", log.file);
}

void Bind(ConfigReader& reader, CameraSettings& camera) {
  reader.Read("profile", camera.profile);
  if (camera.profile.empty()) reader.Fail("profile", "a camera profile name or path");
}

void Bind(ConfigReader& reader, VideoSettings& video) {
  reader.Read("decoder_threads", video.decoder_threads, 1, 16);
  reader.Read("drop_corrupt_frames", video.drop_corrupt_frames);
  reader.Read("error_log_interval_s", video.error_log_interval_s, 0.0, 3600.0);
}

void ReadCocoClasses(ConfigReader& reader, const char* key, std::vector<std::string>& names) {
  reader.Read(key, names);
  for (const auto& name : names) {
    if (!CocoClassId(name)) {
      reader.Fail(key, "COCO class names ('" + name + "' is not one)");
      break;
    }
  }
}

void Bind(ConfigReader& reader, DetectorSettings& detector) {
  reader.Read("model", detector.model);
  if (detector.model.empty()) reader.Fail("model", "a model name or a .cfg path");
  reader.Read("model_dir", detector.model_dir);
  // Darknet nets downsample by 32.
  reader.Read("input_width_px", detector.input_width_px, 0, 4096);
  reader.Read("input_height_px", detector.input_height_px, 0, 4096);
  if (detector.input_width_px % 32 != 0) reader.Fail("input_width_px", "0 or a multiple of 32");
  if (detector.input_height_px % 32 != 0) reader.Fail("input_height_px", "0 or a multiple of 32");
  reader.Read("letterbox", detector.letterbox);
  reader.Read("confidence_threshold", detector.confidence_threshold, 0.0, 1.0);
  reader.Read("nms_iou_threshold", detector.nms_iou_threshold, 0.0, 1.0);
  reader.Read("nms_per_class", detector.nms_per_class);
  reader.Read("workers", detector.workers, 1, 64);
  reader.Read("threads_per_worker", detector.threads_per_worker, 1, 64);
  ReadCocoClasses(reader, "obstacle_classes", detector.obstacle_classes);
}

void Bind(ConfigReader& reader, LinkSettings& link) { reader.Read("flight_control", link.flight_control); }

void Bind(ConfigReader& reader, BebopSettings& bebop) {
  reader.Read("address", bebop.address);
  reader.Read("discovery_port", bebop.discovery_port, 1, 65535);
  reader.Read("d2c_port", bebop.d2c_port, 1, 65535);
  reader.Read("stream_port", bebop.stream_port, 1, 65535);
  reader.Read("control_port", bebop.control_port, 1, 65535);
  reader.Read("ack_timeout_s", bebop.ack_timeout_s, 0.01, 10.0);
  reader.Read("ack_retries", bebop.ack_retries, 0, 100);
  reader.Read("pcmd_period_s", bebop.pcmd_period_s, 0.01, 1.0);
  reader.Read("lost_after_s", bebop.lost_after_s, 0.1, 60.0);
}

void Bind(ConfigReader& reader, SurveySettings& survey) {
  reader.Read("map_period_s", survey.map_period_s, 0.5, 600.0);
  reader.ReadChoice("drone", survey.drone, {"tello", "bebop"});
  reader.Read("out_dir", survey.out_dir);
  reader.Read("journal", survey.journal);
  reader.Read("journal_flush_s", survey.journal_flush_s, 0.05, 1.0);
  reader.Read("journal_state_s", survey.journal_state_s, 0.05, 60.0);
  reader.Read("journal_sync", survey.journal_sync);
}

void Bind(ConfigReader& reader, ServerSettings& server) {
  reader.Read("enabled", server.enabled);
  reader.Read("listen", server.listen);
  reader.Read("port", server.port, 1, 65535);
  reader.Read("token", server.token);
  reader.Read("max_clients", server.max_clients, 1, 10000);
  reader.Read("client_queue_kb", server.client_queue_kb, 16, 1 << 20);
  reader.Read("max_bad_lines", server.max_bad_lines, 1, 10000);
  reader.Read("pose_rate_hz", server.pose_rate_hz, 0.1, 100.0);
  reader.Read("telemetry_to", server.telemetry_to);
  reader.Read("telemetry_rate_hz", server.telemetry_rate_hz, 0.1, 100.0);
}

void Bind(ConfigReader& reader, TelloSettings& tello) {
  reader.Read("address", tello.address);
  reader.Read("command_port", tello.command_port, 1, 65535);
  reader.Read("local_command_port", tello.local_command_port, 0, 65535);
  reader.Read("state_port", tello.state_port, 1, 65535);
  reader.Read("video_port", tello.video_port, 1, 65535);
  reader.ReadChoice("velocity_unit", tello.velocity_unit, {"dm/s", "cm/s"});
  reader.Read("reply_timeout_s", tello.reply_timeout_s, 0.01, 60.0);
  reader.Read("retries", tello.retries, 0, 20);
  reader.Read("keepalive_s", tello.keepalive_s, 0.1, 14.0);
  reader.Read("lost_after_s", tello.lost_after_s, 0.1, 60.0);
}

void Bind(ConfigReader& reader, SimSettings& sim) {
  reader.Read("velocity_noise_m_s", sim.velocity_noise_m_s, 0.0, 5.0);
  reader.Read("velocity_bias_m_s", sim.velocity_bias_m_s, 0.0, 5.0);
  reader.Read("attitude_noise_rad", sim.attitude_noise_rad, 0.0, 1.0);
  reader.Read("height_noise_m", sim.height_noise_m, 0.0, 5.0);
  reader.Read("stamp_jitter_s", sim.stamp_jitter_s, 0.0, 1.0);
  reader.Read("image_noise_sigma", sim.image_noise_sigma, 0.0, 100.0);
  reader.Read("vignetting", sim.vignetting, 0.0, 1.0);
  reader.Read("exposure_swing", sim.exposure_swing, 0.0, 1.0);
  reader.Read("motion_blur", sim.motion_blur, 0.0, 10.0);
  reader.Read("oracle_miss_probability", sim.oracle_miss_probability, 0.0, 1.0);
  reader.Read("oracle_false_positives_per_frame", sim.oracle_false_positives_per_frame, 0.0, 100.0);
  reader.Read("oracle_confusion_probability", sim.oracle_confusion_probability, 0.0, 1.0);
  reader.Read("oracle_box_jitter", sim.oracle_box_jitter, 0.0, 1.0);
  reader.Read("oracle_min_visible_fraction", sim.oracle_min_visible_fraction, 0.0, 1.0);
  reader.Read("oracle_max_distance_m", sim.oracle_max_distance_m, 0.0, 1000.0);
}

void Bind(ConfigReader& reader, SlamSettings& slam) {
  reader.Read("features", slam.features, 100, 20000);
  reader.Read("pyramid_levels", slam.pyramid_levels, 1, 16);
  reader.Read("pyramid_scale", slam.pyramid_scale, 1.05, 2.0);
  reader.Read("fast_threshold", slam.fast_threshold, 1, 255);
  reader.Read("fast_min_threshold", slam.fast_min_threshold, 1, 255);
  reader.Read("init_min_matches", slam.init_min_matches, 8, 10000);
  reader.Read("init_min_points", slam.init_min_points, 8, 10000);
  reader.Read("init_min_parallax_deg", slam.init_min_parallax_deg, 0.0, 45.0);
  reader.Read("min_tracked_points", slam.min_tracked_points, 6, 10000);
  reader.Read("keyframe_min_interval_s", slam.keyframe_min_interval_s, 0.0, 60.0);
  reader.Read("keyframe_max_interval_s", slam.keyframe_max_interval_s, 0.01, 60.0);
  reader.Read("keyframe_tracked_ratio", slam.keyframe_tracked_ratio, 0.1, 1.0);
  reader.Read("local_ba_iterations", slam.local_ba_iterations, 0, 100);
  reader.Read("local_ba_max_s", slam.local_ba_max_s, 0.001, 10.0);
  reader.Read("new_map_after_lost_s", slam.new_map_after_lost_s, 0.1, 3600.0);
  reader.Read("join_maps_within_s", slam.join_maps_within_s, 0.0, 3600.0);
  reader.Read("wait_for_mapping", slam.wait_for_mapping);
  reader.ReadChoice("scale", slam.scale, {"window", "initialisation", "none"});
  reader.Read("scale_window_keyframes", slam.scale_window_keyframes, 3, 10000);
  reader.Read("scale_min_path_m", slam.scale_min_path_m, 0.0, 100.0);
  reader.Read("telemetry_in_bundle_adjustment", slam.telemetry_in_bundle_adjustment);
  reader.Read("telemetry_prior_sigma_m", slam.telemetry_prior_sigma_m, 0.0, 10.0);
  reader.Read("telemetry_height_sigma_m", slam.telemetry_height_sigma_m, 0.0, 10.0);
  reader.Read("telemetry_heading_sigma_deg", slam.telemetry_heading_sigma_deg, 0.0, 180.0);
  reader.Read("telemetry_bias_sigma_m_s", slam.telemetry_bias_sigma_m_s, 0.0, 1.0);
  reader.Read("video_delay_s", slam.video_delay_s, -1.0, 1.0);
  reader.Read("video_delay_search_s", slam.video_delay_search_s, 0.0, 1.0);
  reader.Read("loop_closure", slam.loop_closure);
  reader.Read("final_adjustment_iterations", slam.final_adjustment_iterations, 0, 1000);
  reader.Read("scale_drift_correction", slam.scale_drift_correction);
}

void Bind(ConfigReader& reader, MappingSettings& m) {
  reader.ReadChoice("refine", m.refine, {"amaius", "paper"});
  reader.ReadChoice("front_depth", m.front_depth, {"percentile", "closest"});
  reader.Read("front_depth_percentile", m.front_depth_percentile, 0.0, 1.0);
  reader.ReadChoice("rear_depth", m.rear_depth, {"paper", "spread", "bounded"});
  reader.Read("box_margin", m.box_margin, 0.0, 0.45);
  reader.Read("min_points_in_box", m.min_points_in_box, 1, 100000);
  reader.Read("max_floor_share", m.max_floor_share, 0.0, 1.0);
  reader.Read("min_volume_m3", m.min_volume_m3, 0.0, 1000.0);
  reader.Read("max_volume_m3", m.max_volume_m3, 0.0, 1000.0);
  if (reader.Has("size_limits")) m.size_limits.clear();
  reader.List("size_limits", [&](ConfigReader& r, size_t) {
    ObjectSizeLimit& limit = m.size_limits.emplace_back();
    r.Read("class", limit.class_name);
    r.Read("min_volume_m3", limit.min_volume_m3, 0.0, 1000.0);
    r.Read("max_volume_m3", limit.max_volume_m3, 0.0, 1000.0);
    r.Read("max_length_m", limit.max_length_m, 0.0, 100.0);
    r.Read("min_width_m", limit.min_width_m, 0.0, 100.0);
    r.Read("depth_m", limit.depth_m, 0.0, 100.0);
  });
  reader.Read("paper_contain_margin_m", m.paper_contain_margin_m, 0.0, 10.0);
  reader.Read("paper_max_volume_ratio", m.paper_max_volume_ratio, 1.0, 1e6);
  reader.Read("paper_min_appearances", m.paper_min_appearances, 1, 1000000);
  reader.Read("merge_min_iou", m.merge_min_iou, 0.0, 1.0);
  reader.Read("merge_min_shared_points", m.merge_min_shared_points, 0.0, 1.0);
  reader.Read("min_observations", m.min_observations, 1, 1000000);
  reader.Read("min_confidence", m.min_confidence, 0.0, 1.0);
  reader.Read("keep_confidence", m.keep_confidence, 0.0, 1.0);
  if (m.keep_confidence > m.min_confidence)
    reader.Fail("keep_confidence", "at most min_confidence");
  ReadCocoClasses(reader, "floor_standing_classes", m.floor_standing_classes);
  reader.Read("max_floor_gap_m", m.max_floor_gap_m, 0.0, 10.0);
  ReadCocoClasses(reader, "closed_base_classes", m.closed_base_classes);
  reader.Read("cell_m", m.cell_m, 0.005, 1.0);
  reader.Read("floor_clearance_m", m.floor_clearance_m, 0.0, 1.0);
  reader.Read("headroom_m", m.headroom_m, 0.5, 10.0);
  reader.Read("min_points_per_cell", m.min_points_per_cell, 1, 10000);
  reader.Read("passage_max_width_m", m.passage_max_width_m, 0.1, 20.0);
  reader.Read("passage_min_length_m", m.passage_min_length_m, 0.0, 100.0);
  reader.Read("turning_diameter_m", m.turning_diameter_m, 0.1, 10.0);
  reader.Read("protrusion_min_height_m", m.protrusion_min_height_m, 0.0, 10.0);
  reader.Read("protrusion_limit_m", m.protrusion_limit_m, 0.0, 10.0);
  if (reader.Has("profiles")) m.profiles.clear();
  reader.List("profiles", [&](ConfigReader& r, size_t) {
    MobilityProfile& profile = m.profiles.emplace_back();
    r.Read("name", profile.name);
    r.Read("pass_width_m", profile.pass_width_m, 0.1, 10.0);
    r.Read("pinch_width_m", profile.pinch_width_m, 0.1, 10.0);
    r.Read("pinch_max_length_m", profile.pinch_max_length_m, 0.0, 100.0);
  });
  reader.Read("georeference", m.georeference);
  reader.Read("origin_latitude_deg", m.origin_latitude_deg, -90.0, 90.0);
  reader.Read("origin_longitude_deg", m.origin_longitude_deg, -180.0, 180.0);
  reader.Read("rotation_deg", m.rotation_deg, -360.0, 360.0);
}

}  // namespace

std::filesystem::path DefaultConfigDir() { return AMAIUS_CONFIG_DIR; }

namespace {

Settings BindSettings(YAML::Node root, const std::string& source,
                      const std::vector<std::string>& overrides) {
  std::set<std::string> overridden;
  for (const auto& assignment : overrides) overridden.insert(ApplyOverride(root, assignment));

  Settings settings;
  ConfigReader reader(root, source, std::move(overridden));
  reader.Section("log", [&](ConfigReader& r) { Bind(r, settings.log); });
  reader.Section("camera", [&](ConfigReader& r) { Bind(r, settings.camera); });
  reader.Section("video", [&](ConfigReader& r) { Bind(r, settings.video); });
  reader.Section("detector", [&](ConfigReader& r) { Bind(r, settings.detector); });
  reader.Section("link", [&](ConfigReader& r) { Bind(r, settings.link); });
  reader.Section("tello", [&](ConfigReader& r) { Bind(r, settings.tello); });
  reader.Section("bebop", [&](ConfigReader& r) { Bind(r, settings.bebop); });
  reader.Section("survey", [&](ConfigReader& r) { Bind(r, settings.survey); });
  reader.Section("server", [&](ConfigReader& r) { Bind(r, settings.server); });
  reader.Section("sim", [&](ConfigReader& r) { Bind(r, settings.sim); });
  reader.Section("slam", [&](ConfigReader& r) { Bind(r, settings.slam); });
  reader.Section("mapping", [&](ConfigReader& r) { Bind(r, settings.mapping); });
  reader.Finish();
  return settings;
}

}  // namespace

Settings LoadSettings(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides) {
  if (file.empty()) return BindSettings(YAML::Node(YAML::NodeType::Map), "defaults", overrides);
  return BindSettings(LoadYamlFile(file), file.string(), overrides);
}

Settings ParseSettings(const std::string& text, const std::string& source,
                       const std::vector<std::string>& overrides) {
  return BindSettings(ParseYaml(text, source), source, overrides);
}

}  // namespace amaius
