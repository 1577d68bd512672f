// `bubbles verify`: the exact report of a mesh file against a cell.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <map>

#include "apps/cell_options.h"
#include "apps/commands.h"
#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "io/mesh_io.h"

namespace bubbles::apps {
namespace g = bubbles::geometry;

namespace {

// Merges vertices with bit-identical positions (files of other tools often repeat them along
// texture seams) so the verifier sees one closed surface. Returns how many were merged.
int weld_identical_vertices(io::MeshData& mesh) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(mesh.positions.size());
  std::vector<g::Vec3> kept;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const g::Vec3& p = mesh.positions[v];
    const auto [it, inserted] =
        index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(kept.size()));
    if (inserted) kept.push_back(p);
    remap[v] = it->second;
  }
  const int merged = static_cast<int>(mesh.positions.size() - kept.size());
  for (g::Tri& t : mesh.triangles) {
    for (int& i : t) i = remap[i];
  }
  mesh.positions = std::move(kept);
  return merged;
}

}  // namespace

int run_verify(Args& a) {
  if (a.flag("help")) {
    std::cout << "usage: bubbles verify MESH [cell]\n\n"
                 "Exact (CGAL predicates) report of a closed triangle mesh (OFF, PLY, OBJ, STL) "
                 "against a cell's\nbounding volume: vertices outside, triangles crossing the "
                 "boundary, self-intersecting\ntriangle pairs. Exit 0 if valid, 2 if not.\n\n"
              << kCellHelp;
    return 0;
  }
  if (a.positional.size() != 1) throw InvalidInput("verify needs exactly one mesh file");
  const g::HexCell cell = cell_from(a);
  a.reject_unknown("verify");
  io::MeshData mesh = io::read_mesh(a.positional[0]);
  const int welded = weld_identical_vertices(mesh);
  const g::VerifyReport r = g::verify_surface(mesh.positions, mesh.triangles, cell);
  std::cout << a.positional[0] << ": " << mesh.positions.size() << " vertices, "
            << mesh.triangles.size() << " triangles";
  if (welded > 0) std::cout << " (" << welded << " duplicate seam vertices merged)";
  std::cout << "\n";
  {
    // Every edge of a closed surface has two triangles; say so when the mesh is open.
    std::map<std::pair<int, int>, int> edges;
    for (const g::Tri& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        ++edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
      }
    }
    int open = 0;
    for (const auto& [e, n] : edges) open += n != 2;
    if (open > 0) {
      std::cout << "warning: the mesh is not closed (" << open
                << " edges without exactly two triangles)\n";
    }
  }
  print_report(std::cout, r);
  for (int v : r.outside_vertices) std::cout << "  outside: vertex " << v << "\n";
  for (const auto& p : r.intersecting_pairs) {
    std::cout << "  intersecting: triangles " << p[0] << " and " << p[1] << "\n";
  }
  return r.valid() ? 0 : 2;
}

}  // namespace bubbles::apps
