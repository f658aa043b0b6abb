// The settings of amaius with their defaults; config/amaius.yaml documents each one.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/coco_classes.h"

namespace amaius {

struct LogSettings {
  std::string level = "info";  // trace, debug, info, warn, error, critical, off
  std::string file;            // also log to this file when not empty
  bool operator==(const LogSettings&) const = default;
};

struct CameraSettings {
  std::string profile = "tello";  // a name in config/cameras/ or a path to a profile file
  bool operator==(const CameraSettings&) const = default;
};

struct VideoSettings {
  int decoder_threads = 1;            // libavcodec threads; 1 adds no latency
  bool drop_corrupt_frames = true;    // do not emit frames the decoder had to conceal
  double error_log_interval_s = 5.0;  // at most one decoder error line per interval
  bool operator==(const VideoSettings&) const = default;
};

struct DetectorSettings {
  std::string model = "yolo-fastest-1.1-xl";  // NAME (NAME.cfg + NAME.weights) or a .cfg path
  std::string model_dir;                      // first place to look for models
  int input_width_px = 0;                     // 0: the cfg's [net] width
  int input_height_px = 0;                    // 0: the cfg's [net] height
  bool letterbox = true;                      // keep the aspect ratio, pad the rest
  double confidence_threshold = 0.25;
  double nms_iou_threshold = 0.45;
  bool nms_per_class = true;
  int workers = 1;             // detector threads, one network each
  int threads_per_worker = 1;  // OpenCV threads inside each call: a forward pass, a resize
  std::vector<std::string> obstacle_classes = DefaultObstacleClasses();  // [] keeps all
  bool operator==(const DetectorSettings&) const = default;
};

// The drone links.
struct LinkSettings {
  bool flight_control = false;  // off: amaius only observes, never sends takeoff, rc or land
  bool operator==(const LinkSettings&) const = default;
};

struct TelloSettings {
  std::string address = "192.168.10.1";
  int command_port = 8889;      // the drone's
  int local_command_port = 0;   // ours; 0 lets the system choose
  int state_port = 8890;        // ours, where the drone sends state
  int video_port = 11111;       // ours, where the drone sends video
  std::string velocity_unit = "dm/s";  // of vgx, vgy, vgz: dm/s or cm/s
  double reply_timeout_s = 7.0;
  int retries = 3;
  double keepalive_s = 5.0;     // the drone lands after 15 s without a command
  double lost_after_s = 2.0;    // silence that marks the link lost
  bool operator==(const TelloSettings&) const = default;
};

struct BebopSettings {
  std::string address = "192.168.42.1";
  int discovery_port = 44444;   // the drone's TCP handshake port
  int d2c_port = 43210;         // ours: the drone sends ARNetwork frames here
  int stream_port = 55004;      // ours: RTP video
  int control_port = 55005;     // ours: RTCP
  double ack_timeout_s = 0.15;  // an acknowledged command not acknowledged by then is sent again
  int ack_retries = 5;
  double pcmd_period_s = 0.05;  // stick commands while flight control is on
  double lost_after_s = 5.0;    // silence that marks the link lost
  bool operator==(const BebopSettings&) const = default;
};

// The live survey (amaius survey, amaiusd).
struct SurveySettings {
  double map_period_s = 5.0;  // the live map is rebuilt with the SLAM's latest poses this often
  std::string drone = "tello";  // amaiusd's drone: tello or bebop
  std::string out_dir;          // amaiusd's surveys; empty: $STATE_DIRECTORY, else ./surveys
  bool journal = true;          // the crash-safe journal (journal.amj in the survey's folder)
  double journal_flush_s = 1.0;  // written to the disk at least this often
  double journal_state_s = 1.0;  // the SLAM's poses and points journaled this often
  bool journal_sync = true;     // fdatasync each flush (survives a power cut, not only a crash)
  bool operator==(const SurveySettings&) const = default;
};

// The map-update server (TCP, JSON Lines: docs/protocol.md).
struct ServerSettings {
  bool enabled = true;
  std::string listen = "127.0.0.1";  // elsewhere needs a token
  int port = 7420;
  std::string token;                 // clients send it first; required unless on loopback
  int max_clients = 64;
  int client_queue_kb = 4096;        // a client this far behind is dropped
  int max_bad_lines = 10;            // malformed requests before a client is disconnected
  double pose_rate_hz = 5;
  // UDP telemetry datagrams (docs/protocol.md) to these HOST:PORT addresses, at this rate.
  std::vector<std::string> telemetry_to;
  double telemetry_rate_hz = 5;
  bool operator==(const ServerSettings&) const = default;
};

// The simulator's sensor and detector models (amaius sim render).
struct SimSettings {
  // Telemetry as the drone measures it, before the wire's rounding.
  double velocity_noise_m_s = 0.03;
  double velocity_bias_m_s = 0.01;  // standard deviation of a constant horizontal bias
  double attitude_noise_rad = 0.005;
  double height_noise_m = 0.01;
  double stamp_jitter_s = 0.004;    // mean delay of a datagram
  // The camera.
  double image_noise_sigma = 2.0;   // grey levels
  double vignetting = 0.25;         // brightness lost in the corners
  double exposure_swing = 0.08;     // +- relative gain
  double motion_blur = 1.0;         // scale of the blur from camera motion; 0 disables it
  // The oracle detector.
  double oracle_miss_probability = 0.3;
  double oracle_false_positives_per_frame = 0.05;
  double oracle_confusion_probability = 0.05;
  double oracle_box_jitter = 0.05;  // relative to the box size
  double oracle_min_visible_fraction = 0.3;
  double oracle_max_distance_m = 8.0;
  bool operator==(const SimSettings&) const = default;
};

// Monocular SLAM (slam/).
struct SlamSettings {
  int features = 1500;             // ORB features per frame
  int pyramid_levels = 8;
  double pyramid_scale = 1.2;
  int fast_threshold = 20;         // FAST threshold, retried at fast_min_threshold per cell
  int fast_min_threshold = 7;
  int init_min_matches = 100;      // two-view initialisation
  int init_min_points = 50;
  double init_min_parallax_deg = 1.0;
  int min_tracked_points = 30;     // fewer inliers: tracking is lost
  double keyframe_min_interval_s = 0.1;  // no two keyframes closer in time
  double keyframe_max_interval_s = 1.0;  // a keyframe at least this often while tracking
  double keyframe_tracked_ratio = 0.9;   // new keyframe below this share of the reference's points
  int local_ba_iterations = 10;
  double local_ba_max_s = 0.3;     // solver time per local bundle adjustment
  double new_map_after_lost_s = 3.0;  // relocalisation failing this long starts a new map
  double join_maps_within_s = 2.0;  // at Finish: a metric map begun this soon after joins the last
  bool wait_for_mapping = false;   // true: tracking waits for each keyframe's local mapping (offline, repeatable)
  std::string scale = "window";    // metric scale and gravity: window, initialisation or none
  int scale_window_keyframes = 300;  // keyframes of the sliding window (a 60 s flight fits)
  double scale_min_path_m = 0.3;   // travel (by telemetry) before the first estimate
  bool telemetry_in_bundle_adjustment = false;  // metric maps: displacements from telemetry in local BA (experimental)
  double telemetry_prior_sigma_m = 0.005;  // metric maps: the frame's centre held to the telemetry's dead reckoning (0: off)
  double telemetry_height_sigma_m = 0.02;  // metric maps: frame and keyframe centres held to the measured height (0: off)
  double telemetry_heading_sigma_deg = 0;  // metric maps: keyframes held to the attitude's headings, up to an offset, in BA (0: off; experimental)
  double telemetry_bias_sigma_m_s = 0.01;  // prior on the velocity sensor's bias in the heading frame (0: none)
  double video_delay_s = 0;                // a frame's arrival after the telemetry of its moment
  double video_delay_search_s = 0;  // each window alignment looks this far about it (0: fixed)
  bool loop_closure = true;        // at the end, keyframes that see again what older ones saw are tied to them
  int final_adjustment_iterations = 20;  // at the end, metric maps adjusted whole with the telemetry (0: off)
  bool scale_drift_correction = true;    // at the end first, a metric map's crept scale undone
  bool operator==(const SlamSettings&) const = default;
};

// A class's plausible volume (the paper's ValidObject), in cubic metres.
struct ObjectSizeLimit {
  std::string class_name;
  double min_volume_m3 = 0;
  double max_volume_m3 = 0;
  // Its footprint's longest side at most, its shortest at least (0: any): an object outside them
  // is not of the class, whatever the detector's votes (a bench seen in parts, each taken for a
  // chair; a couch taken for a bed).
  double max_length_m = 0;
  double min_width_m = 0;
  // How deep one is at least (0: unknown): one seen from its front alone is taken this deep,
  // where the map shows nothing behind its face (a couch seen only from the room).
  double depth_m = 0;
  bool operator==(const ObjectSizeLimit&) const = default;
};

// What one kind of user needs from a passage (ADA 403.5.1 by default).
struct MobilityProfile {
  std::string name;
  double pass_width_m = 0.915;       // continuous clear width that passes
  double pinch_width_m = 0.815;      // narrower than pass but at least this: a pinch point
  double pinch_max_length_m = 0.61;  // a pinch longer than this fails
  bool operator==(const MobilityProfile&) const = default;
};

// Obstacle volumes and the accessibility map (mapping/).
struct MappingSettings {
  std::string refine = "amaius";        // amaius (incremental, robust) or paper (Algorithm 1)
  std::string front_depth = "percentile";  // percentile of the box's point depths, or closest (the paper)
  double front_depth_percentile = 0.1;
  std::string rear_depth = "bounded";   // paper (front + mean of metric width and height), spread, or bounded (paper, cut at the points behind)
  double box_margin = 0.1;              // share of the box ignored at each edge when picking points
  int min_points_in_box = 3;            // fewer: no volume
  // No volume either when more than this share of the box's points lies on the floor (below
  // floor_clearance_m): a pattern on the floor, not an obstacle. 1: off.
  double max_floor_share = 0.5;
  double min_volume_m3 = 0.005;         // ValidObject for classes not listed in size_limits
  double max_volume_m3 = 8.0;
  std::vector<ObjectSizeLimit> size_limits = {{"chair", 0.02, 1.5, 1.0},
                                              {"couch", 0.2, 6.0, 3.5, 0, 0.8},
                                              {"bench", 0.05, 4.0, 3.0},
                                              {"dining table", 0.1, 5.0, 2.5, 0.4},
                                              {"bed", 0.5, 8.0, 2.5, 0.85},
                                              {"potted plant", 0.005, 2.0},
                                              {"tv", 0.005, 1.0},
                                              {"refrigerator", 0.2, 4.0},
                                              {"vase", 0.001, 0.3, 0.6},
                                              {"umbrella", 0.005, 1.5, 1.3},
                                              {"backpack", 0.005, 0.3, 0.8},
                                              {"suitcase", 0.01, 0.5, 1.0}};
  // The limits listed for the class, or none.
  const ObjectSizeLimit* SizeLimitOf(const std::string& class_name) const {
    for (const ObjectSizeLimit& limit : size_limits) {
      if (limit.class_name == class_name) return &limit;
    }
    return nullptr;
  }
  double paper_contain_margin_m = 0.15;  // VolumeContains tolerance
  double paper_max_volume_ratio = 8.0;   // of the bigger to the smaller volume
  int paper_min_appearances = 5;         // app_min
  double merge_min_iou = 0.15;           // amaius mode: 3D overlap that merges a volume into an object
  double merge_min_shared_points = 0.3;  // or this share of its points already in the object
  int min_observations = 5;              // objects seen fewer times are not reported
  double min_confidence = 0.3;
  // An object a map has already reported (live, or before a crash) stays while its confidence is
  // at least this, so that one more view does not make it flicker off and on.
  double keep_confidence = 0.2;
  // amaius mode: objects of these classes stand on the floor; one whose underside is higher than
  // max_floor_gap_m is not reported (a pattern on a wall that the detector took for one).
  std::vector<std::string> floor_standing_classes = {"bench", "chair", "couch", "bed",
                                                     "dining table", "toilet", "refrigerator"};
  double max_floor_gap_m = 0.3;
  // amaius mode: objects of these classes hide the floor under them; one with the floor seen
  // within its footprint is not reported.
  std::vector<std::string> closed_base_classes = {"couch", "bed", "refrigerator"};
  double cell_m = 0.05;                  // occupancy grid
  double floor_clearance_m = 0.05;       // map points this far above the floor count as obstacles
  double headroom_m = 2.03;              // up to this height (ADA 307.4)
  int min_points_per_cell = 4;
  double passage_max_width_m = 1.8;      // free space narrower than this is a passage
  double passage_min_length_m = 0.3;
  double turning_diameter_m = 1.525;     // ADA 304.3
  double protrusion_min_height_m = 0.685;  // ADA 307.2
  double protrusion_limit_m = 0.1;
  std::vector<MobilityProfile> profiles = {{"ada", 0.915, 0.815, 0.61},
                                           {"manual wheelchair", 0.915, 0.815, 0.61},
                                           {"powered wheelchair", 1.0, 0.9, 0.61},
                                           {"scooter", 1.1, 0.95, 0.61},
                                           {"walker", 0.8, 0.7, 0.61}};
  bool georeference = false;  // map.geojson in WGS84 from this origin and rotation
  double origin_latitude_deg = 0, origin_longitude_deg = 0;
  double rotation_deg = 0;  // of the map's x axis, clockwise from east
  bool operator==(const MappingSettings&) const = default;
};

struct Settings {
  LogSettings log;
  CameraSettings camera;
  VideoSettings video;
  DetectorSettings detector;
  LinkSettings link;
  TelloSettings tello;
  BebopSettings bebop;
  SurveySettings survey;
  ServerSettings server;
  SimSettings sim;
  SlamSettings slam;
  MappingSettings mapping;
  bool operator==(const Settings&) const = default;
};

// The folder of the shipped configuration (config/ in the source tree).
std::filesystem::path DefaultConfigDir();

// Loads file (an empty path: the defaults) and applies the KEY=VALUE overrides.
// Throws ConfigError naming the file, line, key and what was expected.
Settings LoadSettings(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides = {});

// The same from YAML text; source names it in messages.
Settings ParseSettings(const std::string& text, const std::string& source,
                       const std::vector<std::string>& overrides = {});

}  // namespace amaius
