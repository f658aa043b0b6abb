// amaius's refinement: objects built incrementally as volumes arrive. A spatial grid finds the
// objects near a new volume; it merges into the best one when their boxes overlap (3D IoU) or
// share map points, and the volume's class holds a quarter of the object's votes or the overlap
// is strong (a chair beside a table once taken for a chair stays a chair). An object keeps class
// votes (detector confidence summed per class), its observations, and a box that most of them
// agree on, not the biggest: the footprint from the floor cells most views cover, the heights
// from the views' median underside and top. A side of a view cut by the image border does not
// bound it (an underside no view bounds is taken to be the floor, z = 0). Frames in which an object
// should be visible and is not detected are checked against the map points: points seen clearly
// behind where the object would be (through it) contradict it; contradicted objects are dropped,
// and so are objects of a floor-standing class (a chair, a toilet) whose underside floats above the
// floor, and objects outside their class's size limits. At the end a box mostly inside another
// is of it, whatever the classes, and two boxes of a class with a length limit that together
// keep to it are one (a table's two ends, each seen from its own side as a thin box); a merged
// object takes the class the votes of both choose, unless the part was a few confused views of
// it (a quarter of its views or fewer). An object seen with too little confidence
// to be reported may still be such a part of one that is. An object an earlier map reported
// stays reported down to a lower confidence (hysteresis).
#pragma once

#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "mapping/footprint_votes.h"
#include "mapping/object_volume.h"
#include "mapping/observation.h"
#include "mapping/refinement.h"
#include "mapping/spatial_grid.h"

namespace amaius {

// An object as an earlier map reported it. A new map's object is the same one when its class
// agrees and its centre lies within kSameObjectM of this one.
struct ReportedObject {
  std::string class_name;
  Eigen::Vector3d centre_m;
};
inline constexpr double kSameObjectM = 0.5;

// The map the final objects are fitted to: its points (and their positions by id), and the
// turn of its walls when known.
struct MapPoints {
  const std::vector<Eigen::Vector3d>* points_world = nullptr;
  const std::unordered_map<uint64_t, Eigen::Vector3d>* positions = nullptr;
  std::optional<double> room_yaw_rad;
};

class ObjectMap {
 public:
  ObjectMap(const CameraProfile& camera, const MappingSettings& settings);

  // The frame's volumes (from VolumeBuilder), then the frame itself for negative evidence.
  void Add(const ObjectVolume& volume);
  void Observe(const MapObservation& observation);

  // The objects worth reporting (enough observations and confidence, not contradicted), after
  // a last merge of duplicates, with the stage counts. Those in `reported` need only
  // keep_confidence. Given the map's points, boxes end at the faces they show the cameras and
  // pieces of wall taken for objects are left out.
  Refinement Objects(const std::vector<ReportedObject>& reported, const MapPoints& map = {}) const;

 private:
  struct Tracked {
    explicit Tracked(const Eigen::Vector2d& first_centre_m);
    ObjectVolume estimate;
    FootprintVotes footprint;  // of the views not cut at the left or right
    std::map<std::string, double> class_votes;
    std::vector<OrientedBox> observations;
    std::vector<uint8_t> cut_sides;  // of each observation
    std::unordered_map<uint64_t, int> point_counts;
    // Its views' unit vectors from it toward their cameras, summed.
    Eigen::Vector2d toward_cameras = Eigen::Vector2d::Zero();
    Eigen::Vector2d MeanTowardCameras() const {
      return toward_cameras / static_cast<double>(observations.size());
    }
    double confidence_sum = 0;
    int contradictions = 0;
    int64_t last_frame = -1;
    int stale = 0;                  // observations added since the estimate was last recomputed
    Eigen::Vector2d low_m, high_m;  // as filed in the grid
    bool confident = true;          // enough to be reported; else at most part of another
    double min_confidence = 0;      // to be reported
  };
  void Absorb(Tracked& object, const ObjectVolume& volume);
  void Recompute(Tracked& object, std::optional<double> room_yaw_rad = std::nullopt) const;
  // The most voted class whose size limits the box keeps to (the most voted if none).
  std::string VotedClass(const std::map<std::string, double>& votes, const OrientedBox& box) const;
  void File(int index);
  double Confidence(const Tracked& object) const;
  // The views' hull reaches out past an object's faces toward the cameras (two views at an
  // angle meet in front of its face): each side that many views saw ends where the object's
  // points do.
  void TrimToFaces(Tracked& object,
                   const std::unordered_map<uint64_t, Eigen::Vector3d>& positions) const;
  // A box seen from one side only is as deep as the views show its front. It is deepened away
  // from the views to its most voted class's depth_m (a couch seen only from the room), and when
  // that class is one its depth alone keeps it from, to at least the class's min_width_m, taking
  // that class (a table seen end-on across a room, only its end face in the map); unless the map
  // has points in the added depth that its front hides (the wall it stands against).
  void DeepenOneSided(Tracked& object,
                      const std::unordered_map<uint64_t, Eigen::Vector3d>& positions) const;
  // Seen from one side only and no deeper than a face, or than a share of the box around it
  // along the views: its depth unseen.
  static bool FaceSeenFromOneSide(const Tracked& object, const OrientedBox& around);
  // Two boxes of other classes in line, their tops level, that together are an object of a long
  // class their views voted for and too long for at least one's class: that class and the box
  // around both (a bench's end seen end-on and taken for a chair; a table's two ends, one taken
  // for a chair, one for a suitcase). Each end is at most half the whole, or, where each was seen
  // only from beyond it, the shorter a third.
  struct Parts {
    std::string class_name;
    OrientedBox box;
  };
  std::optional<Parts> PartsOfOne(const Tracked& a, const Tracked& b) const;
  // A class whose things may be longer than the gap between two ends (max_length_m).
  bool LongClass(const std::string& class_name) const;
  // At the final merge: whether the better-seen whole takes in part (a duplicate, a confused
  // detection of it, its other end), growing or renaming it to do so.
  bool Absorbs(Tracked& whole, const Tracked& part) const;
  bool FloatsAboveTheFloor(const ObjectVolume& object) const;  // of a floor-standing class

  CameraProfile camera_;
  MappingSettings settings_;
  std::vector<Tracked> objects_;
  SpatialGrid grid_;
  int64_t raw_ = 0, valid_ = 0;
  std::vector<int> candidates_;
  std::vector<char> seen_;
};

}  // namespace amaius
