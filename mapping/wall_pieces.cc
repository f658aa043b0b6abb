#include "mapping/wall_pieces.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace amaius {
namespace {

// A flat thing's points' spread across its plane, and the plane's thickness: a wall's points lie
// up to 5 cm off it where the map's scale drifted.
constexpr double kFlatM = 0.06;
// Where past each end the plane is looked for: not just past it, where the object's own face
// may go on a little beyond the points it holds.
constexpr double kPastEndFromM = 0.2, kPastEndToM = 1.0;
constexpr size_t kMinPoints = 10;       // on the object, and on the plane past each end
constexpr double kNeighbourMarginM = 0.05;  // about another object's box: its points are its own
constexpr double kPastEndShare = 0.05;  // of the object's points, past each end

struct Plane {
  Eigen::Vector2d centre_m, along, normal;
  double low_m = 0, high_m = 0;    // the object's extent along it
  double bottom_m = 0, top_m = 0;  // and in height
};

bool IsPieceOfWall(const ObjectVolume& object, const std::vector<ObjectVolume>& objects,
                   const std::vector<Eigen::Vector3d>& points_world,
                   const std::unordered_map<uint64_t, Eigen::Vector3d>& positions) {
  std::vector<Eigen::Vector3d> own;
  for (uint64_t id : object.point_ids) {
    if (const auto found = positions.find(id); found != positions.end())
      own.push_back(found->second);
  }
  if (own.size() < kMinPoints) return false;
  Plane plane;
  plane.centre_m.setZero();
  for (const Eigen::Vector3d& p : own) plane.centre_m += p.head<2>();
  plane.centre_m /= static_cast<double>(own.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : own) {
    const Eigen::Vector2d d = p.head<2>() - plane.centre_m;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter /
                                                              static_cast<double>(own.size()));
  if (std::sqrt(std::max(0.0, solver.eigenvalues()(0))) > kFlatM) return false;
  plane.normal = solver.eigenvectors().col(0);
  plane.along = solver.eigenvectors().col(1);
  plane.low_m = plane.bottom_m = 1e300;
  plane.high_m = plane.top_m = -1e300;
  for (const Eigen::Vector3d& p : own) {
    const double s = (p.head<2>() - plane.centre_m).dot(plane.along);
    plane.low_m = std::min(plane.low_m, s);
    plane.high_m = std::max(plane.high_m, s);
    plane.bottom_m = std::min(plane.bottom_m, p.z());
    plane.top_m = std::max(plane.top_m, p.z());
  }
  // Over its upper half: below, the floor runs on past any object. Another object's points are
  // not the wall's (chairs in line with a table's front at its ends).
  const auto neighbours = [&](const Eigen::Vector3d& p) {
    return std::any_of(objects.begin(), objects.end(), [&](const ObjectVolume& other) {
      return &other != &object && other.box.Contains(p, kNeighbourMarginM);
    });
  };
  const double from_m = (plane.bottom_m + plane.top_m) / 2;
  size_t before = 0, after = 0;
  for (const Eigen::Vector3d& p : points_world) {
    if (p.z() < from_m || p.z() > plane.top_m) continue;
    const Eigen::Vector2d d = p.head<2>() - plane.centre_m;
    if (std::abs(d.dot(plane.normal)) > kFlatM || neighbours(p)) continue;
    const double s = d.dot(plane.along);
    before += s < plane.low_m - kPastEndFromM && s > plane.low_m - kPastEndToM ? 1 : 0;
    after += s > plane.high_m + kPastEndFromM && s < plane.high_m + kPastEndToM ? 1 : 0;
  }
  const size_t needed = std::max(
      kMinPoints, static_cast<size_t>(std::ceil(kPastEndShare * static_cast<double>(own.size()))));
  return before >= needed && after >= needed;
}

}  // namespace

int64_t RemoveWallPieces(std::vector<ObjectVolume>& objects,
                         const std::vector<Eigen::Vector3d>& points_world,
                         const std::unordered_map<uint64_t, Eigen::Vector3d>& positions) {
  std::vector<ObjectVolume> kept;
  for (const ObjectVolume& o : objects)
    if (!IsPieceOfWall(o, objects, points_world, positions)) kept.push_back(o);
  const auto removed = static_cast<int64_t>(objects.size() - kept.size());
  objects = std::move(kept);
  for (size_t i = 0; i < objects.size(); ++i) objects[i].id = static_cast<int>(i);
  return removed;
}

}  // namespace amaius
