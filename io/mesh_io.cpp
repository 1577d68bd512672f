// Mesh import through OpenMesh IO (the writers are the project's own, io/mesh_write.cpp).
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
#include <OpenMesh/Core/System/omstream.hh>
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
#include "io/mesh_checks.h"
#include "io/ply_read.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

// OpenMesh's reader and writer singletons keep per-call state in mutable members, so calls into
// OpenMesh IO are serialised.
std::mutex& openmesh_io_mutex() {
  static std::mutex m;
  return m;
}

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

// OpenMesh's readers log to stderr, and some of what they log is the file's own text (its OBJ
// reader prints an mtllib line's name as a "Material file ... not found" warning). A scene can
// name any file the user can read, so nothing of a file may reach the output (io/message_text.h):
// the logs are off while OpenMesh reads, and read_mesh's own messages say what is wrong.
class OpenMeshLogsOff {
 public:
  OpenMeshLogsOff()
      : log_(omlog().is_enabled()), out_(omout().is_enabled()), err_(omerr().is_enabled()) {
    omlog().disable();
    omout().disable();
    omerr().disable();
  }
  ~OpenMeshLogsOff() {
    if (log_) omlog().enable();
    if (out_) omout().enable();
    if (err_) omerr().enable();
  }
  OpenMeshLogsOff(const OpenMeshLogsOff&) = delete;
  OpenMeshLogsOff& operator=(const OpenMeshLogsOff&) = delete;

 private:
  bool log_, out_, err_;
};

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

namespace {

// Returns an ASCII OFF's exact positions (see detail::check_off), else nothing.
std::vector<Vec3> check_before_openmesh(const std::string& path, const std::string& ext) {
  if (ext != "off" && ext != "obj") return {};
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (ext == "off") return detail::check_off(path, text);
  detail::check_obj(path, text);
  return {};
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
  if (!fs::is_regular_file(path, ec)) {
    throw IoError("cannot read " + quoted(path) +
                  ": not a regular file (a FIFO, socket or device)");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) {
      throw IoError("cannot read " + quoted(path) + ": " + std::strerror(errno));
    }
  }

  if (ext == "ply") {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof())
      throw IoError("cannot read " + quoted(path) + ": " + std::strerror(errno));
    return detail::read_ply(path, text);
  }
  ReadMesh mesh;
  mesh.path = path;
  mesh.file_size = fs::file_size(path, ec);
  if (ec) throw IoError("cannot read " + quoted(path) + ": " + ec.message());
  const std::vector<Vec3> exact = check_before_openmesh(path, ext);
  OpenMesh::IO::Options opt =
      OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::VertexColor;
  bool read = false;
  {
    const std::lock_guard<std::mutex> lock(openmesh_io_mutex());
    const OpenMeshLogsOff quiet;
    read = OpenMesh::IO::read_mesh(mesh, path, opt);
  }
  if (!read) {
    throw IoError("cannot read " + quoted(path) + ": not a readable ." + ext + " mesh");
  }
  // STL has no vertex colours, but OpenMesh's STL reader leaves the requested flag set without
  // filling the property: its values would be uninitialised memory.
  if (ext == "stl") opt -= OpenMesh::IO::Options::VertexColor;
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
  // OpenMesh's OFF reader stores floats: the file's own decimal positions are kept instead.
  if (exact.size() == data.positions.size()) data.positions = exact;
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
