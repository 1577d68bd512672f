#pragma once
// flow::VectorField over a vtkDataSet: image data, rectilinear, structured and unstructured grids
// (tetrahedra, hexahedra, wedges, pyramids, mixed), with a point vector array. Points are located
// with VTK's own machinery (vtkImageData's structured lookup, vtkStaticCellLocator for every
// other dataset) and interpolated with the cell's own weights (vtkGenericCell), so the field is
// exactly what ParaView's probe or stream tracer would see there.
//
// Blanking (docs/paraview.md, "Blanked points"): a cell that is hidden (HIDDENCELL in the cell
// ghost array "vtkGhostType") or has a hidden point (HIDDENPOINT in the point ghost array, as
// vtkStructuredGrid::BlankPoint and PLOT3D IBLANK = 0 give) is blanked data: a point in it is
// Validity::blanked, as in the library's grid fields (flow/grid_field.h), not interpolated,
// unless a live cell of another leaf of a multiblock also holds it (an overset hole).
#include <vtkDataSet.h>
#include <vtkSmartPointer.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "flow/field.h"
#include "geometry/obstacle.h"

class vtkAbstractCellLocator;
class vtkGenericCell;
class vtkPoints;
class vtkPointData;

class vtkDataSetAttributes;

namespace bubbles::paraview {

/// Per entry 1 where the ghost array of `attributes` has `bit` (vtkDataSetAttributes::
/// HIDDENPOINT, HIDDENCELL); empty when there is no ghost array of `count` values or no entry has
/// the bit. The one reading of VTK's blanking for the field and the walls (vtk_grid_walls.h).
/// Thread-safe for distinct attributes.
std::vector<std::uint8_t> hidden_entries(vtkDataSetAttributes* attributes, vtkIdType count,
                                         unsigned char bit);

struct VtkFieldOptions {
  /// A point that no cell contains but that lies inside the data's bounds is in a hole of the
  /// data (a solid the mesh was cut around): with `holes_are_walls` it is reported as
  /// Validity::inside_obstacle, so bubbles erode against it instead of leaving the domain
  /// (docs/paraview.md). Points outside the bounds are always outside_domain.
  bool holes_are_walls = true;
  /// The library's grid field of the same data with its walls (vtk_grid_walls.h), or null: a
  /// point in no cell that it reports inside_obstacle (it left the grid through a wall face)
  /// is inside_obstacle, also outside the data's bounds (a plate on the grid's boundary), as in
  /// `bubbles run`. Asked only for points in no cell, so it costs nothing on the hot path.
  std::shared_ptr<const flow::VectorField> walls;
};

class VtkVectorField final : public flow::VectorField {
 public:
  /// Keeps a shallow copy of `data` (whose arrays must not be modified afterwards) without its
  /// ghost arrays, copies the vector array and flags the blanked cells (see above). `obstacles`:
  /// a point outside every cell that is inside one of them is inside_obstacle; then
  /// options.walls and options.holes_are_walls decide. Throws InvalidInput, naming the array,
  /// when the data has no cells, has no point array `array_name`, the array does not have 3
  /// components or is not finite at a point of a cell that is not blanked (blanked data may be
  /// NaN).
  /// Builds the cell locator (serial, once).
  VtkVectorField(vtkDataSet* data, const std::string& array_name,
                 std::vector<std::shared_ptr<const geometry::Obstacle>> obstacles,
                 const VtkFieldOptions& options = {});
  ~VtkVectorField() override;

  /// Thread-safe for concurrent calls (one vtkGenericCell and weight buffer per calling thread,
  /// created on the thread's first call and reused: no allocation per point or per call once
  /// warm). A hint is the id of the cell the point was last found in. A point in a blanked cell
  /// is Validity::blanked with zero velocity.
  void sample(const flow::Vec3* points, std::size_t n, flow::Vec3* velocity,
              flow::Validity* validity, std::int64_t* hints = nullptr) const override;
  flow::Bounds bounds() const override;
  std::string describe() const override;

  /// Interpolates every point array of the data at `points` into `out` (allocated here), the
  /// way vtkProbeFilter does; points outside every cell get zeros and 0 in the char array
  /// "vtkValidPointMask" (1 elsewhere), and so do points in a blanked cell (vtkProbeFilter skips
  /// hidden cells too). Not thread-safe (serial use from RequestData).
  void interpolate_point_data(vtkPoints* points, vtkPointData* out) const;

 private:
  struct ThreadCache;
  ThreadCache& cache() const;
  /// The cell containing x (-1: none), with `cache`'s cell and weights set for it.
  vtkIdType locate(const double x[3], std::int64_t hint, ThreadCache& cache) const;
  /// A live cell other than the blanked one located that holds x (-1: none), with `cache`'s
  /// cell and weights set for it: an appended multiblock's leaves may overlap, and a point is
  /// valid when any leaf holds it valid (flow/multiblock_field.h). Only asked for blanked hits.
  vtkIdType live_cell(const double x[3], ThreadCache& cache) const;
  flow::Validity classify_miss(const flow::Vec3& p) const;

  /// Whether cell `id` is blanked; the per-sample check is one byte load, or none without
  /// blanking.
  bool blanked(vtkIdType id) const { return !blanked_.empty() && blanked_[id] != 0; }

  vtkSmartPointer<vtkDataSet> data_;  // without ghost arrays, so that VTK locates hidden cells
  vtkSmartPointer<vtkAbstractCellLocator> locator_;  // null for vtkImageData
  std::vector<double> velocity_;                     // 3 per point
  std::vector<std::uint8_t> blanked_;                // 1 per blanked cell; empty: none
  std::string array_name_;
  std::vector<std::shared_ptr<const geometry::Obstacle>> obstacles_;
  VtkFieldOptions options_;
  flow::Bounds bounds_;
  double tolerance2_ = 0;
  int max_cell_size_ = 8;
  std::uint64_t instance_ = 0;  // distinguishes fields that reuse an address, for cache()
  mutable std::mutex caches_mutex_;
  mutable std::unordered_map<std::thread::id, std::unique_ptr<ThreadCache>> caches_;
};

}  // namespace bubbles::paraview
