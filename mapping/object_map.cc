#include "mapping/object_map.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "mapping/floor_under.h"
#include "mapping/wall_pieces.h"

namespace amaius {
namespace {

constexpr double kGridCellM = 0.5;
constexpr double kSearchMarginM = 0.3;
constexpr double kStrongIoU = 0.5;      // merges across classes
constexpr double kClassShareMin = 0.25;  // of an object's votes, for its class to be one of its own
constexpr double kPartsShareMin = 1.0 / 3;  // of two parts' votes, for the class of their whole
constexpr double kDepthMarginM = 0.25;  // a point this far behind the far side is seen through
constexpr int kSeenThroughMin = 8;
constexpr double kGoodViewMaxM = 5.0;
constexpr int kRecomputeEvery = 16;
constexpr double kInsideShare = 0.5;    // of the smaller box, for two boxes to be one object
constexpr size_t kOutvoted = 4;         // observations of an object that absorbs another class's
constexpr double kCarveQuantile = 0.5;     // share of the views that agree on an extent
constexpr double kFootprintReachM = 2.0;  // from an object's first view: room for a bed
constexpr double kFootprintCellM = 0.05;
constexpr double kEndsGapM = 1.0;  // between two boxes that may be one object's ends
constexpr double kTouchingGapM = 0.2;  // between two that touch, given the views' spread
constexpr double kShortEndShare = 1.0 / 3;  // of a whole's length, for one of its ends
constexpr double kSameTopM = 0.08;  // the tops of two boxes that may be one object's parts
constexpr double kEndsTopM = 0.15;  // those of two of its class that may be its ends
constexpr double kThinFaceM = 0.15;  // a box no deeper is a face of a thing
constexpr double kFaceShare = 0.4;   // nor one no deeper than this share of a box around it
constexpr double kEndOnTopM = 0.1;   // the tops of two boxes where one is a thin face in line
// Two boxes are the ends of one object, each seen from its own side, when their views' mean
// direction toward the cameras points this far out along the line from the other box.
constexpr double kOwnSideMin = 0.5;
// A view's class counts in full up to this range, then as the inverse square of the range: the
// detector names a far, small thing less surely (a table 5 m off, seen end-on, a chair).
constexpr double kSureClassRangeM = 3.0;
// An object's side faces the cameras when this share of its views came from in front of it; its
// face is then at this quantile of its points along its normal, plus the margin.
constexpr double kFacingShare = 0.2;
constexpr double kFaceQuantile = 0.95, kFaceMarginM = 0.03;
constexpr size_t kMinFacePoints = 10;
constexpr double kMinSideM = 0.1;  // a side trimmed shorter is left as the views have it
// A face is seen from one side when its views' mean unit vector toward the cameras is this long.
constexpr double kOneSidedMin = 0.9;
// A box is seen from one side of an axis when no more than this share of its views are beyond
// the other (to be deepened away from them).
constexpr double kBehindViewsMax = 0.05;
constexpr double kOverTheTopM = 0.15;     // behind a face and this near its top: seen over it

double Quantile(std::vector<double>& values, double q) {
  const auto k = static_cast<size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

double Median(std::vector<double>& values) { return Quantile(values, 0.5); }

// A box's footprint axes: its x and y turned by its yaw.
std::array<Eigen::Vector2d, 2> FootprintAxes(const OrientedBox& box) {
  return {Eigen::Vector2d(std::cos(box.yaw_rad), std::sin(box.yaw_rad)),
          Eigen::Vector2d(-std::sin(box.yaw_rad), std::cos(box.yaw_rad))};
}

// Which of a box's footprint axes lies more along a direction.
int AxisAlong(const std::array<Eigen::Vector2d, 2>& axes, const Eigen::Vector2d& direction) {
  return std::abs(axes[0].dot(direction)) >= std::abs(axes[1].dot(direction)) ? 0 : 1;
}

const std::string& MostVoted(const std::map<std::string, double>& votes) {
  return std::max_element(votes.begin(), votes.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

// The unit vector from a raw volume toward its camera (its yaw is the camera's heading less
// 90 deg).
Eigen::Vector2d TowardCamera(const OrientedBox& view) {
  return {std::sin(view.yaw_rad), -std::cos(view.yaw_rad)};
}

double ClassVote(const ObjectVolume& volume) {
  const double beyond = volume.range_m / kSureClassRangeM;
  return volume.confidence / std::max(1.0, beyond * beyond);
}

double VoteFor(const std::map<std::string, double>& votes, const std::string& class_name) {
  const auto found = votes.find(class_name);
  return found == votes.end() ? 0.0 : found->second;
}

double VoteShare(const std::map<std::string, double>& votes, const std::string& class_name) {
  double total = 0;
  for (const auto& vote : votes) total += vote.second;
  return total <= 0 ? 0.0 : VoteFor(votes, class_name) / total;
}

// The angle of b relative to a, folded into [-45, 45) deg: boxes look the same turned by 90 deg.
double FoldedYaw(double a_rad, double b_rad) {
  double d = std::remainder(b_rad - a_rad, M_PI);  // [-90, 90]
  if (std::abs(d) > M_PI / 4) d -= std::copysign(M_PI / 2, d);
  return d;
}

// The share of the volume's points the object has held more than once (strays do not count).
double SharedPoints(const ObjectVolume& volume, const std::unordered_map<uint64_t, int>& counts) {
  if (volume.point_ids.empty()) return 0;
  int shared = 0;
  for (uint64_t id : volume.point_ids) {
    const auto found = counts.find(id);
    shared += found != counts.end() && found->second >= 2 ? 1 : 0;
  }
  return static_cast<double>(shared) / static_cast<double>(volume.point_ids.size());
}

void Bounds(const OrientedBox& box, Eigen::Vector2d& low, Eigen::Vector2d& high) {
  low = Eigen::Vector2d::Constant(1e300);
  high = -low;
  for (const Eigen::Vector2d& c : box.FootprintCorners()) {
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
}

bool WasReported(const ObjectVolume& object, const std::vector<ReportedObject>& reported) {
  return std::any_of(reported.begin(), reported.end(), [&](const ReportedObject& r) {
    return r.class_name == object.class_name &&
           (r.centre_m - object.box.centre_m).norm() < kSameObjectM;
  });
}

// Two boxes as the two ends of one object: the box around both, turned as the first, when they
// lie within max_gap_m of each other and each spans at most max_share of it along its length.
std::optional<OrientedBox> EndsOfOne(const OrientedBox& a, const OrientedBox& b,
                                     double max_share = 0.5, double max_gap_m = kEndsGapM) {
  std::array<Eigen::Vector3d, 16> corners;
  const auto a_corners = a.Corners(), b_corners = b.Corners();
  std::copy(a_corners.begin(), a_corners.end(), corners.begin());
  std::copy(b_corners.begin(), b_corners.end(), corners.begin() + 8);
  const OrientedBox both = BoundingBox(corners.data(), corners.size(), a.yaw_rad);
  const Eigen::Vector3d b_size_m =
      BoundingBox(b_corners.data(), b_corners.size(), a.yaw_rad).size_m;
  const Eigen::Vector2d gap_m = both.size_m.head<2>() - a.size_m.head<2>() - b_size_m.head<2>();
  const int along = both.size_m.x() >= both.size_m.y() ? 0 : 1;
  if (gap_m.maxCoeff() > max_gap_m || a.size_m(along) > max_share * both.size_m(along) ||
      b_size_m(along) > max_share * both.size_m(along))
    return std::nullopt;
  return both;
}

// How far a box reaches along axis k (0 or 1) of a footprint turned by yaw_rad.
double ExtentAlong(const OrientedBox& box, double yaw_rad, int k) {
  const auto corners = box.Corners();
  return BoundingBox(corners.data(), corners.size(), yaw_rad).size_m(k);
}

// How deep a box is along the length of the box around it and another.
double DepthAlong(const OrientedBox& box, const OrientedBox& both) {
  return ExtentAlong(box, both.yaw_rad, both.size_m.x() >= both.size_m.y() ? 0 : 1);
}

// How many of an object's views were from beyond its side along the axis.
int ViewsFrom(const std::vector<OrientedBox>& views, const Eigen::Vector2d& axis) {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [&](const OrientedBox& view) {
    return TowardCamera(view).dot(axis) > 0;
  }));
}

// Whether each of two boxes was seen from beyond its end away from the other: the mean of its
// views' directions toward their cameras points out along the line between them.
bool SeenFromTheirOwnEnds(const ObjectVolume& a, const Eigen::Vector2d& a_toward_cameras,
                          const ObjectVolume& b, const Eigen::Vector2d& b_toward_cameras) {
  const Eigen::Vector2d a_to_b = (b.box.centre_m - a.box.centre_m).head<2>();
  if (a_to_b.norm() < 1e-6) return false;
  const Eigen::Vector2d out = a_to_b.normalized();
  return a_toward_cameras.dot(-out) > kOwnSideMin * a.appearances &&
         b_toward_cameras.dot(out) > kOwnSideMin * b.appearances;
}

}  // namespace

ObjectMap::Tracked::Tracked(const Eigen::Vector2d& first_centre_m)
    : footprint(first_centre_m, kFootprintReachM, kFootprintCellM) {}

ObjectMap::ObjectMap(const CameraProfile& camera, const MappingSettings& settings)
    : camera_(camera), settings_(settings), grid_(kGridCellM) {}

void ObjectMap::File(int index) {
  Tracked& object = objects_[static_cast<size_t>(index)];
  if (object.observations.size() > 1) grid_.Remove(index, object.low_m, object.high_m);
  Bounds(object.estimate.box, object.low_m, object.high_m);
  grid_.Insert(index, object.low_m, object.high_m);
}

void ObjectMap::Add(const ObjectVolume& volume) {
  ++raw_;
  if (!ValidObject(volume, settings_)) return;
  ++valid_;
  Eigen::Vector2d low, high;
  Bounds(volume.box, low, high);
  grid_.Query(low.array() - kSearchMarginM, high.array() + kSearchMarginM, candidates_, seen_);
  int best = -1;
  double best_score = 0;
  for (int index : candidates_) {
    const Tracked& object = objects_[static_cast<size_t>(index)];
    const double iou = BoxIoU3d(object.estimate.box, volume.box);
    const double shared = SharedPoints(volume, object.point_counts);
    const bool same_class = VoteShare(object.class_votes, volume.class_name) >= kClassShareMin;
    if (!same_class && iou < kStrongIoU) continue;
    if (iou < settings_.merge_min_iou && shared < settings_.merge_min_shared_points) continue;
    const double score = iou + shared;
    if (score > best_score) {
      best_score = score;
      best = index;
    }
  }
  if (best < 0) {
    Tracked object(volume.box.centre_m.head<2>());
    object.estimate = volume;
    object.estimate.id = static_cast<int>(objects_.size());
    objects_.push_back(std::move(object));
    best = static_cast<int>(objects_.size()) - 1;
  }
  Absorb(objects_[static_cast<size_t>(best)], volume);
  File(best);
}

void ObjectMap::Absorb(Tracked& object, const ObjectVolume& volume) {
  object.class_votes[volume.class_name] += ClassVote(volume);
  object.confidence_sum += volume.confidence;
  object.observations.push_back(volume.box);
  object.cut_sides.push_back(volume.cut_sides);
  if (!(volume.cut_sides & (ObjectVolume::kLeft | ObjectVolume::kRight)))
    object.footprint.Add(volume.box);
  for (uint64_t id : volume.point_ids) ++object.point_counts[id];
  object.toward_cameras += TowardCamera(volume.box);
  object.last_frame = volume.frame_index;
  object.estimate.appearances = static_cast<int>(object.observations.size());
  object.estimate.first_seen_s = std::min(object.estimate.first_seen_s, volume.first_seen_s);
  object.estimate.last_seen_s = std::max(object.estimate.last_seen_s, volume.last_seen_s);
  if (object.observations.size() <= kRecomputeEvery || ++object.stale >= kRecomputeEvery)
    Recompute(object);
}

void ObjectMap::Recompute(Tracked& object, std::optional<double> room_yaw_rad) const {
  object.stale = 0;
  const auto& boxes = object.observations;
  OrientedBox& estimate = object.estimate.box;
  // The footprint from the views that saw the object's left and right ends; without any, the
  // views' median centre and heading, and the size kept.
  if (const auto footprint = object.footprint.Estimate(kCarveQuantile, room_yaw_rad)) {
    estimate.centre_m.head<2>() = footprint->centre_m;
    estimate.size_m.head<2>() = footprint->size_m;
    estimate.yaw_rad = footprint->yaw_rad;
  } else {
    const double reference_yaw = boxes.front().yaw_rad;
    std::vector<double> x, y, yaw;
    for (const OrientedBox& box : boxes) {
      yaw.push_back(FoldedYaw(reference_yaw, box.yaw_rad));
      x.push_back(box.centre_m.x());
      y.push_back(box.centre_m.y());
    }
    estimate.centre_m.head<2>() = Eigen::Vector2d(Median(x), Median(y));
    estimate.yaw_rad = std::remainder(reference_yaw + Median(yaw), M_PI);
  }
  // Heights: most views' undersides below it, most tops above it. An underside most views do
  // not see (cut by the image's bottom edge) is the floor.
  std::vector<double> bottoms, tops;
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (!(object.cut_sides[i] & ObjectVolume::kBottom)) bottoms.push_back(boxes[i].Bottom());
    if (!(object.cut_sides[i] & ObjectVolume::kTop)) tops.push_back(boxes[i].Top());
  }
  double bottom = 2 * bottoms.size() < boxes.size() ? 0.0 : Quantile(bottoms, 1 - kCarveQuantile);
  double top = !tops.empty() ? Quantile(tops, kCarveQuantile) : estimate.Top();
  if (bottom >= top) {  // views that disagree: keep the previous heights
    bottom = estimate.Bottom();
    top = estimate.Top();
  }
  estimate.centre_m.z() = (bottom + top) / 2;
  estimate.size_m.z() = top - bottom;
  object.estimate.class_name = VotedClass(object.class_votes, estimate);
}

std::string ObjectMap::VotedClass(const std::map<std::string, double>& votes,
                                  const OrientedBox& box) const {
  // The most voted class the object's size allows; the most voted when none does.
  const std::pair<const std::string, double>* best = nullptr;
  for (const auto& vote : votes) {
    if (FitsClassFootprint(box, vote.first, settings_) && (!best || vote.second > best->second))
      best = &vote;
  }
  return best ? best->first : MostVoted(votes);
}

void ObjectMap::Observe(const MapObservation& observation) {
  const Eigen::Isometry3d cam_from_world = observation.world_from_cam.inverse();
  const Eigen::Vector3d centre = observation.world_from_cam.translation();
  std::vector<cv::Point3f> corners_cam(8);
  std::vector<cv::Point2f> corners_px;
  for (Tracked& object : objects_) {
    if (object.last_frame == observation.frame_index || object.observations.empty()) continue;
    const OrientedBox& box = object.estimate.box;
    if ((box.centre_m - centre).norm() > kGoodViewMaxM) continue;
    // A good view: the whole box in front of the camera and inside the image.
    double near = 1e300, far = 0;
    bool in_front = true;
    const auto corners = box.Corners();
    for (size_t i = 0; i < 8; ++i) {
      const Eigen::Vector3d c = cam_from_world * corners[i];
      in_front = in_front && c.z() > 0.3;
      near = std::min(near, c.z());
      far = std::max(far, c.z());
      corners_cam[i] = cv::Point3f(static_cast<float>(c.x()), static_cast<float>(c.y()),
                                   static_cast<float>(c.z()));
    }
    if (!in_front) continue;
    cv::projectPoints(corners_cam, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_.K(),
                      camera_.DistortionCoefficients(), corners_px);
    const cv::Rect2f area = cv::boundingRect(corners_px);
    if (area.x < 0 || area.y < 0 || area.br().x > static_cast<float>(camera_.width_px) ||
        area.br().y > static_cast<float>(camera_.height_px)) {
      continue;
    }
    int behind = 0, other = 0;
    for (const ObservedPoint& p : observation.points) {
      if (!area.contains(
              cv::Point2f(static_cast<float>(p.pixel.x()), static_cast<float>(p.pixel.y()))))
        continue;
      const double depth = (cam_from_world * p.position_world).z();
      (depth > far + kDepthMarginM ? behind : other)++;
    }
    if (behind >= kSeenThroughMin && behind > 2 * other) ++object.contradictions;
  }
}

std::optional<ObjectMap::Parts> ObjectMap::PartsOfOne(const Tracked& a, const Tracked& b) const {
  const ObjectVolume& a_object = a.estimate;
  const ObjectVolume& b_object = b.estimate;
  if (a_object.class_name == b_object.class_name) return std::nullopt;
  std::optional<OrientedBox> both = EndsOfOne(a_object.box, b_object.box);
  // Or a short end (a third of the whole at most) and the rest, touching, each seen only from
  // beyond it (flying toward the object and back: a bench's end ahead taken for a chair, the
  // rest named a bench on the way back; not two chairs side by side, one taken for a table).
  const bool own_ends =
      !both && SeenFromTheirOwnEnds(a_object, a.toward_cameras, b_object, b.toward_cameras);
  if (own_ends) both = EndsOfOne(a_object.box, b_object.box, 1.0, kTouchingGapM);
  if (!both) return std::nullopt;
  const double shorter_m =
      std::min(DepthAlong(a_object.box, *both), DepthAlong(b_object.box, *both));
  if (own_ends && shorter_m > kShortEndShare * both->size_m.head<2>().maxCoeff())
    return std::nullopt;
  // Two things each of its own class side by side, not one.
  const bool a_fits = FitsClassFootprint(*both, a_object.class_name, settings_);
  const bool b_fits = FitsClassFootprint(*both, b_object.class_name, settings_);
  if (a_fits && b_fits) return std::nullopt;
  std::string class_name;
  if (own_ends && a_fits != b_fits) {
    class_name = a_fits ? a_object.class_name : b_object.class_name;  // each end well seen
  } else {
    // The class their views voted for most that the whole keeps to, if it holds a third of
    // their votes (not the class of a few confused views beside a well-seen object: two chairs'
    // views that named both together a table).
    std::map<std::string, double> votes = a.class_votes;
    for (const auto& [name, vote] : b.class_votes) votes[name] += vote;
    class_name = VotedClass(votes, *both);
    if (!FitsClassFootprint(*both, class_name, settings_) ||
        VoteShare(votes, class_name) < kPartsShareMin)
      return std::nullopt;
  }
  // Only a long thing is seen in parts (not a plant and the chair beside it).
  if (!LongClass(class_name)) return std::nullopt;
  // Their tops level; less so where one is a thin face in line (an end seen end-on from afar).
  const bool end_on = shorter_m <= kThinFaceM;
  if (std::abs(a_object.box.Top() - b_object.box.Top()) > (end_on ? kEndOnTopM : kSameTopM))
    return std::nullopt;
  return Parts{class_name, *both};
}

void ObjectMap::TrimToFaces(Tracked& object,
                            const std::unordered_map<uint64_t, Eigen::Vector3d>& positions) const {
  OrientedBox& box = object.estimate.box;
  const Eigen::Vector2d centre = box.centre_m.head<2>();
  const std::array<Eigen::Vector2d, 2> axes = FootprintAxes(box);
  // Its points off the floor (strays aside), along each of the box's axes.
  std::array<std::vector<double>, 2> along;
  const int min_count = std::max(2, static_cast<int>(object.observations.size()) / 20);
  for (const auto& [id, count] : object.point_counts) {
    const auto p = positions.find(id);
    if (count < min_count || p == positions.end() || p->second.z() < settings_.floor_clearance_m)
      continue;
    for (size_t k = 0; k < 2; ++k) along[k].push_back((p->second.head<2>() - centre).dot(axes[k]));
  }
  if (along[0].size() < kMinFacePoints) return;
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < 2; ++k) {
    // The views from beyond each side.
    const int beyond_high = ViewsFrom(object.observations, axes[k]);
    const int beyond_low = ViewsFrom(object.observations, -axes[k]);
    const double needed = kFacingShare * static_cast<double>(object.observations.size());
    double low = -box.size_m(static_cast<int>(k)) / 2, high = -low;
    if (beyond_high >= needed)
      high = std::min(high, Quantile(along[k], kFaceQuantile) + kFaceMarginM);
    if (beyond_low >= needed)
      low = std::max(low, Quantile(along[k], 1 - kFaceQuantile) - kFaceMarginM);
    if (high - low < kMinSideM) continue;
    box.size_m(static_cast<int>(k)) = high - low;
    shift += axes[k] * (low + high) / 2;
  }
  box.centre_m.head<2>() += shift;
}

bool ObjectMap::LongClass(const std::string& class_name) const {
  const ObjectSizeLimit* limit = settings_.SizeLimitOf(class_name);
  return limit && limit->max_length_m > kEndsGapM;
}

bool ObjectMap::FaceSeenFromOneSide(const Tracked& object, const OrientedBox& around) {
  const Eigen::Vector2d toward = object.MeanTowardCameras();
  const OrientedBox& box = object.estimate.box;
  if (toward.norm() < kOneSidedMin) return false;
  const int k = AxisAlong(FootprintAxes(box), toward);
  return box.size_m(k) <= std::max(kThinFaceM, kFaceShare * ExtentAlong(around, box.yaw_rad, k));
}

void ObjectMap::DeepenOneSided(
    Tracked& object, const std::unordered_map<uint64_t, Eigen::Vector3d>& positions) const {
  const std::string& voted = MostVoted(object.class_votes);
  const ObjectSizeLimit* limit = settings_.SizeLimitOf(voted);
  if (!limit) return;
  OrientedBox deepened = object.estimate.box;
  const std::array<Eigen::Vector2d, 2> axes = FootprintAxes(deepened);
  // Its depth: the thinner of the box's axes that the views all (but a few) saw from one side.
  const int views = static_cast<int>(object.observations.size());
  std::optional<int> depth_axis;
  Eigen::Vector2d away = Eigen::Vector2d::Zero();
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d& axis = axes[static_cast<size_t>(k)];
    const int from_high = ViewsFrom(object.observations, axis);
    const int from_low = views - from_high;
    if (std::min(from_high, from_low) > kBehindViewsMax * views) continue;  // seen from both
    if (depth_axis && deepened.size_m(*depth_axis) <= deepened.size_m(k)) continue;
    depth_axis = k;
    away = from_high > from_low ? -axis : axis;
  }
  if (!depth_axis) return;
  const int k = *depth_axis;
  const double depth_m = voted == object.estimate.class_name
                             ? limit->depth_m
                             : std::max(limit->min_width_m, limit->depth_m);
  const double grow_m = depth_m - deepened.size_m(k);
  if (grow_m <= 0) return;
  deepened.size_m(k) += grow_m;
  deepened.centre_m.head<2>() += away * grow_m / 2;
  if (!FitsClassFootprint(deepened, voted, settings_)) return;
  // Where the map has points in the added depth that its face hides from views over its top
  // (the wall it stands against; as many as show a view seeing through an object), the views
  // did show its rear. Those near its top were seen over it: its own top, seen from above.
  OrientedBox added = deepened;
  added.size_m(k) = grow_m;
  added.centre_m.head<2>() += away * (deepened.size_m(k) - grow_m) / 2;
  const double hidden_below_m = deepened.Top() - kOverTheTopM;
  int behind = 0;
  for (const auto& [id, position] : positions) {
    if (position.z() >= settings_.floor_clearance_m && position.z() < hidden_below_m &&
        added.Contains(position) && ++behind >= kSeenThroughMin)
      return;
  }
  object.estimate.box = deepened;
  object.estimate.class_name = voted;
}

