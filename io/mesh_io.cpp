// Mesh export and import through OpenMesh IO.
//
// GCC 12 at -O2/-O3 reports -Wmaybe-uninitialized inside OpenMesh's property containers
// (OpenMesh::VectorT's default constructor leaves its components uninitialised on purpose);
// the warning is a false positive for this code and is silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// clang-format off
// MeshIO.hh must come before the other OpenMesh headers so that OpenMesh's reader and writer
// modules register in this translation unit.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
// clang-format on

#include "io/mesh_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <string_view>
#include <tuple>

#include "geometry/exceptions.h"
#include "io/atomic_file.h"

// What the files hold (OpenMesh 9.0 writers; see also docs):
//  - Positions and normals are written as 32-bit floats by both the OFF and the PLY writer,
//    ASCII and binary alike (OpenMesh 9.0 has no double output), so a round trip is exact to
//    float precision only. ASCII uses 9 significant digits, which round-trips every float.
//  - Colours: uchar RGB per vertex ("red green blue" in PLY, three integers in OFF).
//  - Texture coordinates: neither writer supports per-corner (per-halfedge / PLY face
//    "texcoord" list) coordinates, only per-vertex ones (PLY "s t", the names MeshLab reads;
//    OFF "ST" prefix). The bubble atlas has one chart per hex face, so vertices on the hex
//    skeleton carry several coordinates. With tex_coords on, such vertices are therefore
//    written once per distinct coordinate ("split along the chart seams"): the file has more
//    vertices than the topology and is open along the seams (positions, normals and colours of
//    the copies are identical). With tex_coords off the file is watertight and indexed
//    exactly like the topology.

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

// OpenMesh's reader and writer singletons keep per-call state in mutable members, so calls into
// OpenMesh IO are serialised.
std::mutex& openmesh_io_mutex() {
  static std::mutex m;
  return m;
}

// Points and normals in double like geometry::TriMesh; no halfedge attributes needed here.
struct WriteTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using TexCoord2D = OpenMesh::Vec2d;
  VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Color |
                   OpenMesh::Attributes::TexCoord2D);
  FaceAttributes(OpenMesh::Attributes::Normal);
};
using WriteMesh = OpenMesh::TriMesh_ArrayKernelT<WriteTraits>;

// Reading uses a polygon mesh so that non-triangle faces can be reported instead of being
// silently triangulated.
struct ReadTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  // Float colours: OpenMesh's conversion of float colours to unsigned char (color_cast) is
  // undefined for values outside [0, 1], which OFF files may hold (found by the fuzz_off target);
  // read_mesh checks and clamps them itself.
  using Color = OpenMesh::Vec3f;
  VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Color);
  FaceAttributes(OpenMesh::Attributes::Normal);
};
// OpenMesh's readers reserve the element counts of a file's header before reading the elements
// (its OFF reader: 40 million vertices for the 12-byte file "OFF\n40403939", 3.9 GB; found by
// the fuzz_off target). OpenMesh::IO::ImporterT calls the mesh type's reserve(), so this one
// checks the counts against the file's size first: every vertex takes at least 3 bytes (binary
// PLY with uchar x y z) and every face at least 4 (a binary PLY triangle with uchar indices).
struct ReadMesh : OpenMesh::PolyMesh_ArrayKernelT<ReadTraits> {
  std::string path;
  std::uint64_t file_size = 0;
  void reserve(std::size_t n_vertices, std::size_t n_edges, std::size_t n_faces) {
    const auto nv = static_cast<std::uint64_t>(n_vertices);
    const auto nf = static_cast<std::uint64_t>(n_faces);
    if (nv > file_size / 3 || nf > file_size / 4 || 3 * nv + 4 * nf > file_size) {
      throw IoError("cannot read '" + path + "': its header gives " + std::to_string(nv) +
                    " vertices and " + std::to_string(nf) + " faces, more than its " +
                    std::to_string(file_size) + " bytes can hold");
    }
    OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>::reserve(n_vertices, n_edges, n_faces);
  }
  // OpenMesh's OBJ reader sets normals (and colours) of vertices that a face names but the
  // file never defined, past the end of the property arrays (an assertion in debug builds, a
  // heap overflow otherwise; found by the fuzz_obj target). ImporterT calls these.
  using OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>::set_normal;
  using OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>::set_color;
  void set_normal(OpenMesh::VertexHandle v, const Normal& n) {
    check_vertex(v, "normal");
    OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>::set_normal(v, n);
  }
  void set_color(OpenMesh::VertexHandle v, const Color& c) {
    check_vertex(v, "colour");
    OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>::set_color(v, c);
  }
  // OpenMesh's importer gives a face that it cannot attach (a non-manifold edge or vertex) its
  // own copies of its vertices, so an obstacle would look open instead of non-manifold. These two
  // (ImporterT calls them) record each copy's original, and read_mesh maps the copies back.
  using Base = OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>;
  using Base::add_face;
  using Base::add_vertex;
  std::vector<std::pair<int, int>> copies;  // (copy, original)
  std::vector<OpenMesh::VertexHandle> unattached;
  std::size_t next_copy = 0;
  OpenMesh::FaceHandle add_face(const std::vector<OpenMesh::VertexHandle>& vs) {
    const OpenMesh::FaceHandle f = Base::add_face(vs);
    if (!f.is_valid()) {
      unattached = vs;
      next_copy = 0;
    }
    return f;
  }
  OpenMesh::VertexHandle add_vertex(const Point& p) {
    const OpenMesh::VertexHandle v = Base::add_vertex(p);
    if (next_copy < unattached.size()) copies.emplace_back(v.idx(), unattached[next_copy++].idx());
    return v;
  }
  void check_vertex(OpenMesh::VertexHandle v, const char* what) const {
    if (!v.is_valid() || static_cast<std::size_t>(v.idx()) >= n_vertices()) {
      throw IoError("cannot read '" + path + "': a " + what + " is given to vertex " +
                    std::to_string(v.idx()) + " of " + std::to_string(n_vertices()));
    }
  }
};

