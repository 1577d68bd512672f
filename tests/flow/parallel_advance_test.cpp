// Parallel lock-step advection (flow/parallel_advance): bit-identical to the serial advance() for
// 1, 2 and 3 threads and several chunkings, on a uniform grid field with points leaving the grid,
// on an analytic field with points inside its obstacle, and on a curvilinear grid with hints;
// the chunking arithmetic and the option checks.
#include "flow/parallel_advance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "geometry/exceptions.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

Vec3 swirl(const Vec3& p) {
  return Vec3(-p.y() - 0.1 * p.x(), p.x() - 0.1 * p.y(), 0.1 + 0.2 * p.z() + 0.1 * p.x() * p.x());
}

// 17^3 points on [-1, 1]^3.
UniformGridField uniform_swirl() {
  const int n = 17;
  const Vec3 origin(-1, -1, -1), spacing = Vec3::Constant(2.0 / (n - 1));
  std::vector<Vec3> v;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v.push_back(swirl(origin + Vec3(i, j, k).cwiseProduct(spacing)));
  return UniformGridField({n, n, n}, origin, spacing, std::move(v));
}

// A curvilinear grid on a sheared, bent box around [-1, 1]^3, so location needs the cell walk.
CurvilinearGridField curvilinear_swirl() {
  const int n = 13;
  std::vector<Vec3> pts, v;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = -1 + 2.0 * i / (n - 1), y = -1 + 2.0 * j / (n - 1),
                     z = -1 + 2.0 * k / (n - 1);
        const Vec3 p(x + 0.05 * std::sin(2 * y), y + 0.05 * std::sin(2 * z + x), z + 0.1 * x * y);
        pts.push_back(p);
        v.push_back(swirl(p));
      }
  return CurvilinearGridField({n, n, n}, std::move(pts), std::move(v));
}

// Random points in [-lo, lo]^3: some near the edge leave a [-1, 1]^3 grid within a few steps.
std::vector<Vec3> random_points(std::size_t count, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Vec3> out(count);
  for (Vec3& p : out) p = Vec3(u(rng), u(rng), u(rng));
  return out;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
}

struct Trajectory {
  std::vector<Vec3> points;
  std::vector<Validity> validity;
  std::vector<std::int64_t> hints;
};

// `steps` steps of `method` from `start`, serially or in parallel; hints when `with_hints`.
Trajectory run_serial(const VectorField& f, Method method, double dt, int steps,
                      const std::vector<Vec3>& start, bool with_hints) {
  Trajectory r{start, std::vector<Validity>(start.size()), {}};
  if (with_hints) r.hints.assign(start.size(), -1);
  IntegratorWorkspace w;
  for (int s = 0; s < steps; ++s)
    advance(f, method, dt, r.points.data(), r.points.size(), r.validity.data(), w,
            with_hints ? r.hints.data() : nullptr);
  return r;
}

Trajectory run_parallel(const VectorField& f, Method method, double dt, int steps,
                        const std::vector<Vec3>& start, bool with_hints, ParallelOptions o) {
  Trajectory r{start, std::vector<Validity>(start.size()), {}};
  if (with_hints) r.hints.assign(start.size(), -1);
  AdvanceWorkspace w(o);
  for (int s = 0; s < steps; ++s)
    advance_parallel(f, method, dt, r.points.data(), r.points.size(), r.validity.data(), w,
                     with_hints ? r.hints.data() : nullptr);
  return r;
}

// Small chunks and blocks, so that a batch of a few thousand points is cut many ways, with
// uneven sizes (the batch sizes below are not multiples of them).
ParallelOptions small_chunks(int threads) {
  ParallelOptions o;
  o.threads.value = threads;
  o.min_chunk = 97;
  o.block = 61;
  return o;
}

void expect_identical(const Trajectory& serial, const Trajectory& parallel) {
  EXPECT_TRUE(same_bits(serial.points, parallel.points));
  EXPECT_EQ(serial.validity, parallel.validity);
  EXPECT_EQ(serial.hints, parallel.hints);
}

std::size_t count_of(const std::vector<Validity>& v, Validity what) {
  return static_cast<std::size_t>(std::count(v.begin(), v.end(), what));
}

}  // namespace

