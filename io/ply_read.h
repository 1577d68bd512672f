#pragma once
// The PLY reader behind io::read_mesh (io/ply_read.cpp says why it is the project's own).
// Internal to io/.
#include <string>

#include "io/mesh_io.h"

namespace bubbles::io::detail {

/// The triangles, positions, normals and colours of the PLY text read from `path`. Throws
/// IoError naming the file and the line (ASCII) or byte (binary): not a PLY, a malformed
/// header, counts the file cannot hold, a number that is not of its type, a non-finite
/// position, a face that is not a triangle of existing vertices, no vertex element, no face.
MeshData read_ply(const std::string& path, const std::string& text);

}  // namespace bubbles::io::detail
