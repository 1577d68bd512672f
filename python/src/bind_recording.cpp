// The Recording (flow/recording.h): each recorded step's live bubbles, the histories of their
// corners and the traces built from them (flow/traces.h). Every array returned is a copy the
// caller owns; record() takes the simulation's lock like every Simulation method.
#include <pybind11/stl.h>

#include <climits>

#include "flow/recording.h"
#include "flow/traces.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/simulation_handle.h"

namespace bubbles::python {

using namespace flow;
using namespace pybind11::literals;

namespace {

py::array_t<double> corner_array(const std::vector<std::array<Vec3, 8>>& corners) {
  const auto n = static_cast<py::ssize_t>(corners.size());
  py::array_t<double> a({n, py::ssize_t{8}, py::ssize_t{3}});
  double* out = a.mutable_data();
  for (const auto& cell : corners)
    for (const Vec3& p : cell)
      for (int c = 0; c < 3; ++c) *out++ = p[c];
  return a;
}

py::array_t<double> doubles(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict history_dict(const BubbleHistory& h) {
  const auto n = static_cast<py::ssize_t>(h.speed.size());
  py::array_t<double> speed({n, py::ssize_t{8}});
  for (py::ssize_t i = 0; i < n; ++i)
    std::copy(h.speed[i].begin(), h.speed[i].end(), speed.mutable_data() + 8 * i);
  return py::dict("corners"_a = corner_array(h.corners_per_step), "time"_a = doubles(h.time),
                  "speed"_a = speed, "relative_volume"_a = doubles(h.relative_volume));
}

py::dict mesh_dict(const TraceMesh& m) {
  return py::dict("positions"_a = points_array(m.positions),
                  "triangles"_a = triangles_array(m.triangles), "time"_a = doubles(m.time),
                  "speed"_a = doubles(m.speed), "relative_volume"_a = doubles(m.relative_volume));
}

// The history of `id` up to recorded step `last` (-1: all), refusing one of fewer than 2 steps
// for a trace (the trace functions need a path).
BubbleHistory path_of(const Recording& r, std::int64_t id, int last) {
  BubbleHistory h = r.history(id, last < 0 ? INT_MAX : last);
  if (h.corners_per_step.size() < 2)
    throw InvalidInput("recording: bubble " + std::to_string(id) + " has " +
                       std::to_string(h.corners_per_step.size()) +
                       " recorded steps; a trace needs at least 2");
  return h;
}

py::dict step_dict(const Recording& r, int k) {
  const RecordedStep s = r.step(k);
  const auto n = static_cast<py::ssize_t>(s.size());
  py::array_t<std::int64_t> ids(n), parents(n), erosions(n);
  py::array_t<double> cells({n, py::ssize_t{8}, py::ssize_t{3}}), volume(n), relative(n), speed(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const RecordedBubble& b = s[static_cast<std::size_t>(i)];
    ids.mutable_data()[i] = b.id;
    parents.mutable_data()[i] = b.parent;
    erosions.mutable_data()[i] = b.erosions;
    for (int c = 0; c < 8; ++c)
      for (int x = 0; x < 3; ++x) cells.mutable_data()[24 * i + 3 * c + x] = b.cell.corners[c][x];
    volume.mutable_data()[i] = b.volume;
    relative.mutable_data()[i] = b.relative_volume();
    speed.mutable_data()[i] = b.speed;
  }
  return py::dict("step"_a = r.step_index(k), "time"_a = r.time(k), "ids"_a = ids,
                  "parents"_a = parents, "erosions"_a = erosions, "cells"_a = cells,
                  "volume"_a = volume, "relative_volume"_a = relative, "speed"_a = speed);
}

}  // namespace

void bind_recording(py::module_& m) {
  py::class_<Recording>(
      m, "Recording",
      "Every recorded step's live bubbles, stored once (flow/recording.h): call record(sim) after "
      "the seeds and after each step; histories and traces are read from it.")
      .def(py::init<>())
      .def(
          "record",
          [](Recording& r, SimulationHandle& s) {
            auto held = lock(s);
            r.record(*s.sim);
          },
          "simulation"_a,
          "Appends the simulation's current step (InvalidInput if that step is already recorded).")
      .def("__len__", &Recording::size)
      .def_property_readonly("bubble_count", &Recording::bubble_count,
                             "Recorded bubbles over all steps.")
      .def("step", &step_dict, "k"_a,
           "Recorded step k as a dict: step, time, and per live bubble (ascending id) ids, "
           "parents, erosions, cells (n, 8, 3), volume, relative_volume, speed.")
      .def(
          "history",
          [](const Recording& r, std::int64_t id, int last) {
            return history_dict(r.history(id, last < 0 ? INT_MAX : last));
          },
          "id"_a, "last"_a = -1,
          "Bubble `id` at every recorded step up to `last` (-1: all) where it lived: corners "
          "(n, 8, 3), time (n,), speed (n, 8), relative_volume (n,).")
      .def(
          "streamlines",
          [](const Recording& r, std::int64_t id, int last) {
            py::list out;
            for (const TracePolyline& line : streamlines(path_of(r, id, last)))
              out.append(py::dict("corner"_a = line.corner,
                                  "positions"_a = points_array(line.positions),
                                  "time"_a = doubles(line.time), "speed"_a = doubles(line.speed),
                                  "relative_volume"_a = doubles(line.relative_volume)));
            return out;
          },
          "id"_a, "last"_a = -1, "The 8 corner paths of bubble `id`, corner c at index c.")
      .def(
          "stream_ribbon",
          [](const Recording& r, std::int64_t id, int a, int b, int last) {
            return mesh_dict(stream_ribbon(path_of(r, id, last), a, b));
          },
          "id"_a, "a"_a, "b"_a, "last"_a = -1,
          "The ribbon between corners a and b (a hex edge) of bubble `id`: positions, "
          "triangles, time, speed, relative_volume.")
      .def(
          "stream_tube",
          [](const Recording& r, std::int64_t id, int face, int last) {
            return mesh_dict(stream_tube(path_of(r, id, last), face));
          },
          "id"_a, "face"_a, "last"_a = -1,
          "The stream tube of hex face 0..5 of bubble `id` (open, outward): positions, "
          "triangles, time, speed, relative_volume.");
}

}  // namespace bubbles::python
