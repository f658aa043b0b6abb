// The live survey's crash-safe journal (docs/journal.md): telemetry, tracked views, detections
// and the live map's objects are appended as they come; the SLAM's state, handed over every
// survey.journal_state_s, is turned into its changes since the last one on the journal's own
// thread, which also writes everything to the disk every survey.journal_flush_s. A change that
// moves the whole map (the SLAM's scale and gravity corrections) is written as one similarity;
// points and poses are written again only where they then differ from what the journal holds
// by more than 1 mm (or 0.06 deg), so a reader's state stays within that of the SLAM's.
#pragma once

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>

#include "core/settings.h"
#include "daemon/tracked_views.h"
#include "journal/journal_writer.h"
#include "slam/slam.h"

namespace amaius {

class SurveyJournal {
 public:
  // Throws std::runtime_error when the journal cannot be created.
  SurveyJournal(const std::filesystem::path& path, const SurveySettings& settings,
                const journal::SurveyRecord& survey);
  ~SurveyJournal();  // stops its thread and writes what it holds
  SurveyJournal(const SurveyJournal&) = delete;
  SurveyJournal& operator=(const SurveyJournal&) = delete;

  // From any thread; none blocks on the disk.
  void Telemetry(const TelemetrySample& sample);
  void View(const TrackedView& view, const Eigen::Isometry3d& world_from_cam);
  void Detections(int64_t frame_index, const std::vector<Detection>& detections);
  void MapState(slam::MapSnapshot snapshot, Trajectory frames, const slam::SlamSummary& summary);
  void Objects(const SurveyMap& map, double t_s);
  // Settings reloaded during the survey: a survey record again (the last one read back wins).
  void Settings(const journal::SurveyRecord& survey);
  // The end record, then everything written; nothing is appended after it.
  void End(const std::string& how);

  journal::JournalStats stats() const { return writer_.stats(); }

 private:
  struct State {
    slam::MapSnapshot snapshot;
    Trajectory frames;
    slam::SlamSummary summary;
  };
  void Loop();
  void WriteState(const State& state);

  journal::JournalWriter writer_;
  const SurveySettings settings_;

  std::mutex mutex_;  // pending_, stop_
  std::condition_variable wake_;
  std::optional<State> pending_;
  bool stop_ = false;

  // What the state records so far left the journal's readers with (the journal's thread only).
  std::unordered_map<uint64_t, Eigen::Vector3d> written_points_;
  std::map<double, Eigen::Isometry3d> written_frames_;
  size_t written_scale_ = 0;
  uint64_t drops_seen_ = 0;
  bool written_once_ = false;

  std::thread thread_;
};

}  // namespace amaius