double ObjectMap::Confidence(const Tracked& object) const {
  const double n = static_cast<double>(object.observations.size());
  const double detector = object.confidence_sum / n;
  const double support = n / (n + 2.0 * object.contradictions);
  return detector * support * (1 - std::exp(-n / settings_.min_observations));
}

bool ObjectMap::FloatsAboveTheFloor(const ObjectVolume& object) const {
  const auto& standing = settings_.floor_standing_classes;
  if (std::find(standing.begin(), standing.end(), object.class_name) == standing.end())
    return false;
  const double underside_m = object.box.centre_m.z() - object.box.size_m.z() / 2;  // floor: z = 0
  return underside_m > settings_.max_floor_gap_m;
}

bool ObjectMap::Absorbs(Tracked& whole_object, const Tracked& part_object) const {
  ObjectVolume& whole = whole_object.estimate;
  const ObjectVolume& part = part_object.estimate;
  const OrientedBox& a = whole.box;
  const OrientedBox& b = part.box;
  // Another class only when it is a few confused detections of a well-seen object (a quarter of
  // its views or fewer), in it or near and touching it (two chairs and the gap between them
  // named a table); of the same class, a few stray views near it (the match distance) are of it
  // too, and so is a near box that overlaps it however well seen (two things of a class do not
  // interpenetrate).
  const bool outvoted = whole.appearances >= static_cast<int>(kOutvoted) * part.appearances;
  const bool same_class = part.class_name == whole.class_name;
  // Near: within the match distance of its centre, or of its box for another class (a few
  // confused views of a big thing's corner are far from its centre).
  const bool near =
      same_class ? (a.centre_m - b.centre_m).norm() < kSameObjectM
                 : a.Contains(Eigen::Vector3d(b.centre_m.x(), b.centre_m.y(), a.centre_m.z()),
                              kSameObjectM);
  // Whatever the classes, a box mostly inside another is the same thing seen twice.
  const double overlap_m3 = BoxIntersection(a, b);
  const bool inside = overlap_m3 >= kInsideShare * std::min(a.Volume(), b.Volume());
  // Two boxes of a class that are the two ends of one object keeping to its size are that object:
  // a long thing's (a table's, each end a thin box), or any thing's when each end's views came
  // from beyond it (a chair's two sides, flying out and back, each as deep as the views made it;
  // a table's west end and its deeper east side), their tops level; two chairs side by side,
  // seen from one side as thin boxes, are two.
  std::optional<OrientedBox> ends;
  if (same_class && LongClass(whole.class_name)) ends = EndsOfOne(a, b);
  if (!ends && same_class &&
      SeenFromTheirOwnEnds(whole, whole_object.toward_cameras, part, part_object.toward_cameras)) {
    ends = EndsOfOne(a, b, 1.0);
  }
  if (ends && std::abs(a.Top() - b.Top()) > kEndsTopM) ends.reset();
  const std::optional<Parts> parts = PartsOfOne(whole_object, part_object);
  if (ends && FitsClassFootprint(*ends, whole.class_name, settings_)) {
    whole.box = *ends;
  } else if (parts) {
    whole.box = parts->box;
    whole.class_name = parts->class_name;
  } else if (!inside) {
    const bool touching = overlap_m3 > 0;
    // Merely touching, another class must be outvoted by the votes for each's own as well: a
    // whole that took in a face named the part's class is not the better seen for it (a table
    // whose front was named a chair, beside a chair).
    const bool outvoted_as_itself =
        VoteFor(whole_object.class_votes, whole.class_name) >=
        static_cast<double>(kOutvoted) * VoteFor(part_object.class_votes, part.class_name);
    if (BoxIoU3d(a, b) < settings_.merge_min_iou && !a.Contains(b.centre_m) &&
        !(near && (same_class ? outvoted || touching : outvoted && outvoted_as_itself && touching)))
      return false;
    if (!same_class && !outvoted) return false;
  } else if (!outvoted && a.Volume() < b.Volume() && FaceSeenFromOneSide(whole_object, b)) {
    // The whole a face inside the part, its depth unseen: the part's box is the thing's (a
    // table's front, named a chair by more views than saw the table).
    whole.box = b;
  }
  whole.appearances += part.appearances;
  whole_object.observations.insert(whole_object.observations.end(),
                                   part_object.observations.begin(),
                                   part_object.observations.end());
  whole_object.confidence_sum += part_object.confidence_sum;
  whole_object.contradictions += part_object.contradictions;
  whole.confidence = Confidence(whole_object);
  whole_object.min_confidence = std::min(whole_object.min_confidence, part_object.min_confidence);
  whole_object.confident =
      whole_object.confident || whole.confidence >= whole_object.min_confidence;
  for (const auto& [class_name, vote] : part_object.class_votes)
    whole_object.class_votes[class_name] += vote;
  if (!parts && !outvoted) whole.class_name = VotedClass(whole_object.class_votes, whole.box);
  whole_object.toward_cameras += part_object.toward_cameras;
  whole.first_seen_s = std::min(whole.first_seen_s, part.first_seen_s);
  whole.last_seen_s = std::max(whole.last_seen_s, part.last_seen_s);
  return true;
}

