#pragma once
// Gridded fields from what the readers return (io/vtk_legacy.h, io/plot3d.h): a StructuredBlock
// becomes the flow/ grid field of its kind, with its vectors and IBLANK.
#include <memory>

#include "flow/grid_field.h"
#include "io/structured_data.h"

namespace bubbles::io {

/// The field of one block: a flow::UniformGridField, RectilinearGridField or
/// CurvilinearGridField by `block.kind`, with the block's vectors and iblank copied. Throws
/// InvalidInput when the block has no vectors, a dimension below 2 (2-D data is not a 3-D
/// field), rectilinear coordinates that are not strictly increasing, or sizes that do not match
/// (the message says which).
std::unique_ptr<flow::GridField> make_grid_field(const StructuredBlock& block);

/// The field of a dataset. Only single-block datasets for now: a dataset with any other number
/// of blocks is an InvalidInput that names the count (multi-block PLOT3D would need a field that
/// tries each block in turn; none of the real datasets needs it).
std::unique_ptr<flow::GridField> make_grid_field(const StructuredDataset& dataset);

}  // namespace bubbles::io
