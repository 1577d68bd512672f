#pragma once
// Lets pybind11 return a flow::VectorField as the most specific bound class (AnalyticField or
// GridField) although the concrete C++ classes (AnalyticField<Uniform>, ...) are not bound.
// Included by every binding source that returns fields.
#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include "flow/analytic.h"
#include "flow/field.h"
#include "flow/grid_field.h"

namespace pybind11 {
template <>
struct polymorphic_type_hook<bubbles::flow::VectorField> {
  static const void* get(const bubbles::flow::VectorField* src, const std::type_info*& type) {
    if (auto* a = dynamic_cast<const bubbles::flow::AnalyticVectorField*>(src)) {
      type = &typeid(bubbles::flow::AnalyticVectorField);
      return a;
    }
    if (auto* g = dynamic_cast<const bubbles::flow::GridField*>(src)) {
      type = &typeid(bubbles::flow::GridField);
      return g;
    }
    type = src ? &typeid(bubbles::flow::VectorField) : nullptr;
    return src;
  }
};
}  // namespace pybind11

namespace bubbles::python {

/// Fields are immutable through every bound method, so the library's shared_ptr<const ...> is
/// held as shared_ptr<...> by the Python objects (pybind11 holders cannot be const).
using FieldPtr = std::shared_ptr<flow::VectorField>;
inline FieldPtr mutable_field(std::shared_ptr<const flow::VectorField> f) {
  return std::const_pointer_cast<flow::VectorField>(std::move(f));
}

/// WallOptions from the keyword arguments of the grid-field functions; wall_sides are names
/// "i-", "i+", "j-", "j+", "k-", "k+" (InvalidInput otherwise); blanked_walls as
/// WallOptions::blanked_walls.
flow::WallOptions wall_options(double wall_speed_fraction,
                               const std::vector<std::string>& wall_sides, bool blanked_walls);

}  // namespace bubbles::python