std::string quoted(const std::string& path) {
  return "'" + path + "'";
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Extension of a file to write: "off" or "ply", else IoError.
std::string write_format(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "off" && ext != "ply") {
    throw IoError("cannot write " + quoted(path) + ": unknown extension '" +
                  fs::path(path).extension().string() + "' (expected .off or .ply)");
  }
  return ext;
}

OpenMesh::Vec3uc to_uchar(const Vec3& c) {
  auto q = [](double x) {
    return static_cast<unsigned char>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0));
  };
  return OpenMesh::Vec3uc(q(c.x()), q(c.y()), q(c.z()));
}

void check_inputs(const char* fn, const std::vector<Vec3>& positions,
                  const std::vector<Tri>& triangles, const ExportOptions& options) {
  const int n = static_cast<int>(positions.size());
  for (int v = 0; v < n; ++v) {
    if (!positions[v].allFinite()) {
      throw InvalidInput(std::string(fn) + ": position " + std::to_string(v) + " is not finite");
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Tri& tri = triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= n) {
        throw InvalidInput(std::string(fn) + ": triangle " + std::to_string(t) +
                           " refers to vertex " + std::to_string(tri[k]) + " of " +
                           std::to_string(n));
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      throw InvalidInput(std::string(fn) + ": triangle " + std::to_string(t) + " repeats a vertex");
    }
  }
  if (!options.scalar.empty()) {
    if (options.scalar.size() != positions.size()) {
      throw InvalidInput(std::string(fn) + ": " + std::to_string(options.scalar.size()) +
                         " scalars given for " + std::to_string(n) + " vertices");
    }
    if (!(options.scalar_max > options.scalar_min)) {
      throw InvalidInput(std::string(fn) + ": scalar_max (" + std::to_string(options.scalar_max) +
                         ") must exceed scalar_min (" + std::to_string(options.scalar_min) + ")");
    }
    for (std::size_t v = 0; v < options.scalar.size(); ++v) {
      if (std::isnan(options.scalar[v])) {
        throw InvalidInput(std::string(fn) + ": scalar " + std::to_string(v) + " is NaN");
      }
    }
    colour_map(0.0, options.colour_map);  // rejects an unknown map name up front
  }
}

// Builds the mesh to write: positions, triangles, vertex normals, colours from the scalar and,
// if `corner_uv` is given, per-vertex texture coordinates (vertices split along uv seams).
// Triangles that OpenMesh rejects as non-manifold get their own copies of their vertices
// (appended after the given ones), as OpenMesh's readers do. If `origin_out` is given, it
// receives for every vertex of the result the index of the given position it copies.
WriteMesh build_mesh(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles,
                     const std::vector<std::array<Vec2, 3>>* corner_uv,
                     const ExportOptions& options, std::vector<int>* origin_out = nullptr) {
  WriteMesh welded;
  welded.reserve(positions.size(), 3 * triangles.size() / 2, triangles.size());
  for (const Vec3& p : positions) welded.add_vertex(WriteMesh::Point(p.x(), p.y(), p.z()));
  // Corner c of welded triangle t is vertex corner_vertex[3t+c] (differs from the input only
  // for the duplicated non-manifold triangles).
  std::vector<int> corner_vertex;
  corner_vertex.reserve(3 * triangles.size());
  for (const Tri& t : triangles) {
    std::array<WriteMesh::VertexHandle, 3> vh;
    for (int k = 0; k < 3; ++k) vh[k] = welded.vertex_handle(t[k]);
    if (!welded.add_face(vh[0], vh[1], vh[2]).is_valid()) {
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = positions[t[k]];
        vh[k] = welded.add_vertex(WriteMesh::Point(p.x(), p.y(), p.z()));
      }
      welded.add_face(vh[0], vh[1], vh[2]);
    }
    for (int k = 0; k < 3; ++k) corner_vertex.push_back(vh[k].idx());
  }
  welded.update_normals();
  // Colours per welded vertex (duplicates take the colour of their original).
  std::vector<int> origin(welded.n_vertices());
  for (int v = 0; v < static_cast<int>(positions.size()); ++v) origin[v] = v;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) origin[corner_vertex[3 * t + k]] = triangles[t][k];
  }
  if (!options.scalar.empty()) {
    const double range = options.scalar_max - options.scalar_min;
    for (auto v : welded.vertices()) {
      const double s = options.scalar[origin[v.idx()]];
      welded.set_color(v,
                       to_uchar(colour_map((s - options.scalar_min) / range, options.colour_map)));
    }
  }
  if (corner_uv == nullptr) {
    if (origin_out != nullptr) *origin_out = origin;
    return welded;
  }

  // Per-vertex texture coordinates: one output vertex per distinct (vertex, uv).
  const int nv = static_cast<int>(welded.n_vertices());
  std::vector<int> first_uv(nv, -1);  // corner index whose uv the vertex took first
  bool unique = true;
  for (std::size_t c = 0; c < corner_vertex.size(); ++c) {
    int& f = first_uv[corner_vertex[c]];
    const Vec2& uv = (*corner_uv)[c / 3][c % 3];
    if (f < 0) {
      f = static_cast<int>(c);
    } else if ((*corner_uv)[f / 3][f % 3] != uv) {
      unique = false;
    }
  }
  if (unique) {
    for (int v = 0; v < nv; ++v) {
      const int c = first_uv[v];
      const Vec2 uv = c < 0 ? Vec2(0, 0) : (*corner_uv)[c / 3][c % 3];
      welded.set_texcoord2D(welded.vertex_handle(v), WriteMesh::TexCoord2D(uv.x(), uv.y()));
    }
    if (origin_out != nullptr) *origin_out = origin;
    return welded;
  }
  WriteMesh split;
  split.reserve(nv + nv / 4, 3 * triangles.size() / 2, triangles.size());
  std::map<std::tuple<int, double, double>, int> index;
  std::vector<int> split_origin;  // given position each split vertex copies
  split_origin.reserve(nv + nv / 4);
  const auto copy_vertex = [&](int v, const Vec2& uv) {
    const auto src = welded.vertex_handle(v);
    const auto dst = split.add_vertex(welded.point(src));
    split_origin.push_back(origin[v]);
    split.set_normal(dst, welded.normal(src));
    split.set_color(dst, welded.color(src));
    split.set_texcoord2D(dst, WriteMesh::TexCoord2D(uv.x(), uv.y()));
    return dst;
  };
  // Keep the vertex order of the welded mesh for the first copy of each vertex (so the first
  // V vertices of the file are, in order, the topology's vertices); seam copies are appended.
  for (int v = 0; v < nv; ++v) {
    const int c = first_uv[v];
    const Vec2 uv = c < 0 ? Vec2(0, 0) : (*corner_uv)[c / 3][c % 3];
    const auto dst = copy_vertex(v, uv);
    index.emplace(std::make_tuple(v, uv.x(), uv.y()), dst.idx());
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    std::array<WriteMesh::VertexHandle, 3> vh;
    for (int k = 0; k < 3; ++k) {
      const int v = corner_vertex[3 * t + k];
      const Vec2& uv = (*corner_uv)[t][k];
      const auto key = std::make_tuple(v, uv.x(), uv.y());
      auto it = index.find(key);
      if (it == index.end()) it = index.emplace(key, copy_vertex(v, uv).idx()).first;
      vh[k] = split.vertex_handle(it->second);
    }
    if (!split.add_face(vh[0], vh[1], vh[2]).is_valid()) {
      for (int k = 0; k < 3; ++k) {
        const auto src = vh[k];
        vh[k] = split.add_vertex(split.point(src));
        split_origin.push_back(split_origin[src.idx()]);
        split.set_normal(vh[k], split.normal(src));
        split.set_color(vh[k], split.color(src));
        split.set_texcoord2D(vh[k], split.texcoord2D(src));
      }
      split.add_face(vh[0], vh[1], vh[2]);
    }
  }
  if (origin_out != nullptr) *origin_out = std::move(split_origin);
  return split;
}

