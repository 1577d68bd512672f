#pragma once
// VTK XML PolyData (.vtp) output and ParaView .pvd collections (docs/architecture.md, the outputs
// of `bubbles run`).
//
// Encoding: every DataArray inline as `format="binary"` (base64 of a UInt64 byte count followed
// by the values, uncompressed), header_type UInt64, the host's byte order in `byte_order`
// (LittleEndian on x86-64). Not appended raw data (VTK's writer default): with Debian 12's
// current libexpat1 (2.5.0-1+deb12u5) VTK's XML readers fail on the raw bytes ("not well-formed
// (invalid token)") and on appended base64 too; inline base64 reads (tests/io/read_with_vtk.py,
// docs/architecture.md). File format version 1.0: cell
// `offsets` arrays hold the end offset of each cell (no leading zero); connectivity and offsets
// are Int64.
//
// Every file is written through io/atomic_file.h (temporary name, then rename), so a reader
// sees either the previous file or the whole new one.
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/topology.h"
#include "geometry/types.h"
#include "io/atomic_file.h"

namespace bubbles::flow {
struct Bubble;
struct RecordedBubble;
struct TracePolyline;
struct TraceMesh;
}  // namespace bubbles::flow

namespace bubbles::io {

using geometry::Tri;
using geometry::Vec3;

/// Value types of VTK XML data arrays written here.
enum class VtkType : std::uint8_t { float32, float64, int32, int64 };
/// "Float32", "Float64", "Int32" or "Int64" (the XML `type` attribute).
const char* vtk_type_name(VtkType type);

/// A named point- or cell-data array of `components` values per tuple (point or cell), tuple
/// after tuple. Real types keep their values in `reals`, integer types in `integers` (so Int64
/// ids are exact); the other vector stays empty.
struct DataArray {
  std::string name;
  VtkType type = VtkType::float64;
  int components = 1;  ///< 1..9 (1 scalars, 3 vectors or normals)
  std::vector<double> reals;
  std::vector<std::int64_t> integers;
  /// Number of values divided by components.
  std::size_t tuples() const;
};
/// A Float64 (or Float32) array; values.size() must be a multiple of components.
DataArray real_array(std::string name, std::vector<double> values, int components = 1,
                     VtkType type = VtkType::float64);
/// An Int64 (or Int32) array.
DataArray integer_array(std::string name, std::vector<std::int64_t> values, int components = 1,
                        VtkType type = VtkType::int64);
/// A 3-component array from vectors (Float32 by default, enough for normals and velocities).
DataArray vector_array(std::string name, const std::vector<Vec3>& values,
                       VtkType type = VtkType::float32);

/// One poly-data piece. Cells are numbered as VTK numbers them: all lines first, then all
/// triangles, then all strips (vtkPolyData's order verts, lines, polys, strips; no verts here),
/// and `cell_data` arrays have one tuple per cell in that order.
struct PolyData {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> lines;   ///< polylines, at least 2 point indices each
  std::vector<Tri> triangles;            ///< written as VTK polys
  std::vector<std::vector<int>> strips;  ///< triangle strips, at least 3 point indices each
  std::vector<DataArray> point_data;     ///< one tuple per point
  std::vector<DataArray> cell_data;      ///< one tuple per cell (lines, triangles, strips)
  /// Point arrays to mark as the active attributes (`<PointData Scalars= Normals=>`, which is
  /// what ParaView colours and shades by first); empty for none. Normals must have 3 components.
  std::string active_scalars, active_normals;

