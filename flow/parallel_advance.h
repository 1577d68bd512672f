#pragma once
// Lock-step advection of a large batch on several cores (docs/performance.md): the batch is
// cut into contiguous chunks, each advanced by flow::advance() on its own scratch arrays, the
// chunks run by oneTBB in a task arena of a chosen size. Points are independent in advance()
// (each one's arithmetic reads only its own slots), so the result is bit-identical to one serial
// advance() over the whole batch, whatever the thread count or chunking.
//
// Chunks are also cut into blocks of at most ParallelOptions::block points, advanced one after
// the other, so that advance()'s stage arrays stay in cache between the passes over them; on one
// thread this alone is faster than one advance() over a batch much larger than the cache.
//
// TBB stays out of this header: the arena lives behind a pointer in AdvanceWorkspace.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "flow/field.h"
#include "flow/integrate.h"

namespace bubbles::flow {

/// A thread count as users give it: 0 means all cores the process may use.
struct ThreadCount {
  int value = 0;
  /// The count to run with: `value` when positive, otherwise the number of cores available
  /// (the affinity mask, e.g. 1 under `taskset -c 0`). Throws InvalidInput when negative.
  int resolve() const;
};

struct ParallelOptions {
  ThreadCount threads;  ///< default 0: all cores
  /// A batch of fewer than 2 * min_chunk points runs on the calling thread alone; otherwise no
  /// chunk is smaller than this (task overhead is a few microseconds, about 1000 point-stages).
  std::size_t min_chunk = 2048;
  /// Chunks per thread, so that a thread slowed by the machine or by costlier points (a cell
  /// walk, invalid points) is balanced by the others taking more chunks.
  int chunks_per_thread = 4;
  /// Points per advance() call inside a chunk (default 1024: the four stage arrays, about
  /// 100 KB, stay in the L2 cache between passes).
  std::size_t block = 1024;
};

/// The reusable state of advance_parallel(): the task arena and one IntegratorWorkspace per
/// chunk. Once it has seen the largest batch, advance_parallel() allocates nothing of its own.
/// Not for concurrent calls: one workspace per calling thread.
class AdvanceWorkspace {
 public:
  /// Throws InvalidInput when an option is out of range (negative threads, zero block or
  /// min_chunk, chunks_per_thread < 1).
  explicit AdvanceWorkspace(ParallelOptions options = {});
  ~AdvanceWorkspace();
  AdvanceWorkspace(AdvanceWorkspace&&) noexcept;
  AdvanceWorkspace& operator=(AdvanceWorkspace&&) noexcept;
  AdvanceWorkspace(const AdvanceWorkspace&) = delete;
  AdvanceWorkspace& operator=(const AdvanceWorkspace&) = delete;

  /// The resolved thread count (>= 1).
  int threads() const { return threads_; }
  const ParallelOptions& options() const { return options_; }
  /// How many chunks a batch of `n` points is cut into (1 for a small batch).
  std::size_t chunk_count(std::size_t n) const;

 private:
  friend void advance_parallel(const VectorField&, Method, double, Vec3*, std::size_t, Validity*,
                               AdvanceWorkspace&, std::int64_t*);
  struct Arena;  // tbb::task_arena, defined in the .cpp
  ParallelOptions options_;
  int threads_ = 1;
  std::unique_ptr<Arena> arena_;
  std::vector<IntegratorWorkspace> chunks_;
};

/// The contract of flow::advance() (integrate.h), on `workspace.threads()` threads: afterwards
/// points, validity and hints are bit-identical to advance(field, method, dt, points, n,
/// validity, w, hints). `field.sample()` is called concurrently on disjoint ranges of the arrays
/// (VectorField promises that is safe). An exception thrown by the field is passed on, with the
/// points of chunks that had finished moved.
void advance_parallel(const VectorField& field, Method method, double dt, Vec3* points,
                      std::size_t n, Validity* validity, AdvanceWorkspace& workspace,
                      std::int64_t* hints = nullptr);

}  // namespace bubbles::flow
