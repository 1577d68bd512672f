// Builds the concave preset's bubble, verifies it exactly, writes it and reads it back, and
// advects a seed through an analytic field: the installed headers and libraries at work.
#include <bubbles/flow/analytic.h>
#include <bubbles/flow/seeds.h>
#include <bubbles/flow/simulation.h>
#include <bubbles/geometry/surface.h>
#include <bubbles/geometry/verify.h>
#include <bubbles/io/mesh_io.h>

#include <cstdio>

int main(int argc, char** argv) {
  namespace g = bubbles::geometry;
  const g::HexCell cell = g::preset_cell("concave", 1);
  const g::Surface s = g::make_surface(cell, g::SurfaceOptions{});
  // Its own triangles if adaptive subdivision (the default) refined it, else depth 2's.
  const g::VerifyReport r = g::verify_surface(s.positions, g::surface_triangles(s), cell);
  const char* out = argc > 1 ? argv[1] : "consumer.ply";
  bubbles::io::write_surface(out, s);
  const bubbles::io::MeshData back = bubbles::io::read_mesh(out);
  bubbles::flow::Simulation sim(bubbles::flow::make_analytic_field("uniform"));
  sim.add_seed(bubbles::flow::seed_box({g::Vec3(0, 0, 0), g::Vec3::Constant(0.5)}), "one");
  sim.run(10);
  std::printf("consumer: %zu vertices, %s, read back %zu, %zu bubbles after %d steps\n",
              s.positions.size(), r.valid() ? "valid" : "INVALID", back.positions.size(),
              sim.alive().size(), sim.step_index());
  return r.valid() && back.positions == s.positions && sim.alive().size() == 1 ? 0 : 1;
}