  std::size_t n_cells() const { return lines.size() + triangles.size() + strips.size(); }
  /// Empties every vector but keeps its capacity (for reuse step after step).
  void clear();
};

struct VtpOptions {
  /// Type of the point coordinates: Float64 (default, exact) or Float32 (half the size).
  VtkType points = VtkType::float64;
};

/// The complete .vtp file for `data`. Throws InvalidInput (naming the array, cell or point) when
/// a point is not finite, a cell index is out of range or a cell too short, an array is empty-
/// named, named twice within its section, has components outside 1..9, values in the vector
/// its type does not use, the wrong number of tuples, an Int32 value out of range, or when an
/// active attribute names no point array (or normals without 3 components), or the points type
/// is not Float32/Float64. Array values may be NaN (a speed with no valid sample is NaN).
std::string to_vtp(const PolyData& data, const VtpOptions& options = {});

/// Writes to_vtp(data) to `path` atomically. Throws the InvalidInput of to_vtp before touching
/// the disk, and IoError naming the path when it cannot be written (no partial or temporary file
/// is left).
void write_vtp(const std::string& path, const PolyData& data, const VtpOptions& options = {});

/// Per-bubble values spread to every point of the bubble by BubblePolyDataBuilder.
struct BubbleValues {
  std::int64_t id = 0;
  double volume = 0;
  double relative_volume = 1;  ///< V / V0
  double speed = 0;            ///< mean corner speed; NaN allowed (no valid sample)
  double surface_volume = 0;   ///< the volume the bubble's surface encloses (below `volume`)
  std::int64_t parent = -1;    ///< the parent's id; -1 for a seed
  int erosions = 0;            ///< erode events of the bubble so far
};

/// A live bubble's values (`bubbles run`'s .vtp) and a recorded one's (the ParaView filter's
/// output), with `surface_volume` the volume its surface encloses (geometry::enclosed_volume).
/// Pure; thread-safe.
BubbleValues bubble_values(const flow::Bubble& bubble, double surface_volume);
BubbleValues bubble_values(const flow::RecordedBubble& bubble, double surface_volume);

/// Appends many bubble surfaces into one PolyData (one .vtp per output step): the triangles of
/// each bubble's topology level, with point arrays `bubble_id`, `parent_id` (Int64), `erosions`
/// (Int32), `volume` (the cell's volume), `relative_volume`, `speed`, `surface_volume` (Float64;
/// all of these the bubble's value at each of its points) and `Normals`
/// (Float32, area-weighted vertex normals of the bubble's triangles, unit length, zero where a
/// vertex has only degenerate triangles; the active normals), then the point arrays of
/// set_point_arrays() (per vertex). Stateful because the PolyData's
/// memory is reused: after the first steps, clear() + add() do not allocate.
class BubblePolyDataBuilder {
 public:
  BubblePolyDataBuilder();
  /// Removes every bubble (keeps the memory).
  void clear();
  /// Reserves room for `bubbles` bubbles of `vertices` vertices and `triangles` triangles each.
  void reserve(std::size_t bubbles, std::size_t vertices, std::size_t triangles);
  /// Per-vertex Float64 point arrays after the bubble arrays (a dataset's point arrays
  /// interpolated at the vertices, flow/point_arrays.h), named `names`, and the active scalars
  /// (`active`: one of `names`, or empty for none). Removes every bubble. Throws InvalidInput
  /// for an empty name, one given twice or one of the bubble arrays' names, or an `active` that
  /// is not in `names`; the builder is then unchanged.
  void set_point_arrays(const std::vector<std::string>& names, const std::string& active = "");
  /// Appends one bubble whose positions are indexed like the level of `topology` with as many
  /// vertices (the finest for a geometry::Surface); `point_values[k]` points to the bubble's
  /// positions.size() values of point array k of set_point_arrays() (NaN allowed). Throws
  /// InvalidInput when no level matches, a position is not finite or `point_values` does not
  /// have one (non-null) pointer per point array; the builder is then unchanged.
  void add(const geometry::SurfaceTopology& topology, const std::vector<Vec3>& positions,
           const BubbleValues& values, const std::vector<const double*>& point_values = {});
  /// Appends one bubble with its own triangles (an adaptive surface, geometry::surface_triangles),
  /// as add() above otherwise. Throws InvalidInput also when a triangle names a vertex outside
  /// `positions`.
  void add(const std::vector<Tri>& triangles, const std::vector<Vec3>& positions,
           const BubbleValues& values, const std::vector<const double*>& point_values = {});
  std::size_t bubbles() const { return bubbles_; }
  const PolyData& poly_data() const { return data_; }

