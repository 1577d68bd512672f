#pragma once
// Checks of an OFF or OBJ file's text before OpenMesh reads it, so that what passes is what
// OpenMesh reads safely (io/mesh_checks.cpp says what each catches). Internal to io/.
#include <string>
#include <vector>

#include "geometry/types.h"

namespace bubbles::io::detail {

using geometry::Vec3;

/// Throws IoError naming the file and the line (or byte) when the text is not an OFF that
/// OpenMesh reads as what it says (triangles of existing vertices, finite 3D positions).
/// Returns the positions of an ASCII OFF exactly as written (OpenMesh reads them as float),
/// nothing for a binary OFF (float32 already).
std::vector<Vec3> check_off(const std::string& path, const std::string& text);
/// The same for OBJ (faces of existing vertices, no references OpenMesh would index past).
void check_obj(const std::string& path, const std::string& text);

}  // namespace bubbles::io::detail
