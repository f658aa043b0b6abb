#include "slam/telemetry_alignment.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace amaius::slam {
namespace {

Eigen::Matrix3d Attitude(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// The heading frame (x forward, y left, level) in T.
Eigen::Matrix2d Heading(double yaw) { return Eigen::Rotation2Dd(yaw).toRotationMatrix(); }

double AngleDeg(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle() * 180 / M_PI; }

struct Rotations {
  Eigen::Matrix3d mean = Eigen::Matrix3d::Identity();
  double spread_deg = 0;
};

// Chordal mean of world_T_from_slam over the keyframes, dropping those far from it.
std::optional<Rotations> MeanRotation(const std::vector<Eigen::Matrix3d>& samples) {
  if (samples.empty()) return std::nullopt;
  std::vector<char> used(samples.size(), 1);
  Rotations out;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < samples.size(); ++i)
      if (used[i]) sum += samples[i];
    out.mean = ProjectToRotation(sum);
    std::vector<double> angles;
    for (size_t i = 0; i < samples.size(); ++i)
      angles.push_back(AngleDeg(out.mean.transpose() * samples[i]));
    std::vector<double> sorted = angles;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                     sorted.end());
    const double limit = std::max(1.0, 3 * sorted[sorted.size() / 2]);
    double sum2 = 0;
    int n = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
      used[i] = angles[i] <= limit ? 1 : 0;
      if (used[i]) {
        sum2 += angles[i] * angles[i];
        ++n;
      }
    }
    if (n == 0) return std::nullopt;
    out.spread_deg = std::sqrt(sum2 / n);
  }
  return out;
}

}  // namespace

void TelemetryTrack::Add(const TelemetrySample& sample) {
  const double t = ToSeconds(sample.t);
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(sample.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d velocity =
      yaw * Eigen::Vector3d(sample.velocity_forward_m_s, sample.velocity_left_m_s,
                            sample.velocity_up_m_s);
  Sample s{t,
           Eigen::Vector3d(0, 0, sample.height_m),
           Eigen::Vector3d::Zero(),
           velocity,
           Eigen::Matrix2d::Zero(),
           sample.roll_rad,
           sample.pitch_rad,
           sample.yaw_rad};
  if (!samples_.empty()) {
    const Sample& last = samples_.back();
    if (t <= last.t_s) return;
    // Trapezoid rule in x and y; the height is measured.
    const double dt = t - last.t_s;
    s.body_T.head<2>() = last.body_T.head<2>() + 0.5 * (last.velocity_T + velocity).head<2>() * dt;
    s.heading_integral_s =
        last.heading_integral_s + 0.5 * (Heading(last.yaw) + Heading(s.yaw)) * dt;
  }
  s.position_T = s.body_T + Attitude(s.roll, s.pitch, s.yaw) * cam_in_body_m_;
  samples_.push_back(s);
}

std::optional<TelemetryTrack::Interpolated> TelemetryTrack::InterpolatedAt(double t_s) const {
  if (samples_.empty() || t_s < samples_.front().t_s || t_s > samples_.back().t_s)
    return std::nullopt;
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t_s,
                             [](const Sample& s, double t) { return s.t_s < t; });
  if (it == samples_.begin()) return Interpolated{it->position_T, it->heading_integral_s};
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  return Interpolated{(1 - f) * a.position_T + f * b.position_T,
                      (1 - f) * a.heading_integral_s + f * b.heading_integral_s};
}

std::optional<Eigen::Vector3d> TelemetryTrack::PositionAt(double t_s,
                                                          const Eigen::Vector2d& bias_m_s) const {
  auto at = InterpolatedAt(t_s - video_delay_s_);
  if (!at) return std::nullopt;
  at->position_T.head<2>() -= at->heading_integral_s * bias_m_s;
  return at->position_T;
}

std::optional<Eigen::Matrix2d> TelemetryTrack::HeadingIntegralAt(double t_s) const {
  const auto at = InterpolatedAt(t_s - video_delay_s_);
  if (!at) return std::nullopt;
  return at->heading_integral_s;
}

std::optional<Eigen::Matrix3d> TelemetryTrack::RotationAt(double t_s) const {
  return AttitudeAt(t_s - video_delay_s_);
}