TEST(ParallelAdvance, UniformGridBitIdenticalWithPointsLeaving) {
  const UniformGridField f = uniform_swirl();
  const auto start = random_points(3001, 1.05, 1);  // some start outside, more leave
  for (Method m : {Method::euler, Method::rk2, Method::rk4}) {
    const Trajectory serial = run_serial(f, m, 0.05, 12, start, false);
    // The case is not trivial: valid and invalid points both occur.
    ASSERT_GT(count_of(serial.validity, Validity::outside_domain), 50u);
    ASSERT_GT(count_of(serial.validity, Validity::valid), 1500u);
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(std::string(to_string(m)) + ", threads " + std::to_string(threads));
      expect_identical(serial, run_parallel(f, m, 0.05, 12, start, false, small_chunks(threads)));
      ParallelOptions defaults;
      defaults.threads.value = threads;
      expect_identical(serial, run_parallel(f, m, 0.05, 12, start, false, defaults));
    }
  }
}

TEST(ParallelAdvance, AnalyticFieldBitIdenticalWithObstacle) {
  // Points inside the sphere are inside_obstacle, and points flowing onto it become so.
  const StokesSphereField f;
  auto start = random_points(2500, 3.0, 2);
  const Trajectory serial = run_serial(f, Method::rk4, 0.1, 10, start, false);
  ASSERT_GT(count_of(serial.validity, Validity::inside_obstacle), 20u);
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    expect_identical(serial,
                     run_parallel(f, Method::rk4, 0.1, 10, start, false, small_chunks(threads)));
  }
}

TEST(ParallelAdvance, CurvilinearGridBitIdenticalWithHints) {
  const CurvilinearGridField f = curvilinear_swirl();
  const auto start = random_points(1777, 0.95, 3);
  const Trajectory serial = run_serial(f, Method::rk4, 0.05, 8, start, true);
  ASSERT_GT(count_of(serial.validity, Validity::valid), 1000u);
  ASSERT_GT(count_of(serial.validity, Validity::outside_domain), 5u);
  // Hints were written: every valid point holds the cell it was last found in.
  std::size_t hinted = 0;
  for (std::size_t i = 0; i < serial.hints.size(); ++i) hinted += serial.hints[i] >= 0;
  ASSERT_GE(hinted, count_of(serial.validity, Validity::valid));
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    expect_identical(serial,
                     run_parallel(f, Method::rk4, 0.05, 8, start, true, small_chunks(threads)));
  }
}

TEST(ParallelAdvance, ChangingBatchSizesReuseTheWorkspace) {
  const UniformGridField f = uniform_swirl();
  AdvanceWorkspace w(small_chunks(3));
  IntegratorWorkspace serial_w;
  for (std::size_t n : {5u, 1000u, 193u, 0u, 2400u, 1u}) {
    auto a = random_points(n, 0.9, static_cast<unsigned>(n));
    auto b = a;
    std::vector<Validity> va(n), vb(n);
    advance(f, Method::rk4, 0.03, a.data(), n, va.data(), serial_w);
    advance_parallel(f, Method::rk4, 0.03, b.data(), n, vb.data(), w);
    EXPECT_TRUE(same_bits(a, b)) << n << " points";
    EXPECT_EQ(va, vb) << n << " points";
  }
}

TEST(ParallelAdvance, ChunkCount) {
  ParallelOptions o;
  o.threads.value = 2;
  o.min_chunk = 100;
  o.chunks_per_thread = 4;
  const AdvanceWorkspace w(o);
  EXPECT_EQ(w.threads(), 2);
  EXPECT_EQ(w.chunk_count(0), 1u);
  EXPECT_EQ(w.chunk_count(199), 1u);  // below 2 min_chunk: serial
  EXPECT_EQ(w.chunk_count(200), 2u);
  EXPECT_EQ(w.chunk_count(799), 7u);  // no chunk below min_chunk
  EXPECT_EQ(w.chunk_count(100000), 8u);
  o.threads.value = 1;
  EXPECT_EQ(AdvanceWorkspace(o).chunk_count(100000), 1u);
}

TEST(ParallelAdvance, ThreadCountAndOptionErrors) {
  EXPECT_EQ(ThreadCount{3}.resolve(), 3);
  EXPECT_GE(ThreadCount{0}.resolve(), 1);
  EXPECT_THROW(ThreadCount{-1}.resolve(), InvalidInput);
  ParallelOptions o;
  o.block = 0;
  EXPECT_THROW(AdvanceWorkspace{o}, InvalidInput);
  o = {};
  o.min_chunk = 0;
  EXPECT_THROW(AdvanceWorkspace{o}, InvalidInput);
  o = {};
  o.chunks_per_thread = 0;
  EXPECT_THROW(AdvanceWorkspace{o}, InvalidInput);
  o = {};
  o.threads.value = -2;
  EXPECT_THROW(AdvanceWorkspace{o}, InvalidInput);
}
