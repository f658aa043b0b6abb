#include "slam/map.h"

#include <gtest/gtest.h>

namespace amaius::slam {
namespace {

Eigen::Isometry3d Pose(double yaw, const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

KeyFrame* AddKeyFrame(Map& map, const Eigen::Isometry3d& cam_from_world, size_t keypoints) {
  auto kf = std::make_unique<KeyFrame>();
  kf->cam_from_world = cam_from_world;
  kf->points.assign(keypoints, nullptr);
  kf->features.levels.assign(keypoints, 0);
  kf->features.descriptors = cv::Mat::zeros(static_cast<int>(keypoints), 32, CV_8U);
  kf->features.points_px.assign(keypoints, Eigen::Vector2d::Zero());
  return map.AddKeyFrame(std::move(kf));
}

TEST(Map, TransformKeepsWhatEachCameraSees) {
  Map map;
  KeyFrame* kf = AddKeyFrame(map, Pose(0.3, {0.1, 0.2, 0.3}), 1);
  MapPoint* point = map.AddPoint({0.5, -0.2, 3}, kf);
  const Eigen::Vector3d before = kf->cam_from_world * point->position_world;
  Similarity3 s;
  s.scale = 2.5;
  s.rotation = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.translation = {1, -2, 0.5};
  map.Transform(s);
  const Eigen::Vector3d after = kf->cam_from_world * point->position_world;
  EXPECT_LT((after - s.scale * before).norm(), 1e-9);  // same direction, metric depth
  EXPECT_EQ(map.generation(), 1u);
}

TEST(Map, CovisibilityCountsSharedPoints) {
  Map map;
  KeyFrame* a = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 40);
  KeyFrame* b = AddKeyFrame(map, Pose(0.1, {0.1, 0, 0}), 40);
  KeyFrame* c = AddKeyFrame(map, Pose(0.2, {0.2, 0, 0}), 40);
  for (int i = 0; i < 40; ++i) {
    MapPoint* p = map.AddPoint({0, 0, 3}, a);
    map.AddObservation(p, a, i);
    map.AddObservation(p, b, i);
    if (i < 10) map.AddObservation(p, c, i);  // under the threshold of 15
  }
  map.UpdateConnections(a);
  EXPECT_EQ(a->covisibility[b], 40);
  EXPECT_EQ(a->covisibility.count(c), 0u);
  EXPECT_EQ(a->BestCovisible(1).front(), b);
  EXPECT_EQ(b->covisibility[a], 40);
}

TEST(Map, CulledKeyFrameFollowsItsParent) {
  Map map;
  KeyFrame* origin = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 20);
  KeyFrame* middle = AddKeyFrame(map, Pose(0.1, {0.3, 0, 0}), 20);
  KeyFrame* last = AddKeyFrame(map, Pose(0.2, {0.6, 0, 0}), 20);
  EXPECT_EQ(origin->parent, nullptr);
  EXPECT_EQ(middle->parent, origin);
  const Eigen::Isometry3d middle_pose = middle->cam_from_world;
  map.EraseKeyFrame(middle);
  EXPECT_TRUE(middle->bad);
  EXPECT_EQ(last->parent, origin);
  EXPECT_TRUE(middle->CamFromWorld().isApprox(middle_pose));
  // A later correction of the parent carries the culled keyframe with it.
  Similarity3 s;
  s.scale = 2;
  map.Transform(s);
  EXPECT_LT((middle->CamFromWorld().translation() - 2 * middle_pose.translation()).norm(), 1e-9);
  map.EraseKeyFrame(origin);  // the origin is never culled
  EXPECT_FALSE(origin->bad);
}

TEST(Map, AKeyFrameHangsFromTheOneBeforeItNotFromAnEarlierPass) {
  Map map;
  KeyFrame* first_pass = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 40);
  KeyFrame* before = AddKeyFrame(map, Pose(0.5, {1, 0, 0}), 40);
  KeyFrame* second_pass = AddKeyFrame(map, Pose(0.05, {0.05, 0, 0}), 40);
  KeyFrame* after = AddKeyFrame(map, Pose(0.1, {0.1, 0, 0}), 40);
  // The second pass sees what the first saw, and little of the keyframe before it.
  for (int i = 0; i < 40; ++i) {
    MapPoint* p = map.AddPoint({0, 0, 3}, first_pass);
    for (KeyFrame* kf : {first_pass, second_pass, after}) map.AddObservation(p, kf, i);
    if (i < 16) map.AddObservation(p, before, i);
  }
  map.UpdateConnections(second_pass);
  ASSERT_EQ(second_pass->BestCovisible(1).front(), first_pass);
  EXPECT_EQ(second_pass->parent, before);
  EXPECT_EQ(after->parent, second_pass);
  // Culled in turn, each resolves through its nearest good ancestor.
  const Eigen::Isometry3d second_pose = second_pass->cam_from_world,
                          after_pose = after->cam_from_world;
  map.EraseKeyFrame(second_pass);
  map.EraseKeyFrame(after);
  EXPECT_EQ(after->parent, before);
  // Closing the loop moves the second pass with the keyframe before it, not with the first.
  const Eigen::Isometry3d correction = Pose(0.02, {0.1, 0, 0});
  before->cam_from_world = before->cam_from_world * correction.inverse();
  EXPECT_TRUE(second_pass->CamFromWorld().isApprox(second_pose * correction.inverse()));
  EXPECT_TRUE(after->CamFromWorld().isApprox(after_pose * correction.inverse()));
}

