#pragma once
// Gridded fields from what the readers return (io/vtk_legacy.h, io/plot3d.h): a StructuredBlock
// becomes the flow/ grid field of its kind, with its vectors and IBLANK; a dataset of several
// blocks a flow::MultiBlockField of them.
#include <memory>

#include "flow/grid_field.h"
#include "flow/multiblock_field.h"
#include "io/structured_data.h"

namespace bubbles::io {

/// The field of one block: a flow::UniformGridField, RectilinearGridField or
/// CurvilinearGridField by `block.kind`, with the block's vectors and iblank copied. Throws
/// InvalidInput when the block has no vectors, a dimension below 2 (2-D data is not a 3-D
/// field), rectilinear coordinates that are not strictly increasing, or sizes that do not match
/// (the message says which). `walls` says which boundary faces are walls (flow::WallOptions).
std::unique_ptr<flow::GridField> make_grid_field(const StructuredBlock& block,
                                                 const flow::WallOptions& walls = {});

/// The grid field of a single-block dataset: a dataset with any other number of blocks is an
/// InvalidInput that names the count (make_field takes any number).
std::unique_ptr<flow::GridField> make_grid_field(const StructuredDataset& dataset,
                                                 const flow::WallOptions& walls = {});

/// The field of a dataset of one block (its grid field, as make_grid_field) or several (a
/// flow::MultiBlockField of the blocks' grid fields in file order, each with `walls`; the
/// first block that holds a point valid gives its velocity). Throws InvalidInput for a dataset
/// without blocks, or as make_grid_field for a bad block (the message names the block).
std::unique_ptr<flow::VectorField> make_field(const StructuredDataset& dataset,
                                              const flow::WallOptions& walls = {});

}  // namespace bubbles::io