std::optional<Eigen::Matrix3d> TelemetryTrack::AttitudeAt(double t_s) const {
  if (samples_.empty() || t_s < samples_.front().t_s || t_s > samples_.back().t_s)
    return std::nullopt;
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t_s,
                             [](const Sample& s, double t) { return s.t_s < t; });
  if (it == samples_.begin()) return Attitude(it->roll, it->pitch, it->yaw);
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  const Eigen::Quaterniond qa(Attitude(a.roll, a.pitch, a.yaw)),
      qb(Attitude(b.roll, b.pitch, b.yaw));
  return qa.slerp(f, qb).toRotationMatrix();
}

std::optional<Eigen::Matrix3d> TelemetryTrack::RotationNear(double frame_t_s,
                                                            double max_age_s) const {
  const double t_s = frame_t_s - video_delay_s_;
  if (!samples_.empty() && t_s > samples_.back().t_s && t_s - samples_.back().t_s <= max_age_s) {
    const Sample& last = samples_.back();
    return Attitude(last.roll, last.pitch, last.yaw);
  }
  return AttitudeAt(t_s);
}

std::optional<Eigen::Vector3d> TelemetryTrack::PositionNear(double frame_t_s, double max_age_s,
                                                            const Eigen::Vector2d& bias_m_s) const {
  const double t_s = frame_t_s - video_delay_s_;
  if (!samples_.empty() && t_s > samples_.back().t_s && t_s - samples_.back().t_s <= max_age_s) {
    const Sample& last = samples_.back();
    const double dt = t_s - last.t_s;
    Eigen::Vector3d position = last.position_T;
    position.head<2>() += (last.velocity_T.head<2>() - Heading(last.yaw) * bias_m_s) * dt -
                          last.heading_integral_s * bias_m_s;
    return position;
  }
  return PositionAt(frame_t_s, bias_m_s);
}

