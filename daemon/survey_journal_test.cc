#include "daemon/survey_journal.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <random>
#include <thread>

#include "journal/journal_replay.h"

namespace amaius {
namespace {

Eigen::Isometry3d Pose(double x, double yaw_rad) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, 0.5 * x, 1.2);
  return pose;
}

// Waits for the journal's thread to have appended `records` records.
void AwaitRecords(const SurveyJournal& journal, uint64_t records) {
  for (int i = 0; i < 500 && journal.stats().records < records; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(journal.stats().records, records);
}

// A whole-map correction (1 % scale, 1 deg of gravity) written as one similarity plus the few
// points and poses that moved on their own: the journal read back holds the SLAM's state to 1 mm.
TEST(SurveyJournal, StateChangesReadBackWithinAMillimetre) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("survey_journal_" + std::to_string(::getpid()) + ".amj");
  std::filesystem::remove(path);
  SurveySettings settings;
  settings.journal_flush_s = 0.05;
  settings.journal_sync = false;
  SurveyJournal journal(path, settings, {});

  std::mt19937 random(4);
  std::uniform_real_distribution<double> coordinate(-5, 5);
  slam::MapSnapshot map;
  for (uint64_t id = 0; id < 2000; ++id)
    map.points.push_back({id, {coordinate(random), coordinate(random), coordinate(random) / 4}, 3});
  Trajectory frames;
  for (int i = 0; i < 300; ++i) frames.push_back({i / 30.0, Pose(i * 0.01, i * 0.002)});
  map.keyframes = {frames.front(), frames.back()};
  journal.MapState(map, frames, {});
  AwaitRecords(journal, 2);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const uint64_t first_bytes = journal.stats().bytes_written;

  Similarity3 correction;
  correction.scale = 1.01;
  correction.rotation = Eigen::AngleAxisd(0.0175, Eigen::Vector3d::UnitX()).toRotationMatrix();
  correction.translation = Eigen::Vector3d(0.02, -0.01, 0.03);
  for (auto& p : map.points) p.position_world = correction * p.position_world;
  for (int i = 0; i < 5; ++i) map.points[static_cast<size_t>(i) * 100].position_world.x() += 0.05;
  map.points.erase(map.points.begin() + 1000, map.points.begin() + 1003);
  for (uint64_t id = 5000; id < 5010; ++id) map.points.push_back({id, {1, 2, 0.5}, 2});
  for (StampedPose& f : frames) f.world_from_cam = journal::Corrected(correction, f.world_from_cam);
  frames[10].world_from_cam.translation().y() += 0.03;
  frames.push_back({10.0, Pose(3, 0.6)});
  journal.MapState(map, frames, {});
  AwaitRecords(journal, 3);
  journal.End("finished");
  const uint64_t second_bytes = journal.stats().bytes_written - first_bytes;
  EXPECT_LT(second_bytes, 2000u) << "the correction, 15 points and 2 poses, not the whole map";

  const journal::JournalContents c = journal::ReadJournal(path);
  EXPECT_EQ(c.state_records, 2);
  ASSERT_EQ(c.points.size(), map.points.size());
  double worst_m = 0;
  for (const auto& p : map.points)
    worst_m = std::max(worst_m, (c.points.at(p.id).position_world - p.position_world).norm());
  EXPECT_LT(worst_m, 0.001);
  ASSERT_EQ(c.frames.size(), frames.size());
  worst_m = 0;
  for (const StampedPose& f : frames)
    worst_m = std::max(worst_m,
                       (c.frames.at(f.t_s).translation() - f.world_from_cam.translation()).norm());
  EXPECT_LT(worst_m, 0.001);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace amaius
