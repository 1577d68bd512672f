#pragma once
// What a Python Simulation object holds: the simulation, the field it samples (so that
// Simulation.field returns the same Python object type) and the lock serialising calls.
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <string>

#include "flow/simulation.h"
#include "python/src/field_types.h"

namespace bubbles::python {

struct SimulationHandle {
  FieldPtr field;
  std::unique_ptr<flow::Simulation> sim;
  std::mutex mutex;
};

/// Locks the simulation without holding the GIL while waiting (a run may hold the lock for long,
/// and it does not need the GIL).
inline std::unique_lock<std::mutex> lock(SimulationHandle& s) {
  pybind11::gil_scoped_release release;
  return std::unique_lock<std::mutex>(s.mutex);
}

/// SimulationOptions from the keyword arguments of Simulation().
flow::SimulationOptions simulation_options(const std::string& method, double dt, bool erode,
                                           double erode_clearance, int erode_max_iterations,
                                           bool split, double split_clearance,
                                           double split_min_child_fraction, bool wall_obstacles,
                                           bool break_enabled,
                                           double break_min_size, double break_max_aspect_ratio,
                                           int max_bubbles, int threads);

}  // namespace bubbles::python
