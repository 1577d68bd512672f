#pragma once
// Reader of VTK XML structured datasets: ImageData (.vti), RectilinearGrid (.vtr) and
// StructuredGrid (.vts), in every encoding VTK's writers produce (ascii; binary = base64 inline;
// appended raw or base64; header_type UInt32 or UInt64; LittleEndian or BigEndian; no
// compression, vtkZLibDataCompressor or vtkLZ4DataCompressor), and vtkMultiBlockDataSet (.vtm)
// files that list such datasets (one block each, in document order, nested blocks flattened).
// The XML is parsed with expat up to the `_` marker of appended data; the appended bytes are
// read by offset, never given to the XML parser.
//
// Kept, as read_vtk_legacy keeps them: the grid; the point-data vectors (a 3-component point
// array: the one named by VtkReadOptions::vectors, else the one PointData's `Vectors` attribute
// names, else the first); every one-component numeric point array (as `scalars`) and every other
// 3-component one (as `vector_arrays`). Skipped unread: cell data, field data, point arrays of
// other widths, String arrays.
#include <string>

#include "io/structured_data.h"
#include "io/vtk_legacy.h"

namespace bubbles::io {

/// Reads the VTK XML file `path` (.vti, .vtr, .vts: one block; .vtm: one block per listed
/// dataset, whose `file` attributes are resolved relative to the .vtm's folder). The kind is
/// taken from the content (the VTKFile `type`), not the name. Several <Piece>s are assembled
/// into the WholeExtent (refused if they leave a point uncovered or disagree on the arrays they
/// hold). `options` as for read_vtk_legacy: `vectors` chooses the point array by name (an error
/// if a block has none of that name), `allow_non_finite`, `max_bytes` (the file, each
/// decompressed array, and each array's values once decoded, at 8 bytes a value).
///
/// Throws IoError naming the file, the place (line and column of the element in the XML;
/// byte offset in appended data), the element or attribute and what is wrong, never quoting the
/// file's content: missing file, a directory, FIFO or device, malformed XML, a DOCTYPE, not a
/// VTKFile, an unsupported type (PolyData, UnstructuredGrid, parallel .pvti/.pvtr/.pvts, a .vtm
/// block of another type or another .vtm), an unknown byte_order, header_type or compressor
/// (vtkLZMADataCompressor included), a bad or inconsistent extent, a zero or negative Spacing, a
/// non-identity Direction, a missing Points/Coordinates array, a DataArray of unknown type,
/// format or component count, sizes that do not match the extent, truncated, bad base64 or
/// corrupt compressed data, data that inflates more than 256-fold beyond 64 MiB, non-finite
/// values, rectilinear coordinates that do not strictly increase. Errors inside a .vtm block
/// name the block's file and the .vtm's line. Thread-safe (no shared state).
StructuredDataset read_vtk_xml(const std::string& path, const VtkReadOptions& options = {});

/// Any VTK structured file by content: a VTK XML file (the first non-blank character, after an
/// optional UTF-8 byte-order mark, is '<') through read_vtk_xml, anything else (legacy
/// `# vtk DataFile`, gzip-compressed legacy) through read_vtk_legacy. Throws as those do, and
/// IoError for a missing file or one that is not a regular file (a FIFO or device is refused
/// before it is opened). Thread-safe.
StructuredDataset read_vtk_dataset(const std::string& path, const VtkReadOptions& options = {});

}  // namespace bubbles::io