namespace {

struct WindowFit {
  AlignmentEstimate estimate;
  std::vector<double> residuals_m;  // per pair, of the final pass
  double sigma_residual_m = 0;
};

// The alignment of the keyframes as the track has them (its video delay).
std::optional<WindowFit> FitWindow(const std::vector<KeyframePose>& keyframes,
                                   const TelemetryTrack& track,
                                   const Eigen::Matrix3d& body_from_cam,
                                   const AlignmentSettings& settings) {
  std::vector<KeyframePose> used;
  std::vector<Eigen::Vector3d> q;
  std::vector<Eigen::Matrix2d> heading_integral;
  std::vector<Eigen::Matrix3d> rotation_samples;
  for (const KeyframePose& kf : keyframes) {
    const auto position = track.PositionAt(kf.t_s);
    const auto attitude = track.RotationAt(kf.t_s);
    const auto heading = track.HeadingIntegralAt(kf.t_s);
    if (!position || !attitude || !heading) continue;
    used.push_back(kf);
    q.push_back(*position);
    heading_integral.push_back(*heading);
    rotation_samples.push_back(*attitude * body_from_cam * kf.world_from_cam.linear().transpose());
  }
  if (used.size() < 3) return std::nullopt;
  const auto rotations = MeanRotation(rotation_samples);
  if (!rotations) return std::nullopt;
  const Eigen::Matrix3d& R = rotations->mean;

  struct Pair {
    Eigen::Vector3d dq, a;
    Eigen::Matrix2d dh;  // heading integral over the pair
  };
  std::vector<Pair> pairs;
  double path = 0;
  for (size_t i = 0; i < used.size(); ++i) {
    if (i > 0) path += (q[i] - q[i - 1]).norm();
    for (size_t j = i + 1; j < used.size(); ++j) {
      const double dt = used[j].t_s - used[i].t_s;
      if (dt < settings.min_pair_s) continue;
      pairs.push_back(
          {q[j] - q[i],
           R * (used[j].world_from_cam.translation() - used[i].world_from_cam.translation()),
           heading_integral[j] - heading_integral[i]});
      break;
    }
  }
  if (pairs.size() < 3 || path < settings.min_path_m) return std::nullopt;

  // x = (s, b_forward, b_left); three rows per pair, Huber weights from the residuals' MAD.
  Eigen::Vector3d x(1, 0, 0);
  std::vector<double> weight(pairs.size(), 1.0);
  double sigma_residual = 0.01;  // a first guess, for the bias prior's weight on the first pass
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  std::vector<double> residuals;
  for (int iteration = 0; iteration < 8; ++iteration) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < pairs.size(); ++k) {
      const Pair& p = pairs[k];
      Eigen::Matrix3d J;  // d(residual)/dx, rows x y z
      J << p.a.x(), p.dh(0, 0), p.dh(0, 1), p.a.y(), p.dh(1, 0), p.dh(1, 1), p.a.z(), 0, 0;
      A += weight[k] * J.transpose() * J;
      b += weight[k] * J.transpose() * p.dq;
    }
    if (settings.bias_sigma_m_s > 0) {
      // In the rows' units: a residual component's variance is sigma_residual^2 / 3.
      const double prior =
          sigma_residual * sigma_residual / 3 / std::pow(settings.bias_sigma_m_s, 2);
      A(1, 1) += prior;
      A(2, 2) += prior;
    }
    if (std::abs(A.determinant()) < 1e-12) return std::nullopt;
    x = A.ldlt().solve(b);
    information = A;
    residuals.clear();
    for (const Pair& p : pairs) {
      Eigen::Vector3d predicted = x(0) * p.a;
      predicted.head<2>() += p.dh * x.tail<2>();
      residuals.push_back((p.dq - predicted).norm());
    }
    std::vector<double> sorted = residuals;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                     sorted.end());
    sigma_residual = std::max(1e-3, 1.4826 * sorted[sorted.size() / 2]);
    const double huber = 1.345 * sigma_residual;
    for (size_t k = 0; k < pairs.size(); ++k)
      weight[k] = residuals[k] <= huber ? 1.0 : huber / residuals[k];
  }
  if (!(x(0) > 0) || !std::isfinite(x(0))) return std::nullopt;

  AlignmentEstimate estimate;
  estimate.world_T_from_slam.scale = x(0);
  estimate.world_T_from_slam.rotation = R;
  // Each residual vector has three components of variance sigma^2 / 3.
  const Eigen::Matrix3d covariance = information.inverse() * (sigma_residual * sigma_residual / 3);
  estimate.scale_sigma = std::sqrt(std::max(0.0, covariance(0, 0)));
  estimate.velocity_bias_m_s = x.tail<2>();
  const auto anchor_q = settings.anchor
                            ? track.PositionAt(settings.anchor->t_s, estimate.velocity_bias_m_s)
                            : std::nullopt;
  // The offset, a weighted mean over the keyframes: from an anchor, the dead reckoning drifts
  // as a random walk, so a keyframe's horizontal target is worth less the longer after the
  // anchor it is; the height is measured, and every keyframe counts alike.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero(), weights = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < used.size(); ++i) {
    Eigen::Vector3d target = q[i];
    Eigen::Vector3d w = Eigen::Vector3d::Ones();
    if (anchor_q) {
      target.head<2>() = settings.anchor->centre_T.head<2>() + (q[i] - *anchor_q).head<2>() -
                         heading_integral[i] * estimate.velocity_bias_m_s;
      const double variance_m2 =
          settings.anchor_sigma_m * settings.anchor_sigma_m +
          kDeadReckoningWalkM * kDeadReckoningWalkM * std::abs(used[i].t_s - settings.anchor->t_s);
      w.head<2>().setConstant(1 / variance_m2);
    }
    offset += w.cwiseProduct(target - x(0) * (R * used[i].world_from_cam.translation()));
    weights += w;
  }
  estimate.world_T_from_slam.translation = offset.cwiseQuotient(weights);
  estimate.rotation_spread_deg = rotations->spread_deg;
  estimate.keyframes = static_cast<int>(used.size());
  estimate.pairs = static_cast<int>(pairs.size());
  estimate.outlier_pairs = static_cast<int>(
      std::count_if(weight.begin(), weight.end(), [](double w) { return w < 0.5; }));
  estimate.path_m = path;
  estimate.video_delay_s = track.video_delay_s();
  return WindowFit{estimate, residuals, sigma_residual};
}

}  // namespace

