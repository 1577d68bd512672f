#pragma once
// Reader of PLOT3D binary grid (XYZ) and solution (Q) files, 3D, as written by Fortran or C:
// single or multiple blocks, big- or little-endian, float32 or float64, with or without Fortran
// record markers (4-byte sequential-access markers, one record per header and per block array
// group), with or without IBLANK in the grid file.
//
// Layout (markers, when present, around each bracketed record):
//   grid:      [nblocks]  [ni nj nk per block]  per block: [X Y Z (IBLANK)]
//   solution:  [nblocks]  [ni nj nk per block]  per block: [fsmach alpha re time] [Q1..Q5]
// where nblocks is absent in single-block files, X, Y, Z and each Q array hold ni*nj*nk reals
// with i fastest, IBLANK ni*nj*nk int32, and Q1..Q5 are density, x/y/z momentum and stagnation
// energy. The format is detected from the header and the file size, as VTK's
// vtkMultiBlockPLOT3DReader does: every variant allowed by the options is tried, and the one
// whose layout accounts for the file's size exactly is taken (trailing bytes are accepted only
// when they are all zero, as in VTK's bluntfinq.bin). When several variants fit, the only one
// with record markers (all of which then matched their records) is taken; otherwise that is an
// error asking to force the format through the options. (Such coincidences happen: a two-block
// float64 file with markers can have exactly the size its first record markers give when read
// as a single block without markers; the tests have one.)
#include <cstdint>
#include <string>

#include "io/structured_data.h"

namespace bubbles::io {

struct Plot3dOptions {
  enum class ByteOrder { automatic, big_endian, little_endian };
  enum class Precision { automatic, float32, float64 };
  enum class Choice { automatic, yes, no };
  /// What to do at a point whose density is zero, negative or not finite (so that velocity =
  /// momentum / density is undefined), unless the grid already blanks it.
  enum class BadDensity {
    error,  ///< throw IoError naming the file, block, point and byte offset (the default)
    blank,  ///< mark the point invalid: iblank 0 (created if the grid had none), velocity NaN
  };

  ByteOrder byte_order = ByteOrder::automatic;  ///< of both files
  Precision precision = Precision::automatic;   ///< of both files
  Choice record_markers = Choice::automatic;    ///< of both files
  Choice multi_block = Choice::automatic;       ///< of both files (an nblocks header)
  Choice iblank = Choice::automatic;            ///< of the grid file
  BadDensity bad_density = BadDensity::error;
  /// Whether NaN or infinite coordinates and Q values are accepted (default: an error).
  bool allow_non_finite = false;
  /// Upper bound on each file's size, a guard against absurd input.
  std::uint64_t max_bytes = std::uint64_t{1} << 34;
  /// The ratio of specific heats of the "Pressure" array (vtkMultiBlockPLOT3DReader's Gamma,
  /// whose default is 1.4, air).
  double gamma = 1.4;
};

/// The format a file was read with (detected or forced).
struct Plot3dFormat {
  bool big_endian = true;
  bool record_markers = false;
  bool multi_block = false;
  bool float64 = false;
  bool iblank = false;  ///< grid files only
  /// E.g. "big-endian, float32, single block, no record markers, no IBLANK".
  std::string describe(bool grid = true) const;
};

/// What read_plot3d found, for reporting and tests.
struct Plot3dFormats {
  Plot3dFormat grid, solution;
};

/// Reads the PLOT3D grid `grid_path` and, unless `solution_path` is empty, the Q file
/// `solution_path` into curvilinear blocks: points, iblank (if the grid has it), and from the Q
/// file vectors = velocity = momentum / density ("Velocity"), the scalars "Density",
/// "StagnationEnergy" and "Pressure" = (gamma - 1) (E - density |velocity|^2 / 2), the vector
/// array "Momentum" (the names, and the pressure's formula and arithmetic, are those of VTK's
/// vtkMultiBlockPLOT3DReader), and parameters "fsmach", "alpha", "re" and "time" (per block).
/// Either file may be gzip-compressed. Throws IoError naming the file and what is wrong:
/// missing file, sizes that fit no PLOT3D variant (with what each candidate layout needs, e.g.
/// a truncated file), several fitting variants, block counts or dimensions of the Q file that
/// do not match the grid, non-finite values and bad density (each with block, point and byte
/// offset). `formats`, if given, receives the formats used.
StructuredDataset read_plot3d(const std::string& grid_path, const std::string& solution_path = "",
                              const Plot3dOptions& options = {}, Plot3dFormats* formats = nullptr);

}  // namespace bubbles::io
