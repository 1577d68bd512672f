#include "flow/simulation.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "flow/bubble_surface.h"
#include "flow/grid_walls.h"
#include "flow/scalars.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"

namespace bubbles::flow {

const char* to_string(EventKind kind) {
  switch (kind) {
    case EventKind::seed:
      return "seed";
    case EventKind::erode:
      return "erode";
    case EventKind::split:
      return "split";
    case EventKind::break_:
      return "break";
    case EventKind::extinguish:
      return "extinguish";
    case EventKind::leave:
      return "leave";
  }
  return "?";
}

const char* to_string(EndReason reason) {
  switch (reason) {
    case EndReason::alive:
      return "alive";
    case EndReason::split:
      return "split";
    case EndReason::broken:
      return "broken";
    case EndReason::extinguished:
      return "extinguished";
    case EndReason::left_domain:
      return "left_domain";
    case EndReason::collapsed:
      return "collapsed";
  }
  return "?";
}

namespace {

using geometry::Obstacle;

void check_options(const SimulationOptions& o) {
  auto bad = [](const std::string& what) { throw InvalidInput("simulation options: " + what); };
  if (!(std::isfinite(o.dt) && o.dt > 0))
    bad("dt must be finite and > 0, got " + std::to_string(o.dt));
  if (!(std::isfinite(o.erode_options.clearance) && o.erode_options.clearance > 0))
    bad("erode.clearance must be finite and > 0");
  if (o.erode_options.max_iterations < 1) bad("erode.max_iterations must be at least 1");
  if (!(std::isfinite(o.split_options.clearance) && o.split_options.clearance >= 0))
    bad("split.clearance must be finite and >= 0");
  if (!(o.split_options.min_child_fraction >= 0 && o.split_options.min_child_fraction < 1))
    bad("split.min_child_fraction must be in [0, 1)");
  if (!(o.break_options.min_size >= 0)) bad("break.min_size must be >= 0");
  if (!(o.break_options.max_aspect_ratio >= 1)) bad("break.max_aspect_ratio must be >= 1");
  if (o.max_bubbles < 1) bad("max_bubbles must be at least 1");
  if (o.threads < 0) bad("threads must be >= 0 (0 = all cores)");
}

Vec3 centroid(const HexCell& c) {
  Vec3 s = Vec3::Zero();
  for (const Vec3& p : c.corners) s += p;
  return s / 8.0;
}

// Axis-aligned overlap of the cell's corners (its bounding volume is inside their hull) with an
// obstacle's box: a cheap reject before the exact CGAL queries. A grid's walls span the domain,
// so for them the box says little; the hull also lies in the ball about the corner centroid
// through the farthest corner, and a wall farther than that from the centroid cannot meet it.
// Walls only: a cell wholly inside a closed obstacle is also far from its surface yet must be
// eroded away, while one wholly behind a wall is invalid data, which the field erodes.
bool may_meet(const HexCell& c, const Obstacle& o) {
  const geometry::ObstacleBounds b = o.bounds();
  Vec3 lo = c.corners[0], hi = c.corners[0];
  for (const Vec3& p : c.corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!((lo.array() <= b.hi.array()).all() && (hi.array() >= b.lo.array()).all())) return false;
  if (!o.is_wall()) return true;
  const Vec3 m = centroid(c);
  double radius = 0;
  for (const Vec3& p : c.corners) radius = std::max(radius, (p - m).norm());
  return o.distance(m) <= radius * (1 + 1e-9) + 1e-300;
}

// Degenerate or inverted (the cheap half of geometry::check_cell; a twisted cell lives on and its
// surface reports SurfaceStatus::must_break, see docs/lifecycle.md).
bool collapsed(const HexCell& c) {
  Vec3 lo = c.corners[0], hi = c.corners[0];
  for (const Vec3& p : c.corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm();
  return !(volume(c) > geometry::CellCheckOptions{}.degenerate_tolerance * diag * diag * diag);
}

// What happened to one bubble during a step, computed in parallel and merged in bubble order.
struct Outcome {
  HexCell cell;
  EndReason end = EndReason::alive;
  std::uint8_t eroded = 0;  // corners moved by erosion
  int children = 0;
  EventKind child_event = EventKind::split;
  std::array<HexCell, 2> child_cells;
  std::array<double, 8> speed{};
  std::array<std::array<double, 8>, 2> child_speed{};
  double volume = 0;
  std::array<double, 2> child_volume{};
};

struct ThreadScratch {
  IntegratorWorkspace integrator;
};

}  // namespace

struct Simulation::Impl {
  std::shared_ptr<const VectorField> field;
  SimulationOptions options;
  std::vector<std::shared_ptr<const Obstacle>> obstacles;
  std::vector<Bubble> bubbles;
  std::vector<std::array<std::int64_t, 8>> hints;  // per bubble id
  std::vector<std::int64_t> alive;
  std::vector<Event> events;
  std::vector<Outcome> outcomes;  // per alive slot, reused
  std::vector<std::int64_t> next_alive;
  int step = 0;
  mutable tbb::task_arena arena;
  tbb::enumerable_thread_specific<ThreadScratch> scratch;
  mutable tbb::enumerable_thread_specific<geometry::SurfaceWorkspace> surface_scratch;

