// The SLAM as the rest of amaius sees it: Track(frame) → TrackResult, AddTelemetry(sample),
// map snapshots and trajectories. It owns the local mapping thread; metric scale and gravity
// come from the telemetry (settings.scale: a sliding window of keyframes by default, or once
// at initialisation as the paper did).
#pragma once

#include <Eigen/Geometry>
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include "core/camera_profile.h"
#include "core/frame.h"
#include "core/observed_point.h"
#include "core/settings.h"
#include "core/stamped_pose.h"
#include "core/telemetry.h"
#include "slam/local_mapper.h"
#include "slam/telemetry_alignment.h"
#include "slam/tracker.h"

namespace amaius::slam {

using VisiblePoint = ObservedPoint;

struct TrackResult {
  int64_t frame_index = 0;
  double t_s = 0;
  TrackingState state = TrackingState::kNotInitialised;
  bool has_pose = false;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  std::vector<VisiblePoint> points;  // the map points matched in this frame
  bool keyframe = false, relocalised = false, initialised = false, new_map = false;
  bool scale_contradicted = false;  // the new map follows one whose path the telemetry refuted
  bool map_discarded = false;       // the young map before was misshapen: tracking begins again
  bool metric = false;  // the map has a metric, gravity-aligned frame
  int map_index = 0;
  double tracking_ms = 0;
  // At initialisation: the frames before this one from its first view on, tracked only now
  // (oldest first). They are in the trajectory as any tracked frame.
  std::vector<TrackResult> earlier;
};

struct ScaleRecord {
  double t_s = 0;
  double scale = 1;        // metres per map unit at initialisation (all corrections so far)
  double scale_sigma = 0;  // of the latest estimate, relative to its scale
  double rotation_spread_deg = 0;
  int keyframes = 0;
  bool applied = false;
};

struct MapSnapshot {
  int map_index = 0;
  bool metric = false;
  Trajectory keyframes;  // world_from_cam
  struct Point {
    uint64_t id;
    Eigen::Vector3d position_world;
    int observations;
  };
  std::vector<Point> points;
};

struct SlamSummary {
  int64_t frames = 0, tracked = 0, lost = 0, before_initialisation = 0, relocalisations = 0;
  int maps = 1;
  int relocalisations_refused = 0;    // fits that disagreed with the attitude
  int scale_corrections_refused = 0;  // window estimates too far from the metric map
  int scale_contradictions = 0;       // maps left because the telemetry contradicted their scale
  int young_maps_discarded = 0;  // maps not yet metric whose path the telemetry's could not fit
  int maps_joined = 0;  // maps joined to the one before across a short loss (at Finish)
  int loops_closed = 0;               // keyframe pairs tied by loop closure (at Finish)
  int loop_points_fused = 0;
  double finish_ms = 0;  // loop closure and the final adjustment, all maps
  double video_delay_s = 0;  // behind the telemetry, as last estimated

  int64_t initialised_frame = -1;
  double initialised_t_s = 0;
  size_t keyframes = 0, points = 0;  // of the exported maps
  std::vector<ScaleRecord> scale;
  std::vector<double> tracking_ms;
  LocalMappingStats mapping;
};

class Slam {
 public:
  Slam(const SlamSettings& settings, const CameraProfile& camera);
  ~Slam();
  Slam(const Slam&) = delete;
  Slam& operator=(const Slam&) = delete;

  // frame.gray must be set.
  TrackResult Track(const Frame& frame);
  void AddTelemetry(const TelemetrySample& sample);
  // Waits until local mapping has processed every keyframe, joins each metric map to the one
  // before it where tracking was lost between them only briefly, then closes the maps' loops
  // (settings.loop_closure) or, where none closed, adjusts each metric map as a whole with
  // the telemetry (settings.final_adjustment_iterations).
  void Finish();

  // The exported maps' keyframes and points (see ExportedMaps).
  MapSnapshot map_snapshot() const;
  Trajectory KeyFrameTrajectory() const;
  Trajectory FrameTrajectory() const;  // every tracked frame of the exported maps
  SlamSummary Summary() const;
  // Why the last initialisation attempt failed (for logs).
  std::string last_init_failure() const { return tracker_.last_init_failure(); }

 private:
  void AlignWithTelemetry(Map& map);  // on the mapping thread
  // The latest metric map with keyframes before maps_[index].
  std::optional<size_t> LatestMetricMapBefore(size_t index) const;
  // The last keyframe of the latest metric map before `map`, unless the scale watch ended it.
  std::optional<AlignmentAnchor> AnchorBefore(const Map& map) const;
  TelemetryTerms Telemetry() const;  // what the telemetry adds to bundle adjustment
  std::optional<MeasuredDisplacement> MeasuredDisplacementBetween(double from_t_s,
                                                                  double to_t_s) const;
  std::optional<MeasuredHeight> MeasuredHeightAt(double t_s) const;
  std::optional<MeasuredHeading> MeasuredHeadingAt(double t_s) const;
  // A tracked frame's pose and points into `result`, and its trajectory entry, which follows
  // `reference`; under map.mutex.
  void Record(const Map& map, TrackingFrame& tracking, KeyFrame* reference, TrackResult& result);
  void StartNewMap();
  void EmptyCurrentMap();    // a fresh map in its place (the mapper idle)
  void DiscardCurrentMap();  // its frames and keyframes, and tracking starts over in its place
  void JoinMapsAcrossShortLosses();  // at Finish, with the mapper idle
  uint64_t NextPointId() const;  // the first id of the next map's points

  SlamSettings settings_;
  CameraProfile camera_profile_;
  OrbExtractor orb_;
  Pinhole camera_;
  std::vector<std::unique_ptr<Map>> maps_;  // the last one is current
  LocalMapper mapper_;
  Tracker tracker_;
  std::thread mapping_thread_;

  mutable std::mutex telemetry_mutex_;
  TelemetryTrack telemetry_;
  // Set by the mapping thread: the current map is misshapen, to be discarded by the next Track.
  std::atomic<bool> current_map_misshapen_{false};
  // The alignment's latest estimate of the velocity bias, in the heading frame.
  Eigen::Vector2d velocity_bias_m_s_ = Eigen::Vector2d::Zero();

  struct FrameRecord {
    int64_t index;
    double t_s;
    size_t map;
    KeyFrame* reference;
    Eigen::Isometry3d cam_from_reference;
    uint64_t map_generation;  // later map transforms scale cam_from_reference's translation
    double reference_scale;   // and so does the reference's scale_correction, from this
  };
  // The maps whose poses the exports hold: the metric ones (they share the telemetry's
  // frame), or the current one while none is metric.
  std::vector<size_t> ExportedMaps() const;

  std::vector<FrameRecord> frames_;
  mutable std::mutex summary_mutex_;
  SlamSummary summary_;
  // The frames not counted as tracked that the tracker may still place (it holds the last few
  // seconds'), by index: the count each is in.
  std::unordered_map<int64_t, int64_t SlamSummary::*> counted_in_;
  // A frame that no map holds, counted in `count`; counted again as tracked once it is placed.
  void CountUnplaced(int64_t frame_index, int64_t SlamSummary::*count);
  // Takes a map's frames since a time out of the trajectory (counted lost until placed again).
  size_t DropFrames(size_t map_index, double since_t_s);
  std::atomic<double> scale_total_{1};  // written by the mapping thread
};

}  // namespace amaius::slam