// Removes the temporary file unless released.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!path_.empty()) std::remove(path_.c_str());
  }
  const std::string& path() const { return path_; }
  void release() { path_.clear(); }

 private:
  std::string path_;
};

// Writes `mesh` to `path` atomically in the format of its extension.
// With `custom`, the mesh's persistent vertex properties are written too (PLY only).
void write_atomic(const std::string& path, const std::string& format, const WriteMesh& mesh,
                  bool normals, bool colours, bool tex_coords, bool binary, bool custom = false) {
  const fs::path parent = fs::path(path).parent_path();
  const fs::path dir = parent.empty() ? fs::path(".") : parent;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw IoError("cannot write " + quoted(path) + ": directory " + quoted(dir.string()) +
                  " does not exist");
  }
  if (fs::is_directory(path, ec)) {
    throw IoError("cannot write " + quoted(path) + ": it is a directory");
  }

  OpenMesh::IO::Options opt;
  if (normals) opt += OpenMesh::IO::Options::VertexNormal;
  if (colours) opt += OpenMesh::IO::Options::VertexColor;
  if (tex_coords) {
    opt += OpenMesh::IO::Options::VertexTexCoord;
    if (format == "ply") opt += OpenMesh::IO::Options::TexCoordST;  // MeshLab reads s/t
  }
  if (binary && format == "ply") opt += OpenMesh::IO::Options::Binary;
  if (custom && format == "ply") opt += OpenMesh::IO::Options::Custom;

  TempFile temp(temporary_name_for(path));
  {
    std::ofstream out(temp.path(), std::ios::out | std::ios::binary | std::ios::trunc);
    if (!out) {
      throw IoError("cannot write " + quoted(path) + ": cannot create temporary file " +
                    quoted(temp.path()) + ": " + std::strerror(errno));
    }
    // 9 significant digits reproduce every float (the writers output floats).
    bool written = false;
    {
      const std::lock_guard<std::mutex> lock(openmesh_io_mutex());
      written = OpenMesh::IO::write_mesh(mesh, out, format, opt, 9);
    }
    if (!written) {
      throw IoError("cannot write " + quoted(path) + ": the OpenMesh " + format + " writer failed");
    }
    out.flush();
    if (!out) {
      throw IoError("cannot write " + quoted(path) + ": write error on " + quoted(temp.path()) +
                    ": " + std::strerror(errno));
    }
    out.close();
    if (out.fail()) {
      throw IoError("cannot write " + quoted(path) + ": closing " + quoted(temp.path()) +
                    " failed: " + std::strerror(errno));
    }
  }
  if (std::rename(temp.path().c_str(), path.c_str()) != 0) {
    throw IoError("cannot write " + quoted(path) + ": renaming " + quoted(temp.path()) +
                  " failed: " + std::strerror(errno));
  }
  temp.release();
}

// Piecewise-linear colour tables: stops (t, r, g, b) with increasing t from 0 to 1.
using Stop = std::array<double, 4>;
// viridis (matplotlib / R) at t = 0, 1/8, ..., 1 plus t = 240/255 for the dip of blue.
constexpr std::array<Stop, 10> kViridis = {{{0.0, 0.267004, 0.004874, 0.329415},
                                            {0.125, 0.278431, 0.176471, 0.482353},
                                            {0.25, 0.229739, 0.322361, 0.545706},
                                            {0.375, 0.172719, 0.448791, 0.557885},
                                            {0.5, 0.127568, 0.566949, 0.550556},
                                            {0.625, 0.157851, 0.683765, 0.501686},
                                            {0.75, 0.369214, 0.788888, 0.382914},
                                            {0.875, 0.678489, 0.863742, 0.189503},
                                            {240.0 / 255.0, 0.845561, 0.887322, 0.099702},
                                            {1.0, 0.993248, 0.906157, 0.143936}}};