  void corner_speeds(const HexCell& cell, std::array<std::int64_t, 8>& h,
                     std::array<double, 8>& out) const {
    std::array<Vec3, 8> v;
    std::array<Validity, 8> val;
    field->sample(cell.corners.data(), 8, v.data(), val.data(), h.data());
    for (int i = 0; i < 8; ++i)
      out[i] = val[i] == Validity::valid ? v[i].norm() : std::numeric_limits<double>::quiet_NaN();
  }

  static double mean_of(const std::array<double, 8>& s) {
    double sum = 0;
    int n = 0;
    for (double x : s)
      if (std::isfinite(x)) {
        sum += x;
        ++n;
      }
    return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
  }

  std::int64_t add_bubble(const HexCell& cell, std::int64_t parent, std::string name, double v0,
                          const std::array<std::int64_t, 8>& h, const std::array<double, 8>& speed,
                          double volume) {
    Bubble b;
    b.id = static_cast<std::int64_t>(bubbles.size());
    b.parent = parent;
    b.name = std::move(name);
    b.birth_step = step;
    b.cell = cell;
    b.initial_volume = v0;
    b.volume = volume;
    b.corner_speed = speed;
    b.speed = mean_of(speed);
    bubbles.push_back(std::move(b));
    hints.push_back(h);
    return bubbles.back().id;
  }

