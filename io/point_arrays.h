#pragma once
// A dataset's point arrays for colouring and for the bubble files (docs/flow.md, "Point arrays";
// docs/scenes.md, colour.array and output.point_arrays): what the readers keep (io/
// structured_data.h) turned into a flow::PointArrays over the field built from the same dataset,
// and what a scene asks of them.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "flow/point_arrays.h"
#include "io/structured_data.h"

namespace bubbles::io {

struct Scene;

/// The point arrays of `dataset` over `field`, the field make_field() (or make_grid_field())
/// built from that dataset: every scalar under its own name ("Pressure", a VTK SCALARS array),
/// then for the vectors and every other 3-component array its magnitude as "<name>_magnitude"
/// ("Momentum_magnitude", "Velocity_magnitude"), in name order. An unnamed scalar is "unnamed";
/// a name taken already gets "_2", "_3", ... appended. An array a block lacks is NaN (no value)
/// there. Throws InvalidInput when the field is not a grid field of the dataset's blocks
/// (flow::PointArrays).
std::shared_ptr<const flow::PointArrays> make_point_arrays(
    const StructuredDataset& dataset, std::shared_ptr<const flow::VectorField> field);

/// The point arrays a scene colours by and writes, as indices into a flow::PointArrays.
struct PointArraySelection {
  static constexpr std::size_t none = static_cast<std::size_t>(-1);
  /// colour.array's index, or none (then the bubbles are coloured by colour.scalar).
  std::size_t colour = none;
  /// The arrays written per vertex into the bubble files: colour.array first, then those of
  /// output.point_arrays in their order, each once.
  std::vector<std::size_t> written;
  /// Their property names in PLY files (ply_property_name) and VTP files (the array's name, or
  /// "field_<name>" when a bubble array has that name), in the order of `written`; a name taken
  /// already gets "_2", "_3", ... appended.
  std::vector<std::string> ply_names, vtp_names;
  bool empty() const { return written.empty(); }
};

/// What `scene` asks of `arrays` (null: the field has none). Throws InvalidInput
/// "scene '<file>': colour.array: ..." (or "output.point_arrays[k]: ...") when an array asked for
/// is not there, naming it and the arrays that are ("none" for a field without point arrays).
PointArraySelection select_point_arrays(const Scene& scene, const flow::PointArrays* arrays);

/// The PLY property name of a point array: every character other than a letter, digit or '_'
/// replaced by '_', a leading digit prefixed with '_'; then "field_" in front when that is a
/// standard or bubble property (x, red, bubble_id, volume, speed, colour_value, ...).
std::string ply_property_name(const std::string& array);

}  // namespace bubbles::io