// Moreland's diverging cool-warm map (matplotlib's coolwarm) at t = 0, 1/8, ..., 1.
constexpr std::array<Stop, 9> kCoolwarm = {{{0.0, 0.229806, 0.298718, 0.753683},
                                            {0.125, 0.383013, 0.509419, 0.917388},
                                            {0.25, 0.552953, 0.688929, 0.995376},
                                            {0.375, 0.722193, 0.813953, 0.976575},
                                            {0.5, 0.865395, 0.865410, 0.865396},
                                            {0.625, 0.958853, 0.769768, 0.678008},
                                            {0.75, 0.958003, 0.602842, 0.481776},
                                            {0.875, 0.869187, 0.378313, 0.300267},
                                            {1.0, 0.705673, 0.015556, 0.150233}}};

template <std::size_t N>
Vec3 lookup(const std::array<Stop, N>& table, double t) {
  std::size_t i = 0;
  while (i + 2 < N && t > table[i + 1][0]) ++i;
  const Stop& a = table[i];
  const Stop& b = table[i + 1];
  const double w = (t - a[0]) / (b[0] - a[0]);
  return Vec3((1 - w) * a[1] + w * b[1], (1 - w) * a[2] + w * b[2], (1 - w) * a[3] + w * b[3]);
}

}  // namespace

Vec3 colour_map(double t, const std::string& name) {
  if (std::isnan(t)) throw InvalidInput("colour_map: t is NaN");
  t = std::clamp(t, 0.0, 1.0);
  if (name == "viridis") return lookup(kViridis, t);
  if (name == "coolwarm") return lookup(kCoolwarm, t);
  if (name == "grey" || name == "gray") return Vec3(t, t, t);
  throw InvalidInput("colour_map: unknown colour map '" + name +
                     "' (expected viridis, coolwarm or grey)");
}

void write_surface(const std::string& path, const geometry::SurfaceTopology& topology,
                   const std::vector<Vec3>& positions, const ExportOptions& options) {
  const std::string format = write_format(path);
  const geometry::TopologyLevel* level = nullptr;
  for (const auto& l : topology.levels) {
    if (l.n_vertices == static_cast<int>(positions.size())) level = &l;
  }
  if (level == nullptr) {
    std::string counts;
    for (const auto& l : topology.levels) {
      counts += (counts.empty() ? "" : ", ") + std::to_string(l.n_vertices);
    }
    throw InvalidInput("write_surface " + quoted(path) + ": " + std::to_string(positions.size()) +
                       " positions match no level of the depth-" + std::to_string(topology.depth) +
                       " topology (" + counts + " vertices)");
  }
  check_inputs("write_surface", positions, level->triangles, options);
  const WriteMesh mesh = build_mesh(positions, level->triangles,
                                    options.tex_coords ? &level->tex_coords : nullptr, options);
  write_atomic(path, format, mesh, options.normals, !options.scalar.empty(), options.tex_coords,
               options.binary);
}

void write_mesh(const std::string& path, const std::vector<Vec3>& positions,
                const std::vector<Tri>& triangles, const ExportOptions& options) {
  const std::string format = write_format(path);
  check_inputs("write_mesh", positions, triangles, options);
  const WriteMesh mesh = build_mesh(positions, triangles, nullptr, options);
  write_atomic(path, format, mesh, options.normals, !options.scalar.empty(), false, options.binary);
}

