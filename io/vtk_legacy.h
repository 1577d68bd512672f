#pragma once
// Reader of VTK legacy files (.vtk, and .vtk.gz through zlib) for structured datasets:
// DATASET STRUCTURED_POINTS, RECTILINEAR_GRID and STRUCTURED_GRID, ASCII or BINARY (big-endian,
// as VTK writes them), versions 2.0 to 5.1.
//
// Kept: the grid; the point-data vectors (VECTORS, or a 3-component array inside a FIELD); the
// point-data one-component SCALARS and one-component FIELD arrays (as `scalars`); the other
// point-data VECTORS and 3-component FIELD arrays (as `vector_arrays`). Read and skipped:
// dataset-level FIELD data, CELL_DATA, COLOR_SCALARS, LOOKUP_TABLE, NORMALS,
// TEXTURE_COORDINATES, TENSORS, GLOBAL_IDS, PEDIGREE_IDS, multi-component SCALARS, FIELD arrays
// of other widths, and METADATA blocks.
// Array names are decoded (VTK writes a space as %20).
#include <cstdint>
#include <string>

#include "io/structured_data.h"

namespace bubbles::io {

struct VtkReadOptions {
  /// The name of the point-data array to use as `vectors` (a VECTORS or a 3-component FIELD
  /// array). Empty: the first VECTORS, or, if there is none, the first 3-component FIELD array.
  std::string vectors;
  /// Whether NaN or infinite values are accepted in coordinates, vectors and scalars. When false
  /// (the default) they are an error naming the place.
  bool allow_non_finite = false;
  /// Upper bound on the (decompressed) file size, a guard against absurd input.
  std::uint64_t max_bytes = std::uint64_t{1} << 34;
};

/// Reads the VTK legacy file `path` (gzip-compressed or not, recognised by content) into a
/// dataset of one block. Throws IoError naming the file, the place (line number in ASCII files
/// and headers, byte offset in binary data), the keyword and what is wrong: missing file, not a
/// VTK file, unknown or unsupported DATASET type, unknown keyword, bad number, dimensions that
/// do not match the data, truncated data, non-finite values, absurd sizes, RECTILINEAR_GRID
/// coordinates that do not strictly increase, a zero or negative STRUCTURED_POINTS SPACING, gzip
/// content that inflates more than 256-fold beyond 64 MiB.
StructuredDataset read_vtk_legacy(const std::string& path, const VtkReadOptions& options = {});

}  // namespace bubbles::io
