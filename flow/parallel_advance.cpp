#include "flow/parallel_advance.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <string>

#include "geometry/exceptions.h"

namespace bubbles::flow {

int ThreadCount::resolve() const {
  if (value < 0)
    throw InvalidInput("thread count " + std::to_string(value) +
                       " is negative (give a positive count, or 0 for all cores)");
  if (value > 0) return value;
  // oneTBB's default honours the affinity mask, so `taskset -c 0` gives 1.
  return std::max(1, tbb::info::default_concurrency());
}

struct AdvanceWorkspace::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

AdvanceWorkspace::AdvanceWorkspace(ParallelOptions options) : options_(options) {
  if (options_.block == 0) throw InvalidInput("parallel advance: block must be at least 1 point");
  if (options_.min_chunk == 0)
    throw InvalidInput("parallel advance: min_chunk must be at least 1 point");
  if (options_.chunks_per_thread < 1)
    throw InvalidInput("parallel advance: chunks_per_thread " +
                       std::to_string(options_.chunks_per_thread) + " must be at least 1");
  threads_ = options_.threads.resolve();
  if (threads_ > 1) arena_ = std::make_unique<Arena>(threads_);
}

AdvanceWorkspace::~AdvanceWorkspace() = default;
AdvanceWorkspace::AdvanceWorkspace(AdvanceWorkspace&&) noexcept = default;
AdvanceWorkspace& AdvanceWorkspace::operator=(AdvanceWorkspace&&) noexcept = default;

std::size_t AdvanceWorkspace::chunk_count(std::size_t n) const {
  if (threads_ <= 1 || n < 2 * options_.min_chunk) return 1;
  const std::size_t wanted =
      static_cast<std::size_t>(threads_) * static_cast<std::size_t>(options_.chunks_per_thread);
  return std::max<std::size_t>(1, std::min(wanted, n / options_.min_chunk));
}

namespace {

// Advance points [begin, end) block by block on one scratch workspace.
void advance_blocks(const VectorField& field, Method method, double dt, Vec3* points,
                    std::size_t begin, std::size_t end, Validity* validity, IntegratorWorkspace& w,
                    std::int64_t* hints, std::size_t block) {
  for (std::size_t b = begin; b < end; b += block) {
    const std::size_t m = std::min(block, end - b);
    advance(field, method, dt, points + b, m, validity + b, w, hints ? hints + b : nullptr);
  }
}

}  // namespace

void advance_parallel(const VectorField& field, Method method, double dt, Vec3* points,
                      std::size_t n, Validity* validity, AdvanceWorkspace& ws,
                      std::int64_t* hints) {
  if (n == 0) return;
  const std::size_t block = ws.options_.block;
  const std::size_t chunks = ws.chunk_count(n);
  if (ws.chunks_.size() < chunks) ws.chunks_.resize(chunks);
  if (chunks == 1) {
    advance_blocks(field, method, dt, points, 0, n, validity, ws.chunks_[0], hints, block);
    return;
  }
  // Chunk c is [c n / chunks, (c + 1) n / chunks): contiguous, sizes differ by at most one, and
  // it always uses workspace c, so the scratch arrays are sized once for a given batch.
  auto run = [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      const std::size_t begin = c * n / chunks, end = (c + 1) * n / chunks;
      advance_blocks(field, method, dt, points, begin, end, validity, ws.chunks_[c], hints, block);
    }
  };
  ws.arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), run,
                      tbb::simple_partitioner());
  });
}

}  // namespace bubbles::flow
