#pragma once
// Internal to geometry/obstacle*_cgal.cpp, not installed (cmake/install.cmake excludes it): the
// validation of an obstacle's triangles (obstacle.h lists what is refused) and the edge
// neighbours its closest-point queries use. Free of CGAL; the exact predicates are called in
// obstacle_checks_cgal.cpp. Each check throws InvalidInput "obstacle '<name>': ...".
#include <array>
#include <string>
#include <vector>

#include "geometry/types.h"

namespace bubbles::geometry::obstacle_checks {

[[noreturn]] void fail(const std::string& name, const std::string& what);
/// Not empty, every index in range, every used vertex finite.
void check_indices_and_points(const std::string& name, const std::vector<Vec3>& pos,
                              const std::vector<Tri>& tris);
/// No repeated vertex and no exactly collinear triangle.
void check_degenerate(const std::string& name, const std::vector<Vec3>& pos,
                      const std::vector<Tri>& tris);
/// Every edge used by exactly two triangles traversing it in opposite directions; returns for
/// each triangle the neighbour across edge k = (corner k, k+1).
std::vector<std::array<int, 3>> check_edges(const std::string& name, const std::vector<Tri>& tris);
/// Every vertex's triangles form a single fan (after check_edges).
void check_vertex_fans(const std::string& name, const std::vector<Tri>& tris);
/// Walls: the triangles that have an area (exactly, and a normal in floating point), in order;
/// throws when there is none.
std::vector<Tri> wall_triangles(const std::string& name, const std::vector<Vec3>& pos,
                                const std::vector<Tri>& tris);
/// Walls: the neighbour across each edge where exactly two triangles traverse it in opposite
/// directions; -1 elsewhere (the rim, a fold of three or more, or a flipped pair).
std::vector<std::array<int, 3>> wall_edges(const std::vector<Tri>& tris);

}  // namespace bubbles::geometry::obstacle_checks
