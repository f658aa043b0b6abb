#include "daemon/survey_journal.h"

#include "daemon/map_runner.h"

namespace amaius {
namespace {

constexpr double kToleranceM = 0.001, kToleranceRad = 0.001;

bool Differ(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() > kToleranceM ||
         Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() > kToleranceRad;
}

// The similarity that carries the points as written onto where the SLAM has them now, fitted to
// the points it explains to within 2 cm (local bundle adjustment moves some on their own); none
// when the map as a whole did not move.
std::optional<Similarity3> WholeMapCorrection(const std::unordered_map<uint64_t, Eigen::Vector3d>& written,
                                              const std::vector<slam::MapSnapshot::Point>& now) {
  std::vector<Eigen::Vector3d> before, after;
  for (const slam::MapSnapshot::Point& p : now) {
    if (const auto found = written.find(p.id); found != written.end()) {
      before.push_back(found->second);
      after.push_back(p.position_world);
    }
  }
  constexpr size_t kMinPoints = 20;
  if (before.size() < kMinPoints) return std::nullopt;
  std::optional<Similarity3> fit = AlignUmeyama(before, after, true);
  if (!fit) return std::nullopt;
  std::vector<Eigen::Vector3d> explained_before, explained_after;
  size_t moved = 0;
  for (size_t i = 0; i < before.size(); ++i) {
    if ((*fit * before[i] - after[i]).norm() < 0.02) {
      explained_before.push_back(before[i]);
      explained_after.push_back(after[i]);
    }
    if ((before[i] - after[i]).norm() > kToleranceM) ++moved;
  }
  if (moved * 2 < before.size() || explained_before.size() < kMinPoints) return std::nullopt;
  return AlignUmeyama(explained_before, explained_after, true);
}

journal::SlamCounts Counts(const slam::SlamSummary& s) {
  return {s.frames,
          s.tracked,
          s.lost,
          s.before_initialisation,
          s.relocalisations,
          s.initialised_frame,
          s.initialised_t_s,
          s.maps};
}

}  // namespace

SurveyJournal::SurveyJournal(const std::filesystem::path& path, const SurveySettings& settings,
                             const journal::SurveyRecord& survey)
    : writer_(path, {.sync = settings.journal_sync}), settings_(settings) {
  writer_.Append(survey);
  writer_.Flush();
  thread_ = std::thread([this] { Loop(); });
}

SurveyJournal::~SurveyJournal() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SurveyJournal::Telemetry(const TelemetrySample& sample) { writer_.Append(sample); }

void SurveyJournal::View(const TrackedView& view, const Eigen::Isometry3d& world_from_cam) {
  writer_.Append(journal::ViewRecord{view.index, view.t_s, world_from_cam, view.points});
}

void SurveyJournal::Detections(int64_t frame_index, const std::vector<Detection>& detections) {
  writer_.Append(journal::DetectionsRecord{frame_index, detections});
}

void SurveyJournal::MapState(slam::MapSnapshot snapshot, Trajectory frames,
                             const slam::SlamSummary& summary) {
  {
    std::lock_guard lock(mutex_);
    pending_ = State{std::move(snapshot), std::move(frames), summary};
  }
  wake_.notify_all();
}

void SurveyJournal::Objects(const SurveyMap& map, double t_s) {
  journal::ObjectsRecord record{t_s, {}};
  for (const ObjectVolume& o : map.objects().objects) {
    record.objects.push_back({o.id, o.class_name, o.box.centre_m, o.box.size_m, o.box.yaw_rad,
                              o.confidence, o.appearances});
  }
  writer_.Append(record);
}

void SurveyJournal::Settings(const journal::SurveyRecord& survey) { writer_.Append(survey); }

void SurveyJournal::End(const std::string& how) {
  {
    std::unique_lock lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  writer_.Append(journal::EndRecord{how, NowUtc()});
  writer_.Flush();
}

void SurveyJournal::Loop() {
  const auto period = std::chrono::duration<double>(settings_.journal_flush_s);
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait_for(lock, period, [this] { return stop_ || pending_.has_value(); });
    std::optional<State> state;
    state.swap(pending_);
    const bool stopping = stop_;
    lock.unlock();
    if (state) WriteState(*state);
    writer_.Flush();
    lock.lock();
    if (stopping && !pending_) return;
  }
}

void SurveyJournal::WriteState(const State& state) {
  journal::MapStateRecord record;
  record.t_s = state.frames.empty() ? 0 : state.frames.back().t_s;
  // After records were lost the changes would not apply to what the file holds: all of it again.
  const uint64_t drops = writer_.drops();
  record.full = !written_once_ || drops != drops_seen_;
  if (record.full) {
    written_points_.clear();
    written_frames_.clear();
    written_scale_ = 0;
  }
  drops_seen_ = drops;
  written_once_ = true;
  record.map_index = state.snapshot.map_index;
  record.metric = state.snapshot.metric;

  record.correction = WholeMapCorrection(written_points_, state.snapshot.points);
  if (record.correction) {
    for (auto& [id, p] : written_points_) p = *record.correction * p;
    for (auto& [t_s, pose] : written_frames_) pose = journal::Corrected(*record.correction, pose);
  }

  std::unordered_map<uint64_t, Eigen::Vector3d> points;
  points.reserve(state.snapshot.points.size());
  for (const slam::MapSnapshot::Point& p : state.snapshot.points) {
    const auto before = written_points_.find(p.id);
    if (before == written_points_.end() || (before->second - p.position_world).norm() > kToleranceM) {
      record.points_set.push_back({p.id, p.position_world, p.observations});
      points.emplace(p.id, p.position_world.cast<float>().cast<double>());
    } else {
      points.emplace(p.id, before->second);
    }
  }
  for (const auto& [id, _] : written_points_) {
    if (!points.count(id)) record.points_erased.push_back(id);
  }
  written_points_ = std::move(points);

  std::map<double, Eigen::Isometry3d> frames;
  for (const StampedPose& p : state.frames) {
    const auto before = written_frames_.find(p.t_s);
    if (before == written_frames_.end() || Differ(before->second, p.world_from_cam)) {
      record.frames_set.push_back(p);
      frames.emplace(p.t_s, p.world_from_cam);
    } else {
      frames.emplace(p.t_s, before->second);
    }
  }
  for (const auto& [t_s, _] : written_frames_) {
    if (!frames.count(t_s)) record.frames_erased.push_back(t_s);
  }
  written_frames_ = std::move(frames);

  record.keyframes = state.snapshot.keyframes;
  const std::vector<slam::ScaleRecord>& scale = state.summary.scale;
  if (scale.size() < written_scale_) written_scale_ = 0;
  for (size_t i = written_scale_; i < scale.size(); ++i) {
    const slam::ScaleRecord& s = scale[i];
    record.scale_added.push_back(
        {s.t_s, s.scale, s.scale_sigma, s.rotation_spread_deg, s.keyframes, s.applied});
  }
  written_scale_ = scale.size();
  record.counts = Counts(state.summary);
  writer_.Append(record);
}

}  // namespace amaius