TEST(Map, PointWithTooFewObservationsIsErased) {
  Map map;
  KeyFrame* a = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 1);
  KeyFrame* b = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 1);
  KeyFrame* c = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 1);
  MapPoint* p = map.AddPoint({0, 0, 1}, a);
  map.AddObservation(p, a, 0);
  map.AddObservation(p, b, 0);
  map.AddObservation(p, c, 0);
  map.EraseObservation(p, c);
  EXPECT_TRUE(p->bad);
  EXPECT_EQ(a->points[0], nullptr);
  EXPECT_EQ(map.Counters().points, 0u);
}

TEST(Map, APointAKeyFrameHoldsTwiceIsNeverFreed) {
  Map map;
  KeyFrame* kf = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 2);
  MapPoint* p = map.AddPoint({0, 0, 1}, kf);
  map.AddObservation(p, kf, 0);
  map.AddObservation(p, kf, 1);  // a second keypoint matched to the same point
  EXPECT_EQ(kf->points[0], p);
  EXPECT_EQ(kf->points[1], p);
  EXPECT_EQ(p->observations.at(kf), 1);
  map.ErasePoint(p);
  EXPECT_EQ(kf->points[0], p);  // unrecorded: the keyframe still points at it
  map.BeginTrackedFrame();
  map.BeginTrackedFrame();
  EXPECT_EQ(map.FreeRetiredPoints(), 0u);
  EXPECT_TRUE(kf->points[0]->bad);
}

TEST(Map, FreesABadPointOnceTheTrackerHasMovedOn) {
  Map map;
  KeyFrame* a = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 2);
  KeyFrame* b = AddKeyFrame(map, Eigen::Isometry3d::Identity(), 2);
  MapPoint* first = map.AddPoint({0, 0, 1}, a);
  MapPoint* second = map.AddPoint({0, 0, 1}, a);
  MapPoint* kept = map.AddPoint({0, 0, 2}, a);
  for (KeyFrame* kf : {a, b}) {
    map.AddObservation(first, kf, 0);
    map.AddObservation(kept, kf, 1);
  }
  map.Replace(first, second);  // the tracker's last frame may still hold `first`
  EXPECT_EQ(first->replaced_by, second);
  EXPECT_EQ(map.FreeRetiredPoints(), 0u);
  map.BeginTrackedFrame();  // the frame that drops it from the last frame
  EXPECT_EQ(map.FreeRetiredPoints(), 0u);
  map.BeginTrackedFrame();
  map.ErasePoint(second);  // gone bad during this frame: held on until two more begin
  EXPECT_EQ(map.FreeRetiredPoints(), 1u);
  map.BeginTrackedFrame();
  EXPECT_EQ(map.FreeRetiredPoints(), 0u);
  map.BeginTrackedFrame();
  EXPECT_EQ(map.FreeRetiredPoints(), 1u);
  EXPECT_EQ(map.Points(), std::vector<MapPoint*>{kept});
  EXPECT_EQ(a->points[1], kept);
}

TEST(Map, PointIdsContinueFromAnEarlierMap) {
  Map first;
  KeyFrame* kf = AddKeyFrame(first, Eigen::Isometry3d::Identity(), 1);
  first.AddPoint({0, 0, 1}, kf);
  first.AddPoint({0, 0, 1}, kf);
  Map second(first.next_point_id());
  KeyFrame* other = AddKeyFrame(second, Eigen::Isometry3d::Identity(), 1);
  EXPECT_EQ(second.AddPoint({0, 0, 1}, other)->id, 2u);  // the views of both maps name points by id
}

TEST(Map, AbsorbsALaterMapAfterItsOwnKeyFrames) {
  Map earlier;
  KeyFrame* a = AddKeyFrame(earlier, Eigen::Isometry3d::Identity(), 1);
  KeyFrame* b = AddKeyFrame(earlier, Pose(0.1, {0.1, 0, 0}), 1);
  earlier.AddPoint({0, 0, 1}, a);
  Map later(earlier.next_point_id());
  KeyFrame* c = AddKeyFrame(later, Pose(0.2, {0.2, 0, 0}), 1);
  KeyFrame* d = AddKeyFrame(later, Pose(0.3, {0.3, 0, 0}), 1);
  MapPoint* seen_later = later.AddPoint({0, 0, 2}, d);
  earlier.Absorb(later);
  EXPECT_EQ(earlier.KeyFrames(), (std::vector<KeyFrame*>{a, b, c, d}));
  EXPECT_EQ(c->parent, b);  // the later map's first keyframe hangs from the earlier's newest
  EXPECT_EQ(d->parent, c);
  EXPECT_EQ(seen_later->first_keyframe_id, d->id);
  EXPECT_EQ(earlier.Counters().points, 2u);
  EXPECT_EQ(earlier.Counters().keyframes, 4u);
  EXPECT_EQ(later.Counters().keyframes, 0u);
  // New keyframes and points follow both maps'.
  EXPECT_EQ(AddKeyFrame(earlier, Eigen::Isometry3d::Identity(), 1)->id, d->id + 1);
  EXPECT_EQ(earlier.AddPoint({0, 0, 1}, a)->id, seen_later->id + 1);
}

}  // namespace
}  // namespace amaius::slam
