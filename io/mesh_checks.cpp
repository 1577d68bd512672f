// Pre-checks of the OFF and OBJ text that OpenMesh's readers are given (io/mesh_io.cpp).
//
// Debian's OpenMesh readers trust their input: found by the fuzz_{off,ply,obj} targets, its PLY
// reader loops forever on a malformed header (and crashes on a property before any element), its
// OFF reader reads a face of 1888832103 vertices at the end of the file forever, and its OBJ reader
// aborts (an assertion) on a face without valid vertices and indexes past its arrays for references
// to undefined vertices, normals or texture coordinates. So the text these readers rely on is
// checked here first, line by line, with a message naming the file, line and what is wrong. Only
// what read_mesh accepts anyway is let through (triangles; OFF positions in 3D).
#include "io/mesh_checks.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>

#include "io/mesh_text.h"
#include "io/message_text.h"

namespace bubbles::io::detail {
namespace {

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

}  // namespace

std::vector<Vec3> check_off(const std::string& path, const std::string& text) {
  LineChecker in(path, text);
  Tokens t;
  if (!in.next_content(t)) in.fail("empty OFF file");
  const std::string_view header = t[0];
  if (header.size() < 3 || header.substr(header.size() - 3) != "OFF" ||
      header.find_first_not_of("STCN", 0) != header.size() - 3) {
    in.fail("unsupported OFF header (expected [ST][C][N]OFF, 3D positions)");
  }
  // OpenMesh reads binary only after exactly one blank ("NOFF  BINARY" is read as ASCII: fuzz
  // finding 14, a hang).
  const std::string_view line = in.last_line();
  const std::string_view rest = line.substr(line.find(header) + header.size());
  if (rest.substr(0, 7) == " BINARY" && split_tokens(rest.substr(7)).empty()) {
    check_binary_off(in, header, text);
    return {};
  }
  if (t.size() > 1 && t[1] == "BINARY") {
    in.fail(
        "'BINARY' after the OFF header must follow it after exactly one blank, alone (OpenMesh "
        "reads anything else as ASCII)");
  }
  if (t.size() > 1) {
    in.fail(describe_token(t[1]) +
            " after the OFF header: the vertex and face counts go on the next line (OpenMesh's "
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
  std::vector<Vec3> positions;
  positions.reserve(
      static_cast<std::size_t>(std::min<long long>(nv, static_cast<long long>(text.size()))));
  for (long long v = 0; v < nv; ++v) {
    Vec3 p;
    for (int c = 0; c < (normals ? 6 : 3); ++c) {
      if (!tok.token(s)) tok.fail("truncated: " + std::to_string(nv) + " vertices expected");
      double x = 0;
      std::string_view n = s;
      if (!n.empty() && n[0] == '+') n.remove_prefix(1);
      const auto r = std::from_chars(n.data(), n.data() + n.size(), x);
      if (r.ec != std::errc() || r.ptr != n.data() + n.size() || !std::isfinite(x)) {
        tok.fail("vertex " + std::to_string(v) + ": expected a finite number, found " +
                 describe_token(s));
      }
      if (c < 3) p[c] = x;
    }
    positions.push_back(p);
    tok.rest_of_line();  // colours and texture coordinates: read from the line by OpenMesh
  }
  for (long long f = 0; f < nf; ++f) {
    long long n = 0, idx = 0;
    if (!tok.token(s)) tok.fail("truncated: " + std::to_string(nf) + " faces expected");
    if (!to_int(s, n)) {
      tok.fail("face " + std::to_string(f) + ": bad vertex count (expected an integer, found " +
               describe_token(s) + ")");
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
  return positions;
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
          if (!to_int(s, idx)) {
            in.fail("face reference " + std::to_string(c) + ": an index is " + describe_token(s) +
                    " (expected v, v/vt, v//vn or v/vt/vn, with integer indices)");
          }
          if (idx == 0 || idx > counts[part] || -idx > counts[part]) {
            in.fail("face reference " + std::to_string(c) +
                    " names an undefined vertex, texture coordinate or normal");
          }
        }
        if (slash == std::string_view::npos) break;
        ref.remove_prefix(slash + 1);
      }
    }
  }
}

// Reads the whole file and checks it for the OpenMesh reader of its extension.
}  // namespace bubbles::io::detail
