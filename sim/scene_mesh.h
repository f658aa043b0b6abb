// Turns a scene into triangles and materials for the rasteriser: floor and ceiling polygons,
// walls, posters, and furniture boxes whose sides carry photographs of their class.
#pragma once

#include <array>
#include <vector>

#include "sim/mesh.h"
#include "sim/object_photos.h"
#include "sim/scene.h"

namespace amaius {

// Throws std::runtime_error naming an image that cannot be read.
Mesh BuildSceneMesh(const Scene& scene, const ObjectPhotos& photos);

// The four footprint corners of an object in the world, counter-clockwise.
std::array<Eigen::Vector2d, 4> Footprint(const SceneObject& object);

// Triangulates a simple polygon (ear clipping); indices into polygon, three per triangle.
std::vector<int> TriangulatePolygon(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace amaius
