#include "mapping/footprint_votes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace amaius {
namespace {

// Square to the room's walls unless that rectangle is more than this times the least one (a
// square footprint turned by more than 15 deg).
constexpr double kSquareAreaMax = 1.5;

void Vote(uint16_t& votes) {
  votes = static_cast<uint16_t>(std::min<int>(votes + 1, std::numeric_limits<uint16_t>::max()));
}

}  // namespace

FootprintVotes::FootprintVotes(const Eigen::Vector2d& centre_m, double reach_m, double cell_m)
    : origin_m_(centre_m.array() - reach_m),
      cell_m_(cell_m),
      side_(static_cast<int>(std::ceil(2 * reach_m / cell_m))),
      votes_(static_cast<size_t>(side_ * side_), 0),
      low_x_(side_),
      low_y_(side_) {}

void FootprintVotes::Add(const OrientedBox& view) {
  ++views_;
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::max()), high = -low;
  for (const Eigen::Vector2d& c : view.FootprintCorners()) {
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
  const auto cell = [&](double m, double origin) {
    return std::clamp(static_cast<int>(std::floor((m - origin) / cell_m_)), 0, side_ - 1);
  };
  const int x0 = cell(low.x(), origin_m_.x()), x1 = cell(high.x(), origin_m_.x());
  const int y0 = cell(low.y(), origin_m_.y()), y1 = cell(high.y(), origin_m_.y());
  const BoxMembership inside(view);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d cell_centre_m = origin_m_ + cell_m_ * Eigen::Vector2d(x + 0.5, y + 0.5);
      if (!inside({cell_centre_m.x(), cell_centre_m.y(), view.centre_m.z()})) continue;
      Vote(votes_[static_cast<size_t>(y * side_ + x)]);
      low_x_ = std::min(low_x_, x);
      high_x_ = std::max(high_x_, x);
      low_y_ = std::min(low_y_, y);
      high_y_ = std::max(high_y_, y);
    }
  }
}

std::optional<Footprint> FootprintVotes::Estimate(double share,
                                                  std::optional<double> room_yaw_rad) const {
  if (high_x_ < low_x_) return std::nullopt;
  uint16_t most = 0;
  for (int y = low_y_; y <= high_y_; ++y)
    for (int x = low_x_; x <= high_x_; ++x)
      most = std::max(most, votes_[static_cast<size_t>(y * side_ + x)]);
  const int needed = std::min<int>(most, std::max(1, static_cast<int>(std::ceil(share * views_))));
  // The outer corners of each row's first and last agreed cell: all the hull needs.
  std::vector<cv::Point2f> corners;
  for (int y = low_y_; y <= high_y_; ++y) {
    const uint16_t* row = &votes_[static_cast<size_t>(y * side_)];
    int first = low_x_, last = high_x_;
    while (first <= high_x_ && row[first] < needed) ++first;
    if (first > high_x_) continue;
    while (row[last] < needed) --last;
    for (int dy = 0; dy < 2; ++dy) {
      corners.emplace_back(static_cast<float>(first), static_cast<float>(y + dy));
      corners.emplace_back(static_cast<float>(last + 1), static_cast<float>(y + dy));
    }
  }
  const cv::RotatedRect least = cv::minAreaRect(corners);
  if (room_yaw_rad) {
    std::vector<Eigen::Vector3d> corners_m;
    for (const cv::Point2f& p : corners)
      corners_m.emplace_back(origin_m_.x() + cell_m_ * p.x, origin_m_.y() + cell_m_ * p.y, 0);
    const OrientedBox squared = BoundingBox(corners_m.data(), corners_m.size(), *room_yaw_rad);
    if (squared.size_m.head<2>().prod() <= kSquareAreaMax * least.size.area() * cell_m_ * cell_m_) {
      return Footprint{squared.centre_m.head<2>(), squared.size_m.head<2>(), *room_yaw_rad};
    }
  }
  cv::Point2f rect[4];
  least.points(rect);
  const Eigen::Vector2d p0(rect[0].x, rect[0].y), p1(rect[1].x, rect[1].y),
      p2(rect[2].x, rect[2].y);
  const Eigen::Vector2d along = p1 - p0;
  Footprint footprint;
  footprint.centre_m = origin_m_ + cell_m_ * (p0 + p2) / 2;
  footprint.size_m = cell_m_ * Eigen::Vector2d(along.norm(), (p2 - p1).norm());
  footprint.yaw_rad = std::atan2(along.y(), along.x());
  return footprint;
}

}  // namespace amaius