  void process(std::int64_t id, bool allow_new, Outcome& out, ThreadScratch& ts);
  void merge(bool allow_new);
};

void Simulation::Impl::process(std::int64_t id, bool allow_new, Outcome& out, ThreadScratch& ts) {
  const Bubble& b = bubbles[id];
  std::array<std::int64_t, 8>& h = hints[id];
  out = Outcome{};
  HexCell cell = b.cell;
  std::array<Validity, 8> val;
  advance(*field, options.method, options.dt, cell.corners.data(), 8, val.data(), ts.integrator,
          h.data());

  // A corner whose stages met invalid data falls back to an explicit Euler step from its valid
  // start: it is accepted when valid, retires the bubble when outside the domain, and is eroded
  // when inside an obstacle or blanked (docs/lifecycle.md).
  std::uint8_t invalid = 0;
  bool leaves = false;
  for (int i = 0; i < 8; ++i) {
    if (val[i] == Validity::valid) continue;
    Vec3 v;
    Validity start;
    field->sample(&b.cell.corners[i], 1, &v, &start, &h[i]);
    if (start != Validity::valid) {
      // The start itself is no longer valid data (e.g. an eroded corner on a rounding edge).
      if (start == Validity::outside_domain) leaves = true;
      invalid = static_cast<std::uint8_t>(invalid | (1u << i));
      continue;
    }
    const Vec3 euler = b.cell.corners[i] + options.dt * v;
    Validity end;
    Vec3 ve;
    field->sample(&euler, 1, &ve, &end, &h[i]);
    cell.corners[i] = euler;
    if (end == Validity::outside_domain)
      leaves = true;
    else if (end != Validity::valid)
      invalid = static_cast<std::uint8_t>(invalid | (1u << i));
  }
  if (leaves) {
    out.cell = cell;
    out.end = EndReason::left_domain;
    return;
  }
  if (invalid) {
    if (options.erode) {
      const ErodeResult r = erode_in_field(cell, invalid, *field);
      if (r.extinguished || r.still_inside > 0) {
        out.cell = cell;
        out.end = EndReason::extinguished;
        return;
      }
      out.eroded |= r.moved_mask;
    } else {
      // Without erosion a corner that would enter invalid data waits where it was.
      for (int i = 0; i < 8; ++i)
        if ((invalid >> i) & 1u) cell.corners[i] = b.cell.corners[i];
    }
  }

  // Obstacle meshes: erosion of corners inside, then the split test for cells meeting one.
  for (const auto& o : obstacles) {
    if (!may_meet(cell, *o)) continue;
    std::uint8_t inside = 0;
    for (int i = 0; i < 8; ++i)
      if (o->inside(cell.corners[i])) inside = static_cast<std::uint8_t>(inside | (1u << i));
    if (!inside) continue;
    if (!options.erode) {
      for (int i = 0; i < 8; ++i)
        if ((inside >> i) & 1u) cell.corners[i] = b.cell.corners[i];
      continue;
    }
    const ErodeResult r = erode(cell, *o, options.erode_options);
    if (r.extinguished || r.still_inside > 0) {
      out.cell = cell;
      out.end = EndReason::extinguished;
      return;
    }
    out.eroded |= r.moved_mask;
  }
  // Numerical guard: a non-finite corner (a field that is valid but singular, e.g. a point
  // vortex's core) never enters a bubble; it ends collapsed with its last finite cell.
  bool finite = true;
  for (const Vec3& p : cell.corners) finite = finite && p.allFinite();
  if (!finite || collapsed(cell)) {
    out.cell = finite ? cell : b.cell;
    out.end = EndReason::collapsed;
    return;
  }
  out.cell = cell;
  out.volume = volume(cell);

  if (options.split) {
    for (const auto& o : obstacles) {
      if (!may_meet(cell, *o) || !o->intersects_hex(cell.corners)) continue;
      const SplitResult s = split_at_obstacle(cell, *o, options.split_options);
      if (s.children == 0) {
        out.end = EndReason::extinguished;
        return;
      }
      // Over the bubble limit a split keeps only its larger child.
      int n = s.children;
      int first = 0;
      if (n == 2 && !allow_new) {
        n = 1;
        first = volume(s.cells[1]) > volume(s.cells[0]) ? 1 : 0;
      }
      out.end = EndReason::split;
      out.child_event = EventKind::split;
      out.children = n;
      for (int k = 0; k < n; ++k) out.child_cells[k] = s.cells[first + k];
      break;
    }
  }
  if (out.end == EndReason::alive && options.break_enabled && allow_new &&
      should_break(cell, options.break_options)) {
    out.end = EndReason::broken;
    out.child_event = EventKind::break_;
    out.children = 2;
    out.child_cells = break_in_half(cell);
  }
  if (out.end == EndReason::alive) {
    corner_speeds(out.cell, h, out.speed);
  } else {
    std::array<std::int64_t, 8> hc = h;
    for (int k = 0; k < out.children; ++k) {
      corner_speeds(out.child_cells[k], hc, out.child_speed[k]);
      out.child_volume[k] = volume(out.child_cells[k]);
    }
  }
}

void Simulation::Impl::merge(bool /*allow_new*/) {
  const double t = step * options.dt;
  std::vector<std::int64_t>& next = next_alive;  // reused: no allocation in a steady state
  next.clear();
  for (std::size_t slot = 0; slot < alive.size(); ++slot) {
    const std::int64_t id = alive[slot];
    Outcome& o = outcomes[slot];
    Bubble& b = bubbles[id];
    bool finite = true;
    for (const Vec3& p : o.cell.corners) finite = finite && p.allFinite();
    if (finite) b.cell = o.cell;  // else the bubble ends (process()) with its last finite cell
    if (o.eroded) {
      Event e;
      e.kind = EventKind::erode;
      e.step = step;
      e.time = t;
      e.bubble = id;
      e.place = centroid(b.cell);
      e.detail = o.eroded;
      events.push_back(e);
      ++b.erosions;
    }
    if (o.end == EndReason::alive) {
#ifndef NDEBUG
      for (const Vec3& p : o.cell.corners) assert(p.allFinite() && "guarded in process()");
#endif
      b.volume = o.volume;
      b.corner_speed = o.speed;
      b.speed = mean_of(o.speed);
      next.push_back(id);
      continue;
    }
    b.end_reason = o.end;
    b.end_step = step;
    if (o.end != EndReason::split && o.end != EndReason::broken) b.volume = volume(b.cell);
    Event e;
    e.step = step;
    e.time = t;
    e.bubble = id;
    e.place = centroid(b.cell);
    switch (o.end) {
      case EndReason::left_domain:
        e.kind = EventKind::leave;
        break;
      case EndReason::split:
        e.kind = EventKind::split;
        break;
      case EndReason::broken:
        e.kind = EventKind::break_;
        break;
      default:
        e.kind = EventKind::extinguish;
        e.detail = static_cast<std::uint32_t>(o.end);
    }
    // Children: V0 scaled by their share of the parent's volume keeps V/V0 continuous.
    const double parent_v = o.volume > 0 ? o.volume : volume(o.cell);
    const double v0 = bubbles[id].initial_volume;
    const std::string name = bubbles[id].name;
    const std::array<std::int64_t, 8> h = hints[id];
    for (int k = 0; k < o.children; ++k) {
      const double share = parent_v > 0 ? o.child_volume[k] / parent_v : 0.5;
      const std::int64_t c = add_bubble(o.child_cells[k], id, name + "." + std::to_string(k),
                                        v0 * share, h, o.child_speed[k], o.child_volume[k]);
      e.children[k] = c;
      next.push_back(c);
    }
    events.push_back(e);
  }
  std::sort(next.begin(), next.end());
  alive.swap(next);
}

Simulation::Simulation(std::shared_ptr<const VectorField> field, SimulationOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (!field) throw InvalidInput("simulation: no field");
  check_options(options);
  impl_->field = std::move(field);
  impl_->options = options;
  if (options.wall_obstacles) {
    if (auto walls = wall_obstacle(*impl_->field)) impl_->obstacles.push_back(std::move(walls));
  }
  if (options.threads > 0)
    impl_->arena.initialize(options.threads);
  else
    impl_->arena.initialize();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::add_obstacle(std::shared_ptr<const geometry::Obstacle> obstacle) {
  if (!obstacle) throw InvalidInput("simulation: null obstacle");
  impl_->obstacles.push_back(std::move(obstacle));
}

std::int64_t Simulation::add_seed(const HexCell& cell, const std::string& name) {
  Impl& m = *impl_;
  if (m.obstacles.empty()) check_seed(cell, *m.field, nullptr, name);
  for (const auto& o : m.obstacles) check_seed(cell, *m.field, o.get(), name);
  std::array<std::int64_t, 8> h;
  h.fill(-1);
  std::array<double, 8> speed;
  m.corner_speeds(cell, h, speed);
  const double v = volume(cell);
  const std::int64_t id = m.add_bubble(cell, -1, name, v, h, speed, v);
  m.alive.push_back(id);
  Event e;
  e.kind = EventKind::seed;
  e.step = m.step;
  e.time = m.step * m.options.dt;
  e.bubble = id;
  e.place = centroid(cell);
  m.events.push_back(e);
  return id;
}

void Simulation::step() {
  step(static_cast<std::int64_t>(impl_->alive.size()));
}

void Simulation::step(std::int64_t population) {
  Impl& m = *impl_;
  if (population < static_cast<std::int64_t>(m.alive.size())) {
    throw InvalidInput("simulation: a population of " + std::to_string(population) +
                       " is smaller than the " + std::to_string(m.alive.size()) +
                       " live bubbles of this simulation");
  }
  // Decided once per step, before any bubble moves, so that every part of a partitioned
  // population decides alike (the ParaView filter under MPI, docs/paraview.md).
  const bool allow_new = population < m.options.max_bubbles;
  m.outcomes.resize(m.alive.size());
  ++m.step;
  m.arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.alive.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        ThreadScratch& ts = m.scratch.local();
                        for (std::size_t s = r.begin(); s != r.end(); ++s)
                          m.process(m.alive[s], allow_new, m.outcomes[s], ts);
                      });
  });
  m.merge(allow_new);
}