// The bubble id and scalars are OpenMesh persistent vertex properties: OpenMesh 9's PLY writer
// writes every persistent vertex property of a supported type after the standard ones when
// Options::Custom is set, ASCII and binary alike (int -> "int", float -> "float"; PLY has no
// 64-bit integers, hence int32 ids), and its reader reads them back by name, so no PLY code of
// our own is needed.
void write_bubbles(const std::string& path, const geometry::SurfaceTopology& topology,
                   const BubbleMeshes& bubbles, const ExportOptions& options) {
  const std::string format = write_format(path);
  const std::string fn = "write_bubbles " + quoted(path);
  const std::size_t nb = bubbles.positions.size();
  if (bubbles.ids.size() != nb) {
    throw InvalidInput(fn + ": " + std::to_string(bubbles.ids.size()) + " ids for " +
                       std::to_string(nb) + " bubbles");
  }
  if (!options.scalar.empty()) {
    throw InvalidInput(fn + ": options.scalar must be empty (colour by a bubble scalar instead)");
  }
  static const char* const kReserved[] = {"x",   "y",     "z",    "nx", "ny", "nz",
                                          "red", "green", "blue", "s",  "t",  "bubble_id"};
  const BubbleScalar* colour = nullptr;
  for (std::size_t k = 0; k < bubbles.scalars.size(); ++k) {
    const BubbleScalar& sc = bubbles.scalars[k];
    const std::string what = fn + ": scalar '" + sc.name + "'";
    bool valid = !sc.name.empty() && !std::isdigit(static_cast<unsigned char>(sc.name[0]));
    for (char c : sc.name)
      valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!valid) throw InvalidInput(what + " is not a valid PLY property name");
    for (const char* r : kReserved) {
      if (sc.name == r) throw InvalidInput(what + " clashes with a standard PLY property");
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (bubbles.scalars[j].name == sc.name) throw InvalidInput(what + " is given twice");
    }
    if (sc.values.size() != nb) {
      throw InvalidInput(what + " has " + std::to_string(sc.values.size()) + " values for " +
                         std::to_string(nb) + " bubbles");
    }
    if (sc.name == bubbles.colour_by) colour = &sc;
  }
  if (!bubbles.colour_by.empty() && colour == nullptr) {
    throw InvalidInput(fn + ": colour_by '" + bubbles.colour_by + "' names no scalar");
  }
  // One mesh of all bubbles; vertex_bubble maps a concatenated vertex to its bubble.
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  std::vector<std::array<Vec2, 3>> corner_uv;
  std::vector<int> vertex_bubble;
  ExportOptions opts = options;
  for (std::size_t b = 0; b < nb; ++b) {
    const std::vector<Vec3>* p = bubbles.positions[b];
    if (p == nullptr)
      throw InvalidInput(fn + ": positions of bubble " + std::to_string(b) + " are null");
    if (bubbles.ids[b] < std::numeric_limits<std::int32_t>::min() ||
        bubbles.ids[b] > std::numeric_limits<std::int32_t>::max()) {
      throw InvalidInput(fn + ": id " + std::to_string(bubbles.ids[b]) + " of bubble " +
                         std::to_string(b) + " does not fit the PLY int bubble_id");
    }
    const geometry::TopologyLevel* level = nullptr;
    for (const auto& l : topology.levels) {
      if (static_cast<std::size_t>(l.n_vertices) == p->size()) level = &l;
    }
    if (level == nullptr) {
      throw InvalidInput(fn + ": bubble " + std::to_string(b) + " has " +
                         std::to_string(p->size()) +
                         " positions, which match no level of the depth-" +
                         std::to_string(topology.depth) + " topology");
    }
    const int offset = static_cast<int>(positions.size());
    positions.insert(positions.end(), p->begin(), p->end());
    vertex_bubble.insert(vertex_bubble.end(), p->size(), static_cast<int>(b));
    for (const Tri& t : level->triangles) {
      triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    }
    if (options.tex_coords) {
      corner_uv.insert(corner_uv.end(), level->tex_coords.begin(), level->tex_coords.end());
    }
    if (colour != nullptr) opts.scalar.insert(opts.scalar.end(), p->size(), colour->values[b]);
  }
  check_inputs("write_bubbles", positions, triangles, opts);
  std::vector<int> origin;
  WriteMesh mesh =
      build_mesh(positions, triangles, options.tex_coords ? &corner_uv : nullptr, opts, &origin);

  OpenMesh::VPropHandleT<int> id_prop;
  mesh.add_property(id_prop, "bubble_id");
  mesh.property(id_prop).set_persistent(true);
  std::vector<OpenMesh::VPropHandleT<float>> scalar_props(bubbles.scalars.size());
  for (std::size_t k = 0; k < scalar_props.size(); ++k) {
    mesh.add_property(scalar_props[k], bubbles.scalars[k].name);
    mesh.property(scalar_props[k]).set_persistent(true);
  }
  for (auto v : mesh.vertices()) {
    const int b = vertex_bubble[origin[v.idx()]];
    mesh.property(id_prop, v) = static_cast<int>(bubbles.ids[b]);
    for (std::size_t k = 0; k < scalar_props.size(); ++k) {
      mesh.property(scalar_props[k], v) = static_cast<float>(bubbles.scalars[k].values[b]);
    }
  }
  write_atomic(path, format, mesh, options.normals, colour != nullptr, options.tex_coords,
               options.binary, /*custom=*/true);
}

namespace {

// Debian's OpenMesh readers trust their input: found by the fuzz_{off,ply,obj} targets, its PLY
// reader loops forever on a malformed header (and crashes on a property before any element), its
// OFF reader reads a face of 1888832103 vertices at the end of the file forever, and its OBJ reader
// aborts (an assertion) on a face without valid vertices and indexes past its arrays for references
// to undefined vertices, normals or texture coordinates. So the text these readers rely on is
// checked here first, line by line, with a message naming the file, line and what is wrong. Only
// what read_mesh accepts anyway is let through (triangles; OFF positions in 3D).
using Tokens = std::vector<std::string_view>;

Tokens split_tokens(std::string_view line) {
  Tokens t;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) t.push_back(line.substr(b, i - b));
  }
  return t;
}

bool to_int(std::string_view s, long long& v) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

