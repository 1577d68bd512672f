#include "io/grid_fields.h"

#include <string>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"

namespace bubbles::io {

std::unique_ptr<flow::GridField> make_grid_field(const StructuredBlock& block,
                                                 const flow::WallOptions& walls) {
  if (block.vectors.empty())
    throw InvalidInput(
        "make_grid_field: the block has no vectors (a file without point-data "
        "VECTORS or a PLOT3D grid read without its solution file)");
  const flow::GridDims dims = block.dims;
  switch (block.kind) {
    case StructuredBlock::Kind::uniform:
      return std::make_unique<flow::UniformGridField>(dims, block.origin, block.spacing,
                                                      block.vectors, block.iblank, walls);
    case StructuredBlock::Kind::rectilinear: {
      if (block.x_coords.size() != static_cast<std::size_t>(dims[0]) ||
          block.y_coords.size() != static_cast<std::size_t>(dims[1]) ||
          block.z_coords.size() != static_cast<std::size_t>(dims[2]))
        throw InvalidInput("make_grid_field: rectilinear coordinate arrays of sizes " +
                           std::to_string(block.x_coords.size()) + ", " +
                           std::to_string(block.y_coords.size()) + ", " +
                           std::to_string(block.z_coords.size()) + " do not match dims " +
                           std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                           std::to_string(dims[2]));
      return std::make_unique<flow::RectilinearGridField>(
          block.x_coords, block.y_coords, block.z_coords, block.vectors, block.iblank, walls);
    }
    case StructuredBlock::Kind::curvilinear:
      return std::make_unique<flow::CurvilinearGridField>(dims, block.points, block.vectors,
                                                          block.iblank, walls);
  }
  throw InvalidInput("make_grid_field: unknown block kind");
}

std::unique_ptr<flow::GridField> make_grid_field(const StructuredDataset& dataset,
                                                 const flow::WallOptions& walls) {
  if (dataset.blocks.size() != 1)
    throw InvalidInput("make_grid_field: the dataset has " + std::to_string(dataset.blocks.size()) +
                       " blocks; make_grid_field takes single-block datasets (make_field takes "
                       "any number)");
  return make_grid_field(dataset.blocks.front(), walls);
}

std::unique_ptr<flow::VectorField> make_field(const StructuredDataset& dataset,
                                              const flow::WallOptions& walls) {
  if (dataset.blocks.empty()) throw InvalidInput("make_field: the dataset has no blocks");
  if (dataset.blocks.size() == 1) return make_grid_field(dataset.blocks.front(), walls);
  std::vector<std::unique_ptr<flow::GridField>> blocks;
  for (std::size_t b = 0; b < dataset.blocks.size(); ++b) {
    try {
      blocks.push_back(make_grid_field(dataset.blocks[b], walls));
    } catch (const InvalidInput& e) {
      throw InvalidInput("make_field: block " + std::to_string(b) + " of " +
                         std::to_string(dataset.blocks.size()) + ": " + e.what());
    }
  }
  return std::make_unique<flow::MultiBlockField>(std::move(blocks));
}

}  // namespace bubbles::io