std::optional<AlignmentEstimate> EstimateWindowAlignment(const std::vector<KeyframePose>& keyframes,
                                                         const TelemetryTrack& track,
                                                         const Eigen::Matrix3d& body_from_cam,
                                                         const AlignmentSettings& settings) {
  const std::optional<WindowFit> base = FitWindow(keyframes, track, body_from_cam, settings);
  if (!base) return std::nullopt;
  if (settings.video_delay_search_s <= 0) return base->estimate;
  // The fit with a video delay shift_s longer than the track's: the telemetry is read that much
  // earlier, as if the keyframes (and the anchor) were stamped that much earlier.
  const auto fit_shifted = [&](double shift_s) {
    std::vector<KeyframePose> shifted = keyframes;
    for (KeyframePose& kf : shifted) kf.t_s -= shift_s;
    AlignmentSettings shifted_settings = settings;
    if (shifted_settings.anchor) shifted_settings.anchor->t_s -= shift_s;
    return FitWindow(shifted, track, body_from_cam, shifted_settings);
  };
  // Each shift's Huber cost in the base fit's noise, per pair (a shift moves pairs in or out at
  // the telemetry's ends), with the prior on the delay.
  const double huber_m = 1.345 * base->sigma_residual_m;
  const double variance_m2 = base->sigma_residual_m * base->sigma_residual_m / 3;
  const auto cost = [&](const WindowFit& fit, double shift_s) {
    double sum = 0;
    for (double r : fit.residuals_m)
      sum += r <= huber_m ? r * r : 2 * huber_m * r - huber_m * huber_m;
    const double per_pair = sum / static_cast<double>(fit.residuals_m.size());
    return per_pair * static_cast<double>(base->residuals_m.size()) / variance_m2 +
           std::pow(shift_s / settings.video_delay_sigma_s, 2);
  };
  constexpr double kStepS = 0.02;
  const int steps = static_cast<int>(std::floor(settings.video_delay_search_s / kStepS));
  std::vector<double> costs;
  for (int i = -steps; i <= steps; ++i) {
    const double shift_s = i * kStepS;
    const std::optional<WindowFit> fit = i == 0 ? base : fit_shifted(shift_s);
    costs.push_back(fit ? cost(*fit, shift_s) : std::numeric_limits<double>::infinity());
  }
  const auto best = static_cast<int>(std::min_element(costs.begin(), costs.end()) - costs.begin());
  double shift_s = (best - steps) * kStepS;
  if (best > 0 && best + 1 < static_cast<int>(costs.size()) && std::isfinite(costs[best - 1]) &&
      std::isfinite(
          costs[best + 1])) {  // the parabola's vertex through the best and its two neighbours
    const double curvature = costs[best - 1] - 2 * costs[best] + costs[best + 1];
    if (curvature > 0) shift_s += kStepS * 0.5 * (costs[best - 1] - costs[best + 1]) / curvature;
  }
  if (shift_s == 0) return base->estimate;
  std::optional<WindowFit> fit = fit_shifted(shift_s);
  if (!fit) return base->estimate;
  fit->estimate.video_delay_s = track.video_delay_s() + shift_s;
  return fit->estimate;
}

std::optional<AlignmentEstimate> EstimateFromTwoKeyframes(const KeyframePose& first,
                                                          const KeyframePose& second,
                                                          const TelemetryTrack& track,
                                                          const Eigen::Matrix3d& body_from_cam) {
  const auto q1 = track.PositionAt(first.t_s), q2 = track.PositionAt(second.t_s);
  const auto r1 = track.RotationAt(first.t_s), r2 = track.RotationAt(second.t_s);
  if (!q1 || !q2 || !r1 || !r2) return std::nullopt;
  const double slam_distance =
      (second.world_from_cam.translation() - first.world_from_cam.translation()).norm();
  if (slam_distance <= 0) return std::nullopt;
  const auto rotations =
      MeanRotation({*r1 * body_from_cam * first.world_from_cam.linear().transpose(),
                    *r2 * body_from_cam * second.world_from_cam.linear().transpose()});
  if (!rotations) return std::nullopt;
  AlignmentEstimate estimate;
  estimate.world_T_from_slam.scale = (*q2 - *q1).norm() / slam_distance;
  if (!(estimate.world_T_from_slam.scale > 0)) return std::nullopt;
  estimate.world_T_from_slam.rotation = rotations->mean;
  estimate.world_T_from_slam.translation =
      *q1 -
      estimate.world_T_from_slam.scale * (rotations->mean * first.world_from_cam.translation());
  estimate.rotation_spread_deg = rotations->spread_deg;
  estimate.keyframes = 2;
  estimate.pairs = 1;
  estimate.path_m = (*q2 - *q1).norm();
  return estimate;
}

}  // namespace amaius::slam