void Simulation::run(int n) {
  for (int i = 0; i < n; ++i) step();
}

int Simulation::step_index() const {
  return impl_->step;
}
double Simulation::time() const {
  return impl_->step * impl_->options.dt;
}
const SimulationOptions& Simulation::options() const {
  return impl_->options;
}
const VectorField& Simulation::field() const {
  return *impl_->field;
}
const std::vector<std::shared_ptr<const geometry::Obstacle>>& Simulation::obstacles() const {
  return impl_->obstacles;
}
const std::vector<Bubble>& Simulation::bubbles() const {
  return impl_->bubbles;
}
const std::vector<std::int64_t>& Simulation::alive() const {
  return impl_->alive;
}
const std::vector<Event>& Simulation::events() const {
  return impl_->events;
}

double Simulation::total_volume() const {
  double s = 0;
  for (const std::int64_t id : impl_->alive) s += impl_->bubbles[id].volume;
  return s;
}

void Simulation::build_surfaces(const geometry::SurfaceOptions& options,
                                std::vector<geometry::Surface>& out) const {
  const Impl& m = *impl_;
  out.resize(m.alive.size());
  m.arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.alive.size(), 4),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        geometry::SurfaceWorkspace& ws = m.surface_scratch.local();
                        for (std::size_t s = r.begin(); s != r.end(); ++s) {
                          bubble_surface(m.bubbles[m.alive[s]].cell, options, ws, out[s]);
                        }
                      });
  });
}

}  // namespace bubbles::flow
