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
  int threads_per_worker = 1;  // OpenCV threads inside each network's forward pass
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
  bool wait_for_mapping = false;   // true: tracking waits for each keyframe's local mapping (offline, repeatable)
  std::string scale = "window";    // metric scale and gravity: window, initialisation or none
  int scale_window_keyframes = 300;  // keyframes of the sliding window (a 60 s flight fits)
  double scale_min_path_m = 0.3;   // travel (by telemetry) before the first estimate
  bool telemetry_in_bundle_adjustment = false;  // metric maps: displacements from telemetry in local BA (experimental)
  bool operator==(const SlamSettings&) const = default;
};

struct Settings {
  LogSettings log;
  CameraSettings camera;
  VideoSettings video;
  DetectorSettings detector;
  LinkSettings link;
  TelloSettings tello;
  SimSettings sim;
  SlamSettings slam;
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