class LineChecker {
 public:
  LineChecker(const std::string& path, const std::string& text) : path_(path), text_(text) {}
  // The next line's tokens; false at the end of the text.
  bool next(Tokens& t) {
    if (pos_ >= text_.size()) return false;
    std::size_t e = text_.find('\n', pos_);
    if (e == std::string::npos) e = text_.size();
    last_ = std::string_view(text_).substr(pos_, e - pos_);
    t = split_tokens(last_);
    pos_ = e + 1;
    ++line_;
    return true;
  }
  // The next line that is neither empty nor a '#' comment.
  bool next_content(Tokens& t) {
    while (next(t)) {
      if (!t.empty() && t[0][0] != '#') return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw IoError("cannot read " + quoted(path_) + ": line " + std::to_string(line_) + ": " + what);
  }
  std::size_t size() const { return text_.size(); }
  // The offset of the next line (the text's size after the last line).
  std::size_t position() const { return std::min(pos_, text_.size()); }
  std::size_t line() const { return line_; }            // the number of the last line read
  std::string_view last_line() const { return last_; }  // the text of the last line read

 private:
  const std::string& path_;
  const std::string& text_;
  std::size_t pos_ = 0, line_ = 0;
  std::string_view last_;
};

struct PlyProperty {
  bool list = false;
  std::string_view count_type, type;  // count_type only for lists
  std::string_view name;
};
struct PlyElement {
  std::string_view name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  bool ascii = false;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0, body_line = 0;  // where the data starts
};

PlyHeader check_ply_header(const std::string& path, const std::string& text) {
  static const std::set<std::string_view> kTypes = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  LineChecker in(path, text);
  Tokens t;
  PlyHeader header;
  if (!in.next(t) || t.size() != 1 || t[0] != "ply") in.fail("not a PLY file (no 'ply' line)");
  while (in.next(t)) {
    if (t.empty()) continue;
    const std::string_view k = t[0];
    long long n = 0;
    if (k == "end_header") {
      header.body_offset = in.position();
      header.body_line = in.line();
      return header;
    }
    if (k == "comment" || k == "obj_info") continue;
    if (k == "format") {
      if (t.size() != 3 || t[2] != "1.0" ||
          (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian")) {
        in.fail("bad PLY format line");
      }
      header.ascii = t[1] == "ascii";
    } else if (k == "element") {
      // Every element takes at least one byte of the file.
      if (t.size() != 3 || !to_int(t[2], n) || n < 0 || static_cast<std::uint64_t>(n) > in.size()) {
        in.fail("bad PLY element line (or a count that the file's size cannot hold)");
      }
      header.elements.push_back(PlyElement{t[1], n, {}});
    } else if (k == "property") {
      if (header.elements.empty()) in.fail("a PLY property line before any element line");
      const bool list = t.size() == 5 && t[1] == "list" && kTypes.count(t[2]) && kTypes.count(t[3]);
      if (!list && !(t.size() == 3 && kTypes.count(t[1]))) in.fail("bad PLY property line");
      header.elements.back().properties.push_back(list ? PlyProperty{true, t[2], t[3], t[4]}
                                                       : PlyProperty{false, {}, t[1], t[2]});
    } else {
      in.fail("unknown PLY header keyword '" + std::string(k.substr(0, 40)) + "'");
    }
  }
  in.fail("the PLY header has no 'end_header' line");
}

// The range of a PLY integer type; false for the floating-point types.
bool ply_integer_range(std::string_view type, long long& lo, long long& hi) {
  struct Range {
    std::string_view a, b;
    long long lo, hi;
  };
  static constexpr Range kRanges[] = {{"char", "int8", -128, 127},
                                      {"uchar", "uint8", 0, 255},
                                      {"short", "int16", -32768, 32767},
                                      {"ushort", "uint16", 0, 65535},
                                      {"int", "int32", -2147483648LL, 2147483647LL},
                                      {"uint", "uint32", 0, 4294967295LL}};
  for (const Range& r : kRanges) {
    if (type == r.a || type == r.b) {
      lo = r.lo;
      hi = r.hi;
      return true;
    }
  }
  return false;
}

// A cursor over whitespace-separated tokens, the way operator>> reads them (newlines are blanks),
// that knows its line for messages.
class TextTokens {
 public:
  TextTokens(const std::string& path, const std::string& text, std::size_t pos, std::size_t line)
      : path_(path), text_(text), pos_(pos), line_(line) {}
  bool token(std::string_view& t) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t b = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    t = std::string_view(text_).substr(b, pos_ - b);
    return !t.empty();
  }
  // True when only blanks are left on the current line (then skipped).
  bool line_is_done() {
    std::size_t p = pos_;
    while (p < text_.size() && text_[p] != '\n') {
      if (!std::isspace(static_cast<unsigned char>(text_[p]))) return false;
      ++p;
    }
    rest_of_line();
    return true;
  }
  void rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw IoError("cannot read " + quoted(path_) + ": line " + std::to_string(line_) + ": " + what);
  }

 private:
  const std::string& path_;
  const std::string& text_;
  std::size_t pos_, line_;
};

// OpenMesh's ASCII PLY reader reads its numbers with operator>> and never checks the stream: a
// list count that overflows its type (fuzz finding 11, a 130-digit face count) makes it read
// forever, and a token that is not a number silently zeroes the rest of the mesh. So the body is
// checked first, token by token against the header: every number parses as its type and lies in
// its range, faces are triangles of vertex indices that exist, and nothing is missing.
void check_ply_ascii_body(const std::string& path, const std::string& text,
                          const PlyHeader& header) {
  TextTokens tok(path, text, header.body_offset, header.body_line + 1);
  const auto fail = [&](const std::string& what) { tok.fail(what); };
  const auto next_token = [&](std::string_view& token) { return tok.token(token); };
  long long n_vertices = 0;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex") n_vertices = e.count;
  }
  std::string_view token;
  for (const PlyElement& e : header.elements) {
    const std::string where = "PLY " + std::string(e.name.substr(0, 40)) + " ";
    const auto read_number = [&](std::string_view type, long long index, long long& as_int,
                                 bool position = false) {
      if (!next_token(token)) {
        fail("truncated: " + std::to_string(e.count) + " " + std::string(e.name.substr(0, 40)) +
             " entries expected, the file ends in entry " + std::to_string(index));
      }
      long long lo = 0, hi = 0;
      if (ply_integer_range(type, lo, hi)) {
        if (!to_int(token, as_int) || as_int < lo || as_int > hi) {
          fail(where + std::to_string(index) + ": '" + std::string(token.substr(0, 40)) +
               "' is not a " + std::string(type) + " (an integer in [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "])");
        }
        return;
      }
      double x = 0;
      std::string_view s = token;
      if (!s.empty() && s[0] == '+') s.remove_prefix(1);
      const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
      // Positions must be finite; other floats (a bubble's relative volume, say) may be NaN or
      // infinite, as write_bubbles writes them.
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || (position && !std::isfinite(x))) {
        fail(where + std::to_string(index) + ": '" + std::string(token.substr(0, 40)) +
             "' is not a " + (position ? "finite " : "") + std::string(type));
      }
    };
    for (long long i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        long long value = 0;
        if (!p.list) {
          const bool position =
              e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z");
          read_number(p.type, i, value, position);
          continue;
        }
        long long count = 0;
        read_number(p.count_type, i, count);
        const bool face_indices =
            e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (face_indices && count != 3) {
          fail("face " + std::to_string(i) + " has " + std::to_string(count) +
               " vertices; only triangle meshes are supported");
        }
        if (count < 0) fail(where + std::to_string(i) + ": a negative list length");
        for (long long c = 0; c < count; ++c) {
          read_number(p.type, i, value);
          if (face_indices && (value < 0 || value >= n_vertices)) {
            fail("face " + std::to_string(i) + " has vertex index " + std::to_string(value) +
                 ", not one of the " + std::to_string(n_vertices) + " vertices");
          }
        }
      }
    }
  }
}

void check_ply(const std::string& path, const std::string& text) {
  const PlyHeader header = check_ply_header(path, text);
  if (header.ascii) check_ply_ascii_body(path, text, header);
}

