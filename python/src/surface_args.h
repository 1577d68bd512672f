#pragma once
// The keyword arguments of geometry::SurfaceOptions, shared by bubbles.surface() and
// Simulation.surfaces(): one keyword per field, with the C++ default (from a default-constructed
// SurfaceOptions, so the two can never drift apart). `lambda` is a Python keyword, hence lambda_.
#include <pybind11/pybind11.h>

#include <string>

#include "geometry/surface.h"

namespace bubbles::python {

/// "reflex-hex-edges", "concave-skeleton", "none".
std::string hard_rule_name(geometry::HardRule rule);
geometry::HardRule parse_hard_rule(const std::string& name);

/// The adaptive keywords (geometry::AdaptiveOptions): adaptive, max_triangles,
/// adaptive_threshold_deg, adaptive_rounds, adaptive_radial_iterations.
struct AdaptiveArgs {
  bool enabled;
  int max_triangles;
  double threshold_deg;
  int rounds;
  int radial_iterations;
};

/// Builds the options; the adaptive values are checked by the library's own rules even when
/// `adaptive` is off (InvalidInput naming the keyword). `observer` is None or a callable(level, pass, positions) that is called
/// with the GIL held and a copy of the level's live positions.
geometry::SurfaceOptions surface_options(int depth, const std::string& fairing,
                                         int iterations_per_level, int final_iterations,
                                         int finishing_pairs, double finishing_lambda,
                                         double finishing_mu, bool normalised_frame,
                                         int radial_iterations, double radial_threshold_deg,
                                         double radial_volume_weight,
                                         double radial_volume_weight_hard,
                                         double radial_volume_floor,
                                         double radial_volume_weight_floor, int refinish_rounds,
                                         double refinish_threshold_deg, double sliver_edge_ratio,
                                         double lambda,
                                         bool hibernate_face_centres,
                                         const std::string& hard_rule, double containment_margin,
                                         const AdaptiveArgs& adaptive, pybind11::object observer);

inline const geometry::SurfaceOptions kSurfaceDefaults{};

}  // namespace bubbles::python

// The keyword list in SurfaceOptions order (after the positional arguments of each function).
#define BUBBLES_SURFACE_KWARGS                                                                  \
  pybind11::arg("depth") = ::bubbles::python::kSurfaceDefaults.depth,                          \
  pybind11::arg("fairing") =                                                                   \
      std::string(::bubbles::geometry::to_string(::bubbles::python::kSurfaceDefaults.fairing)), \
  pybind11::arg("iterations_per_level") = ::bubbles::python::kSurfaceDefaults.iterations_per_level, \
  pybind11::arg("final_iterations") = ::bubbles::python::kSurfaceDefaults.final_iterations,    \
  pybind11::arg("finishing_pairs") = ::bubbles::python::kSurfaceDefaults.finishing_pairs,      \
  pybind11::arg("finishing_lambda") = ::bubbles::python::kSurfaceDefaults.finishing_lambda,    \
  pybind11::arg("finishing_mu") = ::bubbles::python::kSurfaceDefaults.finishing_mu,            \
  pybind11::arg("normalised_frame") = ::bubbles::python::kSurfaceDefaults.normalised_frame,    \
  pybind11::arg("radial_iterations") = ::bubbles::python::kSurfaceDefaults.radial_iterations,  \
  pybind11::arg("radial_threshold_deg") =                                                      \
      ::bubbles::python::kSurfaceDefaults.radial_threshold_deg,                                \
  pybind11::arg("radial_volume_weight") =                                                      \
      ::bubbles::python::kSurfaceDefaults.radial_volume_weight,                                \
  pybind11::arg("radial_volume_weight_hard") =                                                 \
      ::bubbles::python::kSurfaceDefaults.radial_volume_weight_hard,                           \
  pybind11::arg("radial_volume_floor") =                                                       \
      ::bubbles::python::kSurfaceDefaults.radial_volume_floor,                                 \
  pybind11::arg("radial_volume_weight_floor") =                                                \
      ::bubbles::python::kSurfaceDefaults.radial_volume_weight_floor,                          \
  pybind11::arg("refinish_rounds") = ::bubbles::python::kSurfaceDefaults.refinish_rounds,      \
  pybind11::arg("refinish_threshold_deg") =                                                    \
      ::bubbles::python::kSurfaceDefaults.refinish_threshold_deg,                              \
  pybind11::arg("sliver_edge_ratio") = ::bubbles::python::kSurfaceDefaults.sliver_edge_ratio,  \
  pybind11::arg("lambda_") = ::bubbles::python::kSurfaceDefaults.lambda,                       \
  pybind11::arg("hibernate_face_centres") =                                                    \
      ::bubbles::python::kSurfaceDefaults.hibernate_face_centres,                              \
  pybind11::arg("hard_rule") =                                                                 \
      ::bubbles::python::hard_rule_name(::bubbles::python::kSurfaceDefaults.hard_rule),        \
  pybind11::arg("containment_margin") = ::bubbles::python::kSurfaceDefaults.containment_margin, \
  pybind11::arg("adaptive") = ::bubbles::python::kSurfaceDefaults.adaptive.enabled,           \
  pybind11::arg("max_triangles") = ::bubbles::python::kSurfaceDefaults.adaptive.max_triangles, \
  pybind11::arg("adaptive_threshold_deg") =                                                    \
      ::bubbles::python::kSurfaceDefaults.adaptive.angle_threshold_deg,                        \
  pybind11::arg("adaptive_rounds") = ::bubbles::python::kSurfaceDefaults.adaptive.rounds,      \
  pybind11::arg("adaptive_radial_iterations") =                                                \
      ::bubbles::python::kSurfaceDefaults.adaptive.radial_iterations,                          \
  pybind11::arg("observer") = pybind11::none()

// The C++ parameter list matching BUBBLES_SURFACE_KWARGS (after the positional arguments), and
// the call of surface_options() with those names.
#define BUBBLES_SURFACE_PARAMS                                                                  \
  int depth, const std::string &fairing, int iterations_per_level, int final_iterations,      \
      int finishing_pairs, double finishing_lambda, double finishing_mu, bool frame, int radial, \
      double radial_threshold, double radial_weight, double radial_weight_hard,              \
      double volume_floor, double volume_weight_floor, int refinish, double refinish_threshold, \
      double sliver,                                                                           \
      double lambda,                                                                           \
      bool hibernate, const std::string &hard_rule, double margin, bool adaptive,              \
      int max_triangles, double adaptive_threshold, int adaptive_rounds, int adaptive_radial
#define BUBBLES_SURFACE_OPTIONS(observer)                                                       \
  ::bubbles::python::surface_options(                                                           \
      depth, fairing, iterations_per_level, final_iterations, finishing_pairs, finishing_lambda, \
      finishing_mu, frame, radial, radial_threshold, radial_weight, radial_weight_hard,            \
      volume_floor, volume_weight_floor, refinish, refinish_threshold, sliver,                                                                                  \
      lambda, hibernate,                                                                        \
      hard_rule, margin,                                                                        \
      ::bubbles::python::AdaptiveArgs{adaptive, max_triangles, adaptive_threshold,              \
                                      adaptive_rounds, adaptive_radial},                        \
      observer)
