// The SLAM map: keyframes, map points, their observations and the covisibility graph. One
// mutex guards it all; tracking holds it while it reads a frame's worth of the map, the local
// mapper while it writes.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "core/umeyama.h"
#include "slam/orb_extractor.h"

namespace amaius::slam {

struct KeyFrame;

// Orders keyframes and map points by id: what iterates over a set or map of them then does so
// in the same order in every run (the order of pointers differs between runs).
struct ById {
  template <typename T>
  bool operator()(const T* a, const T* b) const {
    return a->id < b->id;
  }
};

struct MapPoint {
  uint64_t id = 0;
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  std::array<uint8_t, 32> descriptor{};               // the most central of its observations
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // mean viewing direction (unit)
  double min_distance_m = 0, max_distance_m = 0;      // where the ORB scale can see it
  std::map<KeyFrame*, int, ById> observations;        // keyframe → keypoint index
  KeyFrame* reference = nullptr;                      // the keyframe that made it
  uint64_t first_keyframe_id = 0;
  int visible = 1;  // frames whose frustum held it
  int found = 1;    // frames that matched it
  bool bad = false;
  MapPoint* replaced_by = nullptr;
  // A keyframe holds it at two keypoints (two matched in the frame it was made of); only the
  // later one is among the observations, so it is never freed.
  bool held_twice = false;
  uint64_t local_search = 0;  // the tracker's: the last local-map search that listed it

  double FoundRatio() const { return static_cast<double>(found) / visible; }
  // The pyramid level at which a camera at distance_m would see it.
  int PredictLevel(double distance_m, const OrbExtractor& orb) const;
};

struct KeyFrame {
  uint64_t id = 0;
  int64_t frame_index = 0;
  double t_s = 0;
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  Features features;
  std::vector<MapPoint*> points;                // per keypoint; nullptr where none
  std::map<KeyFrame*, int, ById> covisibility;  // shared points, edges of weight >= 15
  std::vector<KeyFrame*> covisible_by_weight;   // the same, strongest first
  KeyFrame* parent = nullptr;                   // the keyframe before it (for culled ones' poses)
  bool bad = false;
  Eigen::Isometry3d cam_from_parent = Eigen::Isometry3d::Identity();  // set when culled
  // The scale the map around it was corrected by since it was made (the scale graph's); the
  // frames placed from it scale their offsets with it.
  double scale_correction = 1;
  // The tracker's: the last local-map search that counted its points shared with the frame.
  uint64_t local_search = 0;
  int shared_with_frame = 0;

  Eigen::Vector3d CentreWorld() const { return cam_from_world.inverse().translation(); }
  // The pose, through the parent chain once this keyframe is culled.
  Eigen::Isometry3d CamFromWorld() const;
  std::vector<KeyFrame*> BestCovisible(size_t n) const;
  int TrackedPoints(int min_observations) const;
  double MedianDepth() const;
};

struct MapCounters {
  size_t keyframes = 0, points = 0;
};

class Map {
 public:
  // Point ids count from first_point_id, so that the maps of one flight share none.
  explicit Map(uint64_t first_point_id = 0) : next_point_id_(first_point_id) {}
  mutable std::mutex mutex;  // guards everything below and every KeyFrame and MapPoint in it

  KeyFrame* AddKeyFrame(std::unique_ptr<KeyFrame> keyframe);
  MapPoint* AddPoint(const Eigen::Vector3d& position_world, KeyFrame* reference);
  void AddObservation(MapPoint* point, KeyFrame* keyframe, int keypoint);
  void EraseObservation(MapPoint* point, KeyFrame* keyframe);
  void ErasePoint(MapPoint* point);
  // Replaces `old_point` by `new_point` in every keyframe that saw it.
  void Replace(MapPoint* old_point, MapPoint* new_point);
  void EraseKeyFrame(KeyFrame* keyframe);
  // Recomputes a keyframe's covisibility edges and those of its neighbours.
  void UpdateConnections(KeyFrame* keyframe);
  // Descriptor (median of the observations), normal and distance range of a point.
  void UpdatePointAppearance(MapPoint* point, const OrbExtractor& orb);

  // A point that goes bad is freed once nothing can hold it: keyframes let go of it at once
  // (but see held_twice), the tracker's last frame as the next frame begins (the tracker calls
  // BeginTrackedFrame then), the local mapper once it is done with a keyframe.
  void BeginTrackedFrame() { ++tracked_frames_; }
  // Frees the points that went bad two or more tracked frames ago; for the local mapper,
  // between keyframes. Returns how many.
  size_t FreeRetiredPoints();

  // Takes every keyframe and point of `later`, a map of the same flight begun after this one
  // and placed in the same world frame; its keyframes keep their order after this map's, the
  // first with this map's newest as its parent. `later` is left empty.
  void Absorb(Map& later);

  // Moves the map by world_new_from_old (points, keyframe poses); bumps the generation.
  void Transform(const Similarity3& world_new_from_old);
  uint64_t generation() const { return generation_; }
  const std::vector<Similarity3>& transforms() const { return transforms_; }

  std::vector<KeyFrame*> KeyFrames() const;  // good ones, by id: in time order
  void ForEachCulledKeyFrame(const std::function<void(KeyFrame&)>& visit);
  std::vector<MapPoint*> Points() const;     // good ones, by id
  MapCounters Counters() const;
  uint64_t next_point_id() const { return next_point_id_; }
  KeyFrame* keyframe_origin() const { return origin_; }
  // Set once the telemetry made the map metric and gravity-aligned (frame T of the
  // telemetry, shared by every metric map of a flight).
  bool metric = false;
  // Left because the telemetry contradicted its scale: its scale had been going wrong for a
  // while before the contradiction was plain, so its end is not to be built on.
  bool scale_contradicted = false;

 private:
  std::unordered_map<uint64_t, std::unique_ptr<KeyFrame>> keyframes_;
  std::unordered_map<uint64_t, std::unique_ptr<MapPoint>> points_;
  struct Retired {
    uint64_t tracked_frame = 0;  // tracked_frames_ when it went bad
    uint64_t point_id = 0;
  };
  void Retire(const MapPoint& point) { retired_.push_back({tracked_frames_, point.id}); }
  std::deque<Retired> retired_;  // oldest first
  uint64_t tracked_frames_ = 0;
  uint64_t next_keyframe_id_ = 0, next_point_id_;
  KeyFrame* origin_ = nullptr;
  KeyFrame* newest_ = nullptr;
  uint64_t generation_ = 0;
  std::vector<Similarity3> transforms_;
};

// The good points the keyframes see, each once, in keyframe then keypoint order.
std::vector<MapPoint*> PointsSeenBy(const std::vector<KeyFrame*>& keyframes);

// Applies a similarity to a camera pose: the same camera seen from the new world frame.
Eigen::Isometry3d TransformCamFromWorld(const Eigen::Isometry3d& cam_from_world_old,
                                        const Similarity3& world_new_from_old);

}  // namespace amaius::slam
