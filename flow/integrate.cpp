#include "flow/integrate.h"

#include <string>

#include "geometry/exceptions.h"

namespace bubbles::flow {

Method parse_method(std::string_view name) {
  if (name == "euler") return Method::euler;
  if (name == "rk2") return Method::rk2;
  if (name == "rk4") return Method::rk4;
  throw InvalidInput("unknown integration method '" + std::string(name) +
                     "' (known: euler, rk2, rk4)");
}

const char* to_string(Method m) {
  switch (m) {
    case Method::euler:
      return "euler";
    case Method::rk2:
      return "rk2";
    case Method::rk4:
      return "rk4";
  }
  return "?";
}

int order(Method m) {
  switch (m) {
    case Method::euler:
      return 1;
    case Method::rk2:
      return 2;
    case Method::rk4:
      return 4;
  }
  return 0;
}

int stages(Method m) {
  return order(m);
}

void IntegratorWorkspace::reserve(std::size_t n) {
  if (k.size() >= n) return;
  k.resize(n);
  sum.resize(n);
  stage.resize(n);
  stage_validity.resize(n);
}

namespace {

// Keep the first invalid answer of each point: later stages of an already invalid point are
// sampled (the batch stays whole) but never override the first reason.
void merge_validity(Validity* validity, const Validity* stage, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (validity[i] == Validity::valid) validity[i] = stage[i];
}

// stage = x + h k. An invalid sample has zero velocity, so its stage point is the start point:
// harmless to sample, and ignored by merge_validity.
void make_stage(const Vec3* x, const Vec3* k, double h, Vec3* stage, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) stage[i] = x[i] + h * k[i];
}

void move_valid(Vec3* x, const Vec3* d, double h, const Validity* validity, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (validity[i] == Validity::valid) x[i] += h * d[i];
}

}  // namespace

void advance(const VectorField& field, Method method, double dt, Vec3* points, std::size_t n,
             Validity* validity, IntegratorWorkspace& w, std::int64_t* hints) {
  if (n == 0) return;
  w.reserve(n);
  Vec3* k = w.k.data();
  Vec3* sum = w.sum.data();
  Vec3* stage = w.stage.data();
  Validity* sv = w.stage_validity.data();

  field.sample(points, n, k, validity, hints);
  switch (method) {
    case Method::euler:
      move_valid(points, k, dt, validity, n);
      return;
    case Method::rk2:
      make_stage(points, k, 0.5 * dt, stage, n);
      field.sample(stage, n, k, sv, hints);
      merge_validity(validity, sv, n);
      move_valid(points, k, dt, validity, n);
      return;
    case Method::rk4:
      // sum = k1 + 2 k2 + 2 k3 + k4, accumulated stage by stage to keep four arrays, not six.
      for (std::size_t i = 0; i < n; ++i) sum[i] = k[i];
      make_stage(points, k, 0.5 * dt, stage, n);
      field.sample(stage, n, k, sv, hints);
      merge_validity(validity, sv, n);
      for (std::size_t i = 0; i < n; ++i) sum[i] += 2 * k[i];
      make_stage(points, k, 0.5 * dt, stage, n);
      field.sample(stage, n, k, sv, hints);
      merge_validity(validity, sv, n);
      for (std::size_t i = 0; i < n; ++i) sum[i] += 2 * k[i];
      make_stage(points, k, dt, stage, n);
      field.sample(stage, n, k, sv, hints);
      merge_validity(validity, sv, n);
      for (std::size_t i = 0; i < n; ++i) sum[i] += k[i];
      move_valid(points, sum, dt / 6, validity, n);
      return;
  }
}

}  // namespace bubbles::flow