Refinement ObjectMap::Objects(const std::vector<ReportedObject>& reported,
                              const MapPoints& map) const {
  Refinement result;
  result.stages.raw = raw_;
  result.stages.valid = valid_;
  result.stages.merged = static_cast<int64_t>(objects_.size());
  std::vector<Tracked> kept;
  for (const Tracked& object : objects_) {
    Tracked copy = object;
    Recompute(copy, map.room_yaw_rad);
    copy.estimate.confidence = Confidence(copy);
    if (static_cast<int>(copy.observations.size()) < settings_.min_observations) continue;
    if (copy.contradictions > static_cast<int>(copy.observations.size())) continue;  // seen empty
    if (FloatsAboveTheFloor(copy.estimate)) continue;
    // Not of its class's size (a wall's picture taken for a vase): not an object of the map.
    // Narrower than its class may still be a piece of one (a table's face) until the merge.
    if (!ValidObject(copy.estimate, settings_) ||
        !FitsClassLength(copy.estimate.box, copy.estimate.class_name, settings_))
      continue;
    // One seen with too little confidence is not reported, but may be part of one that is.
    copy.min_confidence =
        WasReported(copy.estimate, reported) ? settings_.keep_confidence : settings_.min_confidence;
    copy.confident = copy.estimate.confidence >= copy.min_confidence;
    if (map.positions) {
      TrimToFaces(copy, *map.positions);
      DeepenOneSided(copy, *map.positions);
    }
    kept.push_back(std::move(copy));
  }
  // Duplicates that grew apart and together again: the better-seen one absorbs the other, over
  // and over until none does (a box grown by one merge may take in another).
  std::sort(kept.begin(), kept.end(), [](const Tracked& a, const Tracked& b) {
    return a.observations.size() > b.observations.size();
  });
  std::vector<char> absorbed(kept.size(), 0);
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < kept.size(); ++i) {
      if (absorbed[i]) continue;
      for (size_t j = i + 1; j < kept.size(); ++j) {
        // One seen too little to be reported takes in only another such of its class: the two
        // halves of a thing seen from two sides, its views shared between them.
        if (absorbed[j] ||
            (!kept[i].confident &&
             (kept[j].confident || kept[j].estimate.class_name != kept[i].estimate.class_name)))
          continue;
        if (!Absorbs(kept[i], kept[j])) continue;
        absorbed[j] = 1;
        merged = true;
      }
    }
  }
  for (size_t i = 0; i < kept.size(); ++i) {
    if (absorbed[i] || !kept[i].confident) continue;
    // Merged and still narrower than its class: a piece of something else (the half of a chair
    // named a table), not an object of the map.
    if (!FitsClassFootprint(kept[i].estimate.box, kept[i].estimate.class_name, settings_)) continue;
    ObjectVolume object = kept[i].estimate;
    object.id = static_cast<int>(result.objects.size());
    object.point_ids.clear();
    for (const auto& [id, count] : kept[i].point_counts) {
      if (count >= std::max(2, object.appearances / 20))
        object.point_ids.push_back(id);  // not a stray
    }
    std::sort(object.point_ids.begin(), object.point_ids.end());
    result.objects.push_back(std::move(object));
  }
  if (map.points_world && map.positions)
    RemoveWallPieces(result.objects, *map.points_world, *map.positions);
  if (map.points_world)
    RemoveSeenUnder(result.objects, *map.points_world, settings_.closed_base_classes);
  result.stages.reported = static_cast<int64_t>(result.objects.size());
  return result;
}

}  // namespace amaius
