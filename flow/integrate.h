#pragma once
// Explicit fixed-step integration of many points in lock-step (paper §3): every stage samples
// the whole batch in one call, so all 8 corners of all bubbles stay synchronised and a gridded
// field pays one virtual call per stage, not per point.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "flow/field.h"

namespace bubbles::flow {

enum class Method : std::uint8_t {
  euler,  ///< first order: x + dt v(x)
  rk2,    ///< second order, explicit midpoint: x + dt v(x + dt/2 v(x))
  rk4,    ///< fourth order, classic Runge-Kutta
};

/// "euler", "rk2" or "rk4"; throws InvalidInput naming the text otherwise.
Method parse_method(std::string_view name);
const char* to_string(Method m);
/// The method's order of accuracy (1, 2, 4).
int order(Method m);
/// Field samples per step (1, 2, 4).
int stages(Method m);

/// Scratch arrays of advance(). Reuse one per thread: once it has seen the largest batch,
/// advance() does not allocate.
struct IntegratorWorkspace {
  std::vector<Vec3> k;      // the current stage's velocity
  std::vector<Vec3> sum;    // the weighted sum of stage velocities
  std::vector<Vec3> stage;  // the current stage's positions
  std::vector<Validity> stage_validity;
  /// Grow the arrays to hold `n` points (never shrinks).
  void reserve(std::size_t n);
};

/// Advance `n` points by one step of `dt` (may be negative: backward in time) through `field`.
/// On return `validity[i]` is Validity::valid and `points[i]` has moved, or `validity[i]` is the
/// first invalid answer among the point's stage samples (in stage order) and `points[i]` is
/// unchanged, so that erosion can decide what to do with it. Every point is integrated whatever
/// `validity` held on entry (it is output only). `hints` (n slots, or null) is handed to every
/// stage's sample() call: the stage positions stay near the point, so a cell cached by one stage
/// is a good first guess for the next. No allocation when `workspace` already holds n points.
void advance(const VectorField& field, Method method, double dt, Vec3* points, std::size_t n,
             Validity* validity, IntegratorWorkspace& workspace, std::int64_t* hints = nullptr);

}  // namespace bubbles::flow
