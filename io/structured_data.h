#pragma once
// Structured flow-field data as read from files (VTK legacy, PLOT3D): plain values with no
// interpolation or point location. The gridded fields of flow/ are built from these.
//
// Point order everywhere is VTK's and PLOT3D's: i fastest, then j, then k, so the point (i, j, k)
// of a block with dims (ni, nj, nk) has the index i + ni * (j + nj * k).
#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "geometry/types.h"

namespace bubbles::io {

using geometry::Vec3;

/// One structured block: its grid, and data per point.
struct StructuredBlock {
  /// How the point positions are given.
  enum class Kind {
    uniform,      ///< origin + (i, j, k) * spacing (VTK STRUCTURED_POINTS)
    rectilinear,  ///< (x_coords[i], y_coords[j], z_coords[k]) (VTK RECTILINEAR_GRID)
    curvilinear,  ///< points[index(i, j, k)] (VTK STRUCTURED_GRID, PLOT3D)
  };

  /// Points along i, j and k; each at least 1.
  std::array<int, 3> dims{1, 1, 1};
  Kind kind = Kind::uniform;

  // --- Kind::uniform ---
  Vec3 origin = Vec3::Zero();
  Vec3 spacing = Vec3::Ones();  ///< positive (the VTK reader refuses zero and negative spacing)

  // --- Kind::rectilinear --- (sizes dims[0], dims[1], dims[2])
  std::vector<double> x_coords, y_coords, z_coords;

  // --- Kind::curvilinear --- (size point_count(), i fastest)
  std::vector<Vec3> points;

  /// The vector field per point (velocity), size point_count(); empty if the file had none.
  /// Finite everywhere except at points marked invalid in `iblank` (value 0), where it may be NaN.
  std::vector<Vec3> vectors;
  std::string vectors_name;  ///< the name the file gave the vectors ("Velocity" for PLOT3D)

  /// PLOT3D IBLANK per point, size point_count(), or empty when every point is valid.
  /// 0: no valid data at the point (blanked, or bad data the reader was told to blank);
  /// any other value: valid (1 normal, negative values mark overset interfaces, kept as read).
  std::vector<int> iblank;

  /// Scalars per point by name, each of size point_count() (VTK SCALARS and one-component FIELD
  /// or XML arrays; PLOT3D "Density", "StagnationEnergy" and "Pressure", VTK's
  /// vtkMultiBlockPLOT3DReader names).
  std::map<std::string, std::vector<double>> scalars;
  /// The other 3-component point arrays by name, each of size point_count() (VTK VECTORS and
  /// 3-component FIELD or XML arrays besides the chosen `vectors`; PLOT3D "Momentum").
  std::map<std::string, std::vector<Vec3>> vector_arrays;

  /// Per-block constants by name (PLOT3D Q header: "fsmach", "alpha", "re", "time").
  std::map<std::string, double> parameters;

  /// ni * nj * nk.
  std::size_t point_count() const {
    return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) *
           static_cast<std::size_t>(dims[2]);
  }
  /// The index of point (i, j, k); no range check.
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims[0]) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(k));
  }
  /// The position of point (i, j, k) whatever the kind; no range check.
  Vec3 point(int i, int j, int k) const {
    switch (kind) {
      case Kind::uniform:
        return origin + Vec3(i * spacing.x(), j * spacing.y(), k * spacing.z());
      case Kind::rectilinear:
        return Vec3(x_coords[static_cast<std::size_t>(i)], y_coords[static_cast<std::size_t>(j)],
                    z_coords[static_cast<std::size_t>(k)]);
      case Kind::curvilinear:
        break;
    }
    return points[index(i, j, k)];
  }
  /// Whether point `index` carries valid data (not blanked).
  bool valid(std::size_t index) const { return iblank.empty() || iblank[index] != 0; }
};

/// A dataset of one or more blocks (VTK legacy files always have one; PLOT3D may have many).
struct StructuredDataset {
  std::vector<StructuredBlock> blocks;
};

}  // namespace bubbles::io
