#include "geometry/topology.h"
#include "geometry/openmesh_mesh.h"

#include <memory>
#include <mutex>
#include <string>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"

namespace bubbles::geometry {
namespace {

// Control-mesh connectivity derived from the hex tables (see topology.h for the numbering).
struct ControlMesh {
  std::vector<Tri> triangles;
  std::vector<std::array<Vec2, 3>> uv;
};

int edge_mid_index(int a, int b) {
  for (int e = 0; e < 12; ++e) {
    const auto& he = kHexEdges[e];
    if ((he[0] == a && he[1] == b) || (he[0] == b && he[1] == a)) return 8 + e;
  }
  return -1;
}

ControlMesh build_control() {
  ControlMesh cm;
  // Local chart coordinates of a face: corners q0..q3, edge mids, centre.
  const Vec2 q[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int f = 0; f < 6; ++f) {
    const auto& fc = kHexFaces[f];
    const int centre = 20 + f;
    // One chart per hex face, laid out as a 3 x 2 atlas.
    const Vec2 origin((f % 3) / 3.0, (f / 3) / 2.0);
    const Vec2 size(1.0 / 3.0, 1.0 / 2.0);
    auto chart = [&](const Vec2& local) -> Vec2 {
      return origin + Vec2(local.x() * size.x(), local.y() * size.y());
    };
    const Vec2 uc = chart(Vec2(0.5, 0.5));
    for (int k = 0; k < 4; ++k) {
      const int a = fc[k], b = fc[(k + 1) % 4];
      const int m = edge_mid_index(a, b);
      const Vec2 ua = chart(q[k]), ub = chart(q[(k + 1) % 4]);
      const Vec2 um = 0.5 * (ua + ub);
      cm.triangles.push_back({centre, a, m});
      cm.uv.push_back({uc, ua, um});
      cm.triangles.push_back({centre, m, b});
      cm.uv.push_back({uc, um, ub});
    }
  }
  return cm;
}

// Home of a level edge: a control edge or the interior of a control triangle.
struct EdgeHome {
  HomeKind kind;
  int id;
};

void fill_adjacency(const TriMesh& mesh, TopologyLevel& level) {
  const int nv = static_cast<int>(mesh.n_vertices());
  level.ring_offsets.assign(nv + 1, 0);
  level.face_offsets.assign(nv + 1, 0);
  level.ring.clear();
  level.vertex_faces.clear();
  for (int v = 0; v < nv; ++v) {
    const auto vh = mesh.vertex_handle(v);
    for (auto w : mesh.vv_ccw_range(vh)) level.ring.push_back(w.idx());
    for (auto f : mesh.vf_ccw_range(vh)) level.vertex_faces.push_back(f.idx());
    level.ring_offsets[v + 1] = static_cast<int>(level.ring.size());
    level.face_offsets[v + 1] = static_cast<int>(level.vertex_faces.size());
  }
}

TriMesh mesh_of(int n_vertices, const std::vector<Tri>& triangles) {
  TriMesh mesh;
  for (int v = 0; v < n_vertices; ++v) mesh.add_vertex(TriMesh::Point(0, 0, 0));
  for (const Tri& t : triangles) {
    const auto fh =
        mesh.add_face(mesh.vertex_handle(t[0]), mesh.vertex_handle(t[1]), mesh.vertex_handle(t[2]));
    if (!fh.is_valid()) throw Error("internal: non-manifold bubble topology");
  }
  return mesh;
}

std::unique_ptr<SurfaceTopology> build_topology(int depth) {
  auto topo = std::make_unique<SurfaceTopology>();
  topo->depth = depth;
  topo->levels.resize(depth + 1);

  const ControlMesh cm = build_control();
  TopologyLevel& l0 = topo->levels[0];
  l0.n_vertices = kControlVertices;
  l0.triangles = cm.triangles;
  l0.tex_coords = cm.uv;
  l0.control_triangle.resize(kControlTriangles);
  for (int t = 0; t < kControlTriangles; ++t) l0.control_triangle[t] = t;

  // Control vertex classes.
  std::vector<VertexInfo>& info = topo->vertices;
  info.resize(vertex_count(depth));
  for (int v = 0; v < kControlVertices; ++v) {
    VertexInfo& vi = info[v];
    vi.home_kind = HomeKind::vertex;
    vi.home = static_cast<std::int16_t>(v);
    vi.birth_level = 0;
    vi.parent[0] = vi.parent[1] = -1;
    vi.hex_edge = -1;
    vi.hex_face = -1;
    if (v < 8) {
      vi.cls = VertexClass::corner;
    } else if (v < 20) {
      vi.cls = VertexClass::edge;
      vi.hex_edge = static_cast<std::int8_t>(v - 8);
    } else {
      vi.cls = VertexClass::face_centre;
      vi.hex_face = static_cast<std::int8_t>(v - 20);
    }
  }

  TriMesh mesh = mesh_of(kControlVertices, l0.triangles);
  // Level-0 edges are the control edges; each is its own home.
  std::vector<EdgeHome> edge_home;
  // For each control edge: the hex edge it lies on (-1 if inside a face) and a hex face it
  // borders.
  std::vector<int> control_edge_hex_edge, control_edge_face;

  for (int l = 0; l <= depth; ++l) {
    TopologyLevel& level = topo->levels[l];
    level.n_vertices = static_cast<int>(mesh.n_vertices());
    level.edges.resize(mesh.n_edges());
    for (auto e : mesh.edges()) {
      level.edges[e.idx()] = {e.v0().idx(), e.v1().idx()};
    }
    fill_adjacency(mesh, level);

    if (l == 0) {
      edge_home.resize(mesh.n_edges());
      control_edge_hex_edge.assign(mesh.n_edges(), -1);
      control_edge_face.assign(mesh.n_edges(), -1);
      for (auto e : mesh.edges()) {
        edge_home[e.idx()] = {HomeKind::edge, e.idx()};
        const int a = e.v0().idx(), b = e.v1().idx();
        // A control edge on the skeleton joins a corner and an edge midpoint of that hex edge.
        const int corner = a < 8 ? a : (b < 8 ? b : -1);
        const int other = a < 8 ? b : a;
        if (corner >= 0 && other >= 8 && other < 20) {
          const auto& he = kHexEdges[other - 8];
          if (he[0] == corner || he[1] == corner) control_edge_hex_edge[e.idx()] = other - 8;
        }
        const int face = e.h0().face().is_valid() ? e.h0().face().idx() / 8 : -1;
        control_edge_face[e.idx()] = face;
      }
    }
    if (l == depth) break;

    // Split: one child vertex per edge, four child triangles per triangle.
    TopologyLevel& next = topo->levels[l + 1];
    const int base = level.n_vertices;
    std::vector<EdgeHome> next_edge_home;
    for (auto e : mesh.edges()) {
      const int child = base + e.idx();
      VertexInfo& vi = info[child];
      const EdgeHome home = edge_home[e.idx()];
      vi.birth_level = static_cast<std::int8_t>(l + 1);
      vi.parent[0] = e.v0().idx();
      vi.parent[1] = e.v1().idx();
      vi.home_kind = home.kind;
      vi.home = static_cast<std::int16_t>(home.id);
      vi.hex_edge = -1;
      vi.hex_face = -1;
      if (home.kind == HomeKind::edge && control_edge_hex_edge[home.id] >= 0) {
        vi.cls = VertexClass::edge;
        vi.hex_edge = static_cast<std::int8_t>(control_edge_hex_edge[home.id]);
      } else {
        vi.cls = VertexClass::face;
        vi.hex_face = static_cast<std::int8_t>(
            home.kind == HomeKind::edge ? control_edge_face[home.id] : home.id / 8);
      }
    }
    next.triangles.reserve(4 * level.triangles.size());
    next.tex_coords.reserve(4 * level.triangles.size());
    next.control_triangle.reserve(4 * level.triangles.size());
    for (std::size_t t = 0; t < level.triangles.size(); ++t) {
      const Tri& tri = level.triangles[t];
      const auto& uv = level.tex_coords[t];
      auto mid = [&](int i, int j) {
        const auto h = mesh.find_halfedge(mesh.vertex_handle(tri[i]), mesh.vertex_handle(tri[j]));
        return base + mesh.edge_handle(h).idx();
      };
      const int ab = mid(0, 1), bc = mid(1, 2), ca = mid(2, 0);
      const Vec2 uab = 0.5 * (uv[0] + uv[1]), ubc = 0.5 * (uv[1] + uv[2]),
                 uca = 0.5 * (uv[2] + uv[0]);
      next.triangles.push_back({tri[0], ab, ca});
      next.tex_coords.push_back({uv[0], uab, uca});
      next.triangles.push_back({ab, tri[1], bc});
      next.tex_coords.push_back({uab, uv[1], ubc});
      next.triangles.push_back({ca, bc, tri[2]});
      next.tex_coords.push_back({uca, ubc, uv[2]});
      next.triangles.push_back({bc, ca, ab});
      next.tex_coords.push_back({ubc, uca, uab});
      for (int k = 0; k < 4; ++k) next.control_triangle.push_back(level.control_triangle[t]);
    }
    TriMesh next_mesh = mesh_of(base + static_cast<int>(mesh.n_edges()), next.triangles);
    // Homes of the next level's edges: an edge between two children of one control triangle
    // lies in its interior unless both ends sit on the same control edge.
    next_edge_home.resize(next_mesh.n_edges());
    for (auto e : next_mesh.edges()) {
      const int t0 = next.control_triangle[e.h0().face().idx()];
      const int t1 = next.control_triangle[e.h1().face().idx()];
      if (t0 == t1) {
        next_edge_home[e.idx()] = {HomeKind::triangle, t0};
      } else {
        // On a control edge: the one both ends belong to.
        const VertexInfo& a = info[e.v0().idx()];
        const VertexInfo& b = info[e.v1().idx()];
        int ce = -1;
        if (a.home_kind == HomeKind::edge) ce = a.home;
        if (b.home_kind == HomeKind::edge) ce = b.home;
        if (ce < 0) throw Error("internal: edge across control triangles without a home edge");
        next_edge_home[e.idx()] = {HomeKind::edge, ce};
      }
    }
    edge_home = std::move(next_edge_home);
    mesh = std::move(next_mesh);
  }
  return topo;
}

}  // namespace

const SurfaceTopology& surface_topology(int depth) {
  if (depth < 0 || depth > kMaxDepth) {
    throw InvalidInput("surface depth " + std::to_string(depth) +
                       " is out of range: depth must be " + "0.." + std::to_string(kMaxDepth) +
                       " (48 * 4^depth triangles)");
  }
  static std::once_flag flags[kMaxDepth + 1];
  static std::unique_ptr<SurfaceTopology> cache[kMaxDepth + 1];
  std::call_once(flags[depth], [depth] { cache[depth] = build_topology(depth); });
  return *cache[depth];
}

void control_positions(const std::array<Vec3, 8>& corners, Vec3* out) {
  for (int i = 0; i < 8; ++i) out[i] = corners[i];
  for (int e = 0; e < 12; ++e) {
    out[8 + e] = 0.5 * (corners[kHexEdges[e][0]] + corners[kHexEdges[e][1]]);
  }
  for (int f = 0; f < 6; ++f) {
    const auto& fc = kHexFaces[f];
    out[20 + f] = 0.25 * (corners[fc[0]] + corners[fc[1]] + corners[fc[2]] + corners[fc[3]]);
  }
}

TriMesh to_openmesh(const SurfaceTopology& topology, int level,
                    const std::vector<Vec3>& positions) {
  if (level < 0 || level > topology.depth) {
    throw InvalidInput("to_openmesh: level " + std::to_string(level) + " is not in 0.." +
                       std::to_string(topology.depth));
  }
  const TopologyLevel& lv = topology.levels[level];
  if (static_cast<int>(positions.size()) < lv.n_vertices) {
    throw InvalidInput("to_openmesh: " + std::to_string(positions.size()) +
                       " positions given, level needs " + std::to_string(lv.n_vertices));
  }
  TriMesh mesh;
  mesh.request_halfedge_texcoords2D();
  mesh.request_vertex_normals();
  mesh.request_face_normals();
  OpenMesh::VPropHandleT<int> cls;
  mesh.add_property(cls, kVertexClassProperty);
  mesh.property(cls).set_persistent(true);
  for (int v = 0; v < lv.n_vertices; ++v) {
    const Vec3& p = positions[v];
    const auto vh = mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
    mesh.property(cls, vh) = static_cast<int>(topology.vertices[v].cls);
  }
  for (std::size_t t = 0; t < lv.triangles.size(); ++t) {
    const Tri& tri = lv.triangles[t];
    const auto fh = mesh.add_face(mesh.vertex_handle(tri[0]), mesh.vertex_handle(tri[1]),
                                  mesh.vertex_handle(tri[2]));
    // Halfedge texture coordinates: the halfedge pointing to a corner carries its uv.
    for (auto h : mesh.fh_range(fh)) {
      const int to = h.to().idx();
      for (int k = 0; k < 3; ++k) {
        if (tri[k] == to) {
          const Vec2& uv = lv.tex_coords[t][k];
          mesh.set_texcoord2D(h, TriMesh::TexCoord2D(uv.x(), uv.y()));
        }
      }
    }
  }
  mesh.update_normals();
  return mesh;
}

}  // namespace bubbles::geometry