 private:
  PolyData data_;
  std::size_t bubbles_ = 0;
};

/// Corner paths as polylines, one line per TracePolyline in order, with point arrays `time`,
/// `speed`, `relative_volume` (Float64) and `corner` (Int32), and cell array `corner` (Int32).
/// Throws InvalidInput when a polyline's scalars differ in length from its positions.
PolyData traces_poly_data(const std::vector<flow::TracePolyline>& lines);
/// A stream ribbon or tube (flow::stream_ribbon / stream_tube) as triangles with point arrays
/// `time`, `speed` and `relative_volume`. Throws InvalidInput on mismatched scalar lengths.
PolyData traces_poly_data(const flow::TraceMesh& mesh);

/// What a piece of TracesPolyDataBuilder is (its `trace` array).
enum class TraceKind : int { streamline = 0, ribbon = 1, tube = 2 };

/// The traces of many bubbles in one piece (the ParaView filter's Traces output; `bubbles run`
/// writes one file per bubble and kind, each a traces_poly_data piece): add() appends such a
/// piece under its bubble and kind, with point arrays `bubble_id` (Int64), `trace` (Int32, the
/// TraceKind), the piece's `time`, `speed`, `relative_volume` (Float64) and `corner` (Int32,
/// the streamline's hex corner; -1 on a ribbon or tube). Keeps no cell arrays: its lines and
/// triangles come from interleaved pieces, and VTK numbers all lines first. Not thread-safe.
class TracesPolyDataBuilder {
 public:
  TracesPolyDataBuilder();
  /// Appends `piece` (from traces_poly_data). Throws InvalidInput, the builder then unchanged,
  /// when the piece lacks `time`, `speed` or `relative_volume` with one value per point, or a
  /// cell names a point outside it.
  void add(std::int64_t bubble, TraceKind kind, const PolyData& piece);
  const PolyData& poly_data() const { return data_; }

 private:
  PolyData data_;
};

/// One dataset of a .pvd collection: a file (relative to the .pvd's folder, as ParaView
/// resolves it) at a time step; `part` distinguishes several datasets of one step.
struct PvdEntry {
  double time = 0;
  std::string file;
  int part = 0;
};

/// The .pvd XML listing `entries` in order (times with 17 significant digits, exact).
std::string to_pvd(const std::vector<PvdEntry>& entries);

/// Reads the DataSet entries of a .pvd collection (as written by to_pvd, or any file with
/// `<DataSet timestep= file= [part=]/>` elements). Throws IoError naming the file and the byte
/// offset when it is missing, not a VTKFile of type Collection, or an entry lacks a file or has
/// a bad timestep.
std::vector<PvdEntry> read_pvd(const std::string& path);

/// A time series for ParaView: the .pvd is created atomically, then each add() writes its entry
/// and the closing tags in place over the old closing tags (one write, time linear in the run),
/// so after an interruption between adds it lists exactly the entries added so far.
/// Protocol: write the step's .vtp (write_vtp renames it into place when complete), then add()
/// it; the .pvd then only ever names complete files.
class PvdSeries {
 public:
  /// Writes an empty collection to `path` at once (replacing a previous run's). Throws IoError
  /// when it cannot be written.
  explicit PvdSeries(std::string path);
  /// Appends an entry and rewrites the .pvd. `file` is relative to the .pvd's folder (or
  /// absolute). Throws InvalidInput for a non-finite time or an empty file name and IoError
  /// when `file` does not exist as a regular file yet (add it after it is written) or the .pvd
  /// cannot be written; the series is then unchanged, in memory and on disk.
  void add(double time, const std::string& file, int part = 0);
  const std::vector<PvdEntry>& entries() const { return entries_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<PvdEntry> entries_;
  GrowingFile file_;
  std::size_t entries_end_ = 0;  ///< byte offset of the closing tags
};

}  // namespace bubbles::io