// OpenMesh's ASCII OFF reader takes the header line whole (anything after the keyword, such as
// counts, is ignored: "OFF 4 4 0" reads the first vertex as the counts), then reads tokens with
// operator>>: the counts, per vertex 3 coordinates (and 3 normal components for N) and the rest
// of that line, per face a vertex count and that many indices (more on the line is read as the
// next face: refused here). It knows no
// comments after the header. This check walks the text the same way, so that what it passes
// is what OpenMesh reads (fuzz finding 12: counts on the header line let a face of 7777777070
// vertices through to OpenMesh).
// Binary OFF as OpenMesh reads it (checked by writing files it reads): little-endian int32
// counts (vertices, faces, edges), float32 x y z per vertex, and per face an int32 count and that
// many int32 indices. Its face count went unchecked into a loop (fuzz finding 15: a hang), so
// every face is checked here: a triangle of existing vertices, all within the file. Binary OFF
// with normals, colours or texture coordinates is refused (layouts not verified).
void check_binary_off(const LineChecker& in, std::string_view header, const std::string& text) {
  if (header != "OFF") {
    in.fail("binary " + std::string(header) +
            " is not supported (binary OFF is read without normals, colours or texture "
            "coordinates; use ASCII OFF or PLY)");
  }
  std::size_t pos = in.position();
  // Read as OpenMesh reads them: counts unsigned, indices signed.
  const auto uint32 = [&](const char* what) {
    if (text.size() - pos < 4) in.fail(std::string("binary OFF truncated in ") + what);
    std::uint32_t u = 0;
    for (int k = 0; k < 4; ++k)
      u |= std::uint32_t(static_cast<unsigned char>(text[pos + k])) << (8 * k);
    pos += 4;
    return u;
  };
  const std::uint64_t nv = uint32("the counts"), nf = uint32("the counts");
  uint32("the counts");
  if (nv * 12 + nf * 16 > text.size() - pos) {
    in.fail("binary OFF: " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
            " triangles need more bytes than the file has");
  }
  for (std::uint64_t v = 0; v < nv; ++v) {
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t bits = uint32("the vertices");
      float x = 0;
      std::memcpy(&x, &bits, 4);
      if (!std::isfinite(x)) in.fail("binary OFF: vertex " + std::to_string(v) + " is not finite");
    }
  }
  for (std::uint64_t f = 0; f < nf; ++f) {
    const std::uint32_t n = uint32("the faces");
    if (n != 3) {
      in.fail("binary OFF: face " + std::to_string(f) + " has " + std::to_string(n) +
              " vertices; only triangle meshes are supported");
    }
    for (int c = 0; c < 3; ++c) {
      const auto idx = static_cast<std::int32_t>(uint32("the faces"));
      if (idx < 0 || static_cast<std::uint64_t>(idx) >= nv) {
        in.fail("binary OFF: face " + std::to_string(f) + " has a bad vertex index");
      }
    }
  }
}

void check_off(const std::string& path, const std::string& text) {
  LineChecker in(path, text);
  Tokens t;
  if (!in.next_content(t)) in.fail("empty OFF file");
  const std::string_view header = t[0];
  if (header.size() < 3 || header.substr(header.size() - 3) != "OFF" ||
      header.find_first_not_of("STCN", 0) != header.size() - 3) {
    in.fail("unsupported OFF header '" + std::string(header.substr(0, 40)) +
            "' (expected [ST][C][N]OFF, 3D positions)");
  }
  // OpenMesh reads binary only after exactly one blank ("NOFF  BINARY" is read as ASCII: fuzz
  // finding 14, a hang).
  const std::string_view line = in.last_line();
  const std::string_view rest = line.substr(line.find(header) + header.size());
  if (rest.substr(0, 7) == " BINARY" && split_tokens(rest.substr(7)).empty()) {
    check_binary_off(in, header, text);
    return;
  }
  if (t.size() > 1 && t[1] == "BINARY") {
    in.fail(
        "'BINARY' after the OFF header must follow it after exactly one blank, alone (OpenMesh "
        "reads anything else as ASCII)");
  }
  if (t.size() > 1) {
    in.fail("'" + std::string(t[1].substr(0, 40)) +
            "' after the OFF header: the vertex and face counts go on the next line (OpenMesh's "
            "reader ignores the rest of the header line)");
  }
  const bool normals = header.find('N') != std::string_view::npos;
  TextTokens tok(path, text, in.position(), in.line() + 1);
  std::string_view s;
  long long nv = 0, nf = 0, ne = 0;
  if (!tok.token(s) || !to_int(s, nv) || !tok.token(s) || !to_int(s, nf) || !tok.token(s) ||
      !to_int(s, ne) || nv < 0 || nf < 0) {
    tok.fail("bad OFF vertex and face counts (expected three integers: vertices faces edges)");
  }
  for (long long v = 0; v < nv; ++v) {
    for (int c = 0; c < (normals ? 6 : 3); ++c) {
      if (!tok.token(s)) tok.fail("truncated: " + std::to_string(nv) + " vertices expected");
      double x = 0;
      std::string_view n = s;
      if (!n.empty() && n[0] == '+') n.remove_prefix(1);
      const auto r = std::from_chars(n.data(), n.data() + n.size(), x);
      if (r.ec != std::errc() || r.ptr != n.data() + n.size() || !std::isfinite(x)) {
        tok.fail("vertex " + std::to_string(v) + ": '" + std::string(s.substr(0, 40)) +
                 "' is not a finite number");
      }
    }
    tok.rest_of_line();  // colours and texture coordinates: read from the line by OpenMesh
  }
  for (long long f = 0; f < nf; ++f) {
    long long n = 0, idx = 0;
    if (!tok.token(s)) tok.fail("truncated: " + std::to_string(nf) + " faces expected");
    if (!to_int(s, n)) {
      tok.fail("face " + std::to_string(f) + ": bad vertex count '" + std::string(s.substr(0, 40)) +
               "'");
    }
    if (n != 3) {
      tok.fail("face " + std::to_string(f) + " has " + std::to_string(n) +
               " vertices; only triangle meshes are supported");
    }
    for (int c = 0; c < 3; ++c) {
      if (!tok.token(s) || !to_int(s, idx) || idx < 0 || idx >= nv) {
        tok.fail("face " + std::to_string(f) + " has a bad vertex index");
      }
    }
    // OpenMesh would read anything more (a face colour) as the next face.
    if (!tok.line_is_done()) {
      tok.fail("face " + std::to_string(f) +
               ": values after its 3 vertex indices (face colours are not supported)");
    }
  }
}

