// The extension module bubbles._core; the package bubbles re-exports it (python/bubbles).
#include "python/src/bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "Stream bubbles (Zhang and Pang 2001) over the C++ library: cells, faired bubble surfaces, "
      "exact verification, metrics, fields, simulations and scenes. See docs/python.md.";
  using namespace bubbles::python;
  bind_errors(m);
  bind_cell(m);
  bind_surface(m);
  bind_metrics(m);
  bind_obstacle(m);
  bind_field(m);
  bind_simulation(m);
  bind_recording(m);
  bind_io(m);
}
