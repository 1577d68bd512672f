#pragma once
// A population of stream bubbles advected in lock-step through a steady field, with their life
// cycle (paper §3-4; docs/lifecycle.md): erosion against obstacles and invalid
// data, split at obstacles, break of over-stretched bubbles, retirement on leaving the domain,
// extinction. Every bubble has an id, a parent id, birth and end steps; every life-cycle
// operation is an Event with the step, the time and the place. Bubbles never merge; they may
// intersect (§4).
//
// Determinism: step() runs the advection and the per-bubble life cycle in parallel (oneTBB) but
// merges the outcomes in bubble order, so ids, events and positions are identical for any
// thread count, serial included.
//
// The exact rules are in docs/lifecycle.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flow/field.h"
#include "flow/integrate.h"
#include "flow/lifecycle.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"
#include "geometry/surface.h"

namespace bubbles::flow {

enum class EventKind : std::uint8_t {
  seed,        ///< a bubble was added by add_seed()
  erode,       ///< corners were moved out of an obstacle or invalid data (detail: corner mask)
  split,       ///< the bubble met an obstacle with all corners valid; it ended, children born
  break_,      ///< the bubble was cut in half (§3.2); it ended, two children born
  extinguish,  ///< all 8 corners were inside an obstacle / invalid data, or the cell collapsed
  leave,       ///< a corner left the domain through an open boundary: the bubble is retired
};
const char* to_string(EventKind kind);

/// Why a bubble stopped (Bubble::end_reason); `alive` while it lives.
enum class EndReason : std::uint8_t { alive, split, broken, extinguished, left_domain, collapsed };
const char* to_string(EndReason reason);

struct Event {
  EventKind kind = EventKind::seed;
  int step = 0;     ///< the step during which it happened (0 for seeds)
  double time = 0;  ///< step * dt
  std::int64_t bubble = -1;
  std::array<std::int64_t, 2> children{-1, -1};  ///< split / break: the new bubbles (-1: none)
  Vec3 place = Vec3::Zero();                     ///< the bubble's corner centroid at the event
  std::uint32_t detail = 0;  ///< erode: bit i = corner i moved; extinguish: EndReason
};

struct Bubble {
  std::int64_t id = -1;      ///< its index in Simulation::bubbles()
  std::int64_t parent = -1;  ///< -1 for seeds
  std::string name;          ///< the seed's name; children get "<parent>.0" / "<parent>.1"
  int birth_step = 0;
  int end_step = -1;  ///< -1 while alive
  EndReason end_reason = EndReason::alive;
  HexCell cell;  ///< the current (or last) corners
  /// Reference volume for V/V0: the seed's volume; a child gets its parent's V0 times the
  /// child's share of the parent's volume, so V/V0 is continuous across splits and breaks.
  double initial_volume = 0;
  double volume = 0;  ///< flow::volume(cell), updated every step
  double speed = 0;   ///< mean corner speed at the current positions (NaN when none is valid)
  std::array<double, 8> corner_speed{};
  int erosions = 0;  ///< erode events of this bubble so far
  bool alive() const { return end_reason == EndReason::alive; }
  double relative_volume() const { return volume / initial_volume; }
};

struct SimulationOptions {
  Method method = Method::rk4;
  double dt = 0.01;  ///< fixed step, > 0
  bool erode = true;
  ErodeOptions erode_options;
  /// Split at obstacles (§3.1.2). Needs obstacle meshes (add_obstacle); without one, a cell
  /// that meets the field's own invalid region only erodes.
  bool split = true;
  SplitOptions split_options;
  /// The walls of a gridded field (flow/grid_walls.h) become an obstacle named "walls", first in
  /// obstacles(): bubbles split at them and erode against their faces as at a mesh, on top of
  /// the erosion of corners that the field reports inside a wall (docs/lifecycle.md, walls).
  bool wall_obstacles = true;
  bool break_enabled = false;  ///< §3.2, off by default as in the paper's Fig. 13
  BreakOptions break_options;
  /// No break (nor split into two) once this many bubbles are alive: a runaway cascade stops.
  int max_bubbles = 100000;
  int threads = 0;  ///< oneTBB worker threads; 0 = all cores
};

class Simulation {
 public:
  /// The field is shared (scenes and viewers keep it too). Throws InvalidInput for bad options (dt
  /// not finite and > 0, negative thresholds, ...), naming the option.
  explicit Simulation(std::shared_ptr<const VectorField> field, SimulationOptions options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Obstacle meshes in the flow: corners inside one are eroded (lifecycle erode()), cells that
  /// meet one with all corners outside are split. Add before the first step. obstacles() holds
  /// the field's walls first when SimulationOptions::wall_obstacles made them one.
  void add_obstacle(std::shared_ptr<const geometry::Obstacle> obstacle);

  /// Adds a seed bubble born at the current step. check_seed() runs first (against the field and
  /// every obstacle): a seed outside the domain or inside an obstacle throws InvalidInput
  /// naming it. Returns the new id.
  std::int64_t add_seed(const HexCell& cell, const std::string& name);

  /// Advances every live bubble by one dt, then applies the life cycle (docs/lifecycle.md).
  void step();
  /// step() for one part of a population partitioned over several simulations (bubbles never
  /// interact, so each part can advance alone): `population` is the number of live bubbles of
  /// the whole population at the start of the step, this simulation's included, and
  /// options.max_bubbles is counted against it, so that the parts together make exactly the
  /// bubbles one simulation of the whole would. step() is step(alive().size()). Throws
  /// InvalidInput when `population` is below alive().size().
  void step(std::int64_t population);
  /// step() n times.
  void run(int n);

  int step_index() const;  ///< steps done
  double time() const;     ///< step_index() * dt
  const SimulationOptions& options() const;
  const VectorField& field() const;
  const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles() const;

  /// Every bubble ever, alive or ended, indexed by id.
  const std::vector<Bubble>& bubbles() const;
  /// Ids of the live bubbles, ascending.
  const std::vector<std::int64_t>& alive() const;
  /// Every event so far, in order. Histories of corners are not kept here: record the steps
  /// wanted with flow::Recording (flow/recording.h).
  const std::vector<Event>& events() const;
  /// Sum of the live bubbles' volumes.
  double total_volume() const;

  /// The surfaces of the live bubbles, in alive() order, built in parallel with one workspace
  /// per thread (reused across calls: no allocation once warm), each by flow::bubble_surface:
  /// a bubble whose cell cannot be faired gets its control surface and status must_break.
  void build_surfaces(const geometry::SurfaceOptions& options,
                      std::vector<geometry::Surface>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bubbles::flow
