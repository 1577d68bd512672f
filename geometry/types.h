#pragma once
#include <Eigen/Dense>
#include <array>

namespace bubbles::geometry {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Tri = std::array<int, 3>;

}  // namespace bubbles::geometry
