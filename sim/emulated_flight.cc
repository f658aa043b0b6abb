#include "sim/emulated_flight.h"

#include <algorithm>
#include <cmath>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "core/tum_trajectory.h"
#include "drivers/recording/recording.h"
#include "drivers/video/video_file_reader.h"

namespace amaius {

EmulatedFlight::EmulatedFlight(const std::filesystem::path& recording_dir) {
  if (recording_dir.empty()) return;
  Recording recording = ReadRecording(recording_dir);
  for (RecordedUnit& unit : recording.video)
    frames_.emplace_back(unit.bytes.begin(), unit.bytes.end());
  if (recording.video.size() > 1 && recording.video.back().t > recording.video.front().t) {
    fps_ = static_cast<double>(recording.video.size() - 1) /
           ToSeconds(recording.video.back().t - recording.video.front().t);
  }
  const Timestamp start = !recording.video.empty()       ? recording.video.front().t
                          : !recording.telemetry.empty() ? recording.telemetry.front().t
                                                         : Timestamp{0};
  for (TelemetrySample& sample : recording.telemetry) sample.t -= start;
  telemetry_ = std::move(recording.telemetry);
}

namespace {

// The body's state at t_s along a camera trajectory: position and attitude interpolated,
// velocity by central differences.
BodyState StateAlong(const Trajectory& trajectory, const Eigen::Isometry3d& cam_from_body, double t_s) {
  const auto pose_at = [&](double t) {
    const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                        [](const StampedPose& p, double value) { return p.t_s < value; });
    if (after == trajectory.begin()) return trajectory.front().world_from_cam * cam_from_body;
    if (after == trajectory.end()) return trajectory.back().world_from_cam * cam_from_body;
    const StampedPose& a = *(after - 1);
    const StampedPose& b = *after;
    const double f = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(a.world_from_cam.linear())
                        .slerp(f, Eigen::Quaterniond(b.world_from_cam.linear()))
                        .toRotationMatrix();
    pose.translation() = (1 - f) * a.world_from_cam.translation() + f * b.world_from_cam.translation();
    return pose * cam_from_body;
  };
  constexpr double kStepS = 0.05;
  BodyState state;
  state.t_s = t_s;
  state.world_from_body = pose_at(t_s);
  state.velocity_world_m_s = (pose_at(t_s + kStepS).translation() - pose_at(t_s - kStepS).translation()) / (2 * kStepS);
  const Eigen::Matrix3d r = state.world_from_body.linear();  // Rz(yaw) Ry(pitch) Rx(roll)
  state.yaw_rad = std::atan2(r(1, 0), r(0, 0));
  state.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  state.roll_rad = std::atan2(r(2, 1), r(2, 2));
  return state;
}

}  // namespace

EmulatedFlight::EmulatedFlight(const std::filesystem::path& video, const std::filesystem::path& trajectory_file,
                               Drone drone, const Eigen::Isometry3d& body_from_cam) {
  VideoFileReader reader(video);
  while (std::optional<std::vector<uint8_t>> unit = reader.NextAccessUnit()) frames_.emplace_back(unit->begin(), unit->end());
  if (frames_.empty()) throw std::runtime_error(video.string() + ": no video access units");
  if (reader.fps() > 0) fps_ = reader.fps();
  if (trajectory_file.empty()) return;
  Trajectory trajectory = ReadTumTrajectory(trajectory_file);
  if (trajectory.size() < 2) throw std::runtime_error(trajectory_file.string() + ": fewer than two poses");
  const double start_s = trajectory.front().t_s;
  for (StampedPose& pose : trajectory) pose.t_s -= start_s;
  const Eigen::Isometry3d cam_from_body = body_from_cam.inverse();
  // As the drone reports it: its rate and wire rounding, without the simulator's sensor noise.
  const TelemetryNoise exact{0, 0, 0, 0, 0};
  telemetry_ = SimulateTelemetry([&](double t_s) { return StateAlong(trajectory, cam_from_body, t_s); }, drone, exact,
                                 trajectory.back().t_s, 1);
}

EmulatedFlight EmulatedFlight::Load(const std::filesystem::path& recording, const std::filesystem::path& video,
                                    const std::filesystem::path& trajectory, Drone drone) {
  if (!recording.empty()) return EmulatedFlight(recording);
  if (video.empty()) {
    if (!trajectory.empty()) throw std::runtime_error("a trajectory needs its video (--video)");
    return EmulatedFlight();
  }
  const CameraProfile camera =
      LoadCameraProfile(ResolveCameraProfilePath(drone == Drone::kTello ? "tello" : "bebop2", DefaultConfigDir()));
  return EmulatedFlight(video, trajectory, drone, camera.body_from_cam);
}

double EmulatedFlight::LoopS() const {
  if (!frames_.empty()) return static_cast<double>(frames_.size()) / fps_;
  return std::max(ToSeconds(telemetry_.back().t), 0.1);
}

TelemetrySample EmulatedFlight::SampleAt(double t_s) const {
  if (telemetry_.empty()) {
    TelemetrySample hovering;
    hovering.battery_percent = 87;
    hovering.flying_state = FlyingState::kLanded;
    return hovering;
  }
  if (t_s < 0) return telemetry_.front();
  const double loop_s = LoopS();
  const double at = std::fmod(t_s, loop_s);
  const auto after = std::upper_bound(
      telemetry_.begin(), telemetry_.end(), at,
      [](double value, const TelemetrySample& s) { return value < ToSeconds(s.t); });
  if (after != telemetry_.begin()) return *(after - 1);
  return t_s < loop_s ? telemetry_.front() : telemetry_.back();  // the previous loop's last
}

std::optional<double> EmulatedFlight::NextSampleDue(double t_s) const {
  if (telemetry_.empty()) return std::nullopt;
  if (t_s < 0) return std::max(0.0, ToSeconds(telemetry_.front().t));
  const double loop_s = LoopS();
  const double loop_start_s = std::floor(t_s / loop_s) * loop_s;
  const auto after = std::upper_bound(
      telemetry_.begin(), telemetry_.end(), t_s - loop_start_s,
      [](double value, const TelemetrySample& s) { return value < ToSeconds(s.t); });
  if (after == telemetry_.end())
    return loop_start_s + loop_s + std::max(0.0, ToSeconds(telemetry_.front().t));
  return loop_start_s + ToSeconds(after->t);
}

double EmulatedFlight::SecondsInto(bool streaming,
                                   std::chrono::steady_clock::time_point stream_start) {
  if (!streaming) return -1;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - stream_start).count();
}

std::chrono::steady_clock::time_point EmulatedFlight::NextSendTime(
    bool streaming, std::chrono::steady_clock::time_point stream_start, double flight_s,
    double period_s) const {
  using Duration = std::chrono::steady_clock::duration;
  const std::optional<double> due_s = streaming ? NextSampleDue(flight_s) : std::nullopt;
  if (due_s)
    return stream_start +
           std::chrono::duration_cast<Duration>(std::chrono::duration<double>(*due_s));
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<Duration>(std::chrono::duration<double>(period_s));
}

}  // namespace amaius