void check_obj(const std::string& path, const std::string& text) {
  LineChecker in(path, text);
  Tokens t;
  long long counts[3] = {0, 0, 0};  // v, vt, vn defined so far
  while (in.next(t)) {
    if (t.empty()) continue;
    if (t[0] == "v") ++counts[0];
    if (t[0] == "vt") ++counts[1];
    if (t[0] == "vn") ++counts[2];
    if (t[0] != "f") continue;
    if (t.size() < 4) in.fail("a face with fewer than 3 vertices");
    for (std::size_t c = 1; c < t.size(); ++c) {
      // v, v/vt, v//vn or v/vt/vn; negative references count back from the last defined.
      std::string_view ref = t[c];
      for (int part = 0; part < 3 && !ref.empty(); ++part) {
        const std::size_t slash = ref.find('/');
        const std::string_view s = ref.substr(0, slash);
        long long idx = 0;
        if (!(part > 0 && s.empty())) {
          if (!to_int(s, idx) || idx == 0 || idx > counts[part] || -idx > counts[part]) {
            in.fail("face reference '" + std::string(t[c].substr(0, 40)) +
                    "' names an undefined vertex, texture coordinate or normal");
          }
        }
        if (slash == std::string_view::npos) break;
        ref.remove_prefix(slash + 1);
      }
    }
  }
}

// Reads the whole file and checks it for the OpenMesh reader of its extension.
void check_before_openmesh(const std::string& path, const std::string& ext) {
  if (ext != "ply" && ext != "off" && ext != "obj") return;
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (ext == "ply") {
    check_ply(path, text);
  } else if (ext == "off") {
    check_off(path, text);
  } else {
    check_obj(path, text);
  }
}

}  // namespace

MeshData read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "off" && ext != "ply" && ext != "obj" && ext != "stl") {
    throw IoError("cannot read " + quoted(path) + ": unknown extension '" +
                  fs::path(path).extension().string() + "' (expected .off, .ply, .obj or .stl)");
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("cannot read " + quoted(path) + ": no such file");
  if (fs::is_directory(path, ec)) {
    throw IoError("cannot read " + quoted(path) + ": it is a directory");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) {
      throw IoError("cannot read " + quoted(path) + ": " + std::strerror(errno));
    }
  }

  ReadMesh mesh;
  mesh.path = path;
  mesh.file_size = fs::file_size(path, ec);
  if (ec) throw IoError("cannot read " + quoted(path) + ": " + ec.message());
  check_before_openmesh(path, ext);
  OpenMesh::IO::Options opt =
      OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::VertexColor;
  bool read = false;
  {
    const std::lock_guard<std::mutex> lock(openmesh_io_mutex());
    read = OpenMesh::IO::read_mesh(mesh, path, opt);
  }
  if (!read) {
    throw IoError("cannot read " + quoted(path) + ": not a readable ." + ext + " mesh");
  }
  if (mesh.n_faces() == 0) {
    throw IoError("cannot read " + quoted(path) + ": the mesh has no faces");
  }
  // The file's vertex of each of OpenMesh's, and the index it gets here (copies dropped).
  const int n_read = static_cast<int>(mesh.n_vertices());
  std::vector<int> original(static_cast<std::size_t>(n_read));
  for (int v = 0; v < n_read; ++v) original[v] = v;
  for (const auto& [copy, of] : mesh.copies) original[copy] = of;
  std::vector<int> index(static_cast<std::size_t>(n_read), -1);
  int n_kept = 0;
  for (int v = 0; v < n_read; ++v) {
    if (original[v] == v) index[v] = n_kept++;
  }
  const auto kept = [&](OpenMesh::VertexHandle v) { return original[v.idx()] == v.idx(); };
  MeshData data;
  data.triangles.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    const int valence = static_cast<int>(mesh.valence(f));
    if (valence != 3) {
      throw IoError("cannot read " + quoted(path) + ": face " + std::to_string(f.idx()) + " has " +
                    std::to_string(valence) + " vertices; only triangle meshes are supported");
    }
    Tri t;
    int k = 0;
    for (auto v : mesh.fv_range(f)) t[k++] = index[original[v.idx()]];
    data.triangles.push_back(t);
  }
  data.positions.reserve(static_cast<std::size_t>(n_kept));
  for (auto v : mesh.vertices()) {
    if (!kept(v)) continue;
    const auto& p = mesh.point(v);
    data.positions.emplace_back(p[0], p[1], p[2]);
  }
  if (opt.check(OpenMesh::IO::Options::VertexColor)) {
    // OpenMesh gives [0, 1] (unsigned char colours divided by 255, float colours as written):
    // those are rounded to the 8 bits the files mostly hold, so both read alike.
    for (auto v : mesh.vertices()) {
      if (!kept(v)) continue;
      const auto& c = mesh.color(v);
      Vec3 rgb;
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(c[k])) {
          throw IoError("cannot read " + quoted(path) + ": vertex " +
                        std::to_string(index[v.idx()]) + " has a non-finite colour");
        }
        rgb[k] = std::round(std::clamp(static_cast<double>(c[k]), 0.0, 1.0) * 255.0) / 255.0;
      }
      data.colours.push_back(rgb);
    }
  }
  if (opt.check(OpenMesh::IO::Options::VertexNormal)) {
    for (auto v : mesh.vertices()) {
      if (!kept(v)) continue;
      const auto& n = mesh.normal(v);
      data.normals.emplace_back(n[0], n[1], n[2]);
    }
  }
  return data;
}

}  // namespace bubbles::io
