#include "flow/analytic.h"

#include <cmath>
#include <sstream>

#include "geometry/exceptions.h"

namespace bubbles::flow {

namespace {

constexpr double kTwoPi = 6.283185307179586;

std::string number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// Every range check names the field and the parameter, as scene files will reach them.
void require_positive(const char* field, const char* param, double v) {
  if (!(v > 0) || !std::isfinite(v))
    throw InvalidInput(std::string(field) + ": parameter '" + param +
                       "' must be positive and finite, got " + number(v));
}

template <class F>
std::unique_ptr<AnalyticVectorField> build(const std::map<std::string, double>& params) {
  F f;
  std::vector<std::string> names;
  f.visit([&](const char* n, double& v) {
    names.emplace_back(n);
    const auto it = params.find(n);
    if (it == params.end()) return;
    if (!std::isfinite(it->second))
      throw InvalidInput(std::string(F::kName) + ": parameter '" + n + "' must be finite, got " +
                         number(it->second));
    v = it->second;
  });
  for (const auto& [key, value] : params) {
    bool known = false;
    for (const auto& n : names) known = known || n == key;
    if (known) continue;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InvalidInput("unknown parameter '" + key + "' for analytic field '" + F::kName +
                       "' (its parameters: " + list + ")");
  }
  return std::make_unique<AnalyticField<F>>(f);
}

struct Entry {
  const char* name;
  std::unique_ptr<AnalyticVectorField> (*make)(const std::map<std::string, double>&);
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> r = {
      {Uniform::kName, &build<Uniform>},
      {RigidRotation::kName, &build<RigidRotation>},
      {Linear::kName, &build<Linear>},
      {Saddle::kName, &build<Saddle>},
      {RankineVortex::kName, &build<RankineVortex>},
      {BurgersVortex::kName, &build<BurgersVortex>},
      {ABCFlow::kName, &build<ABCFlow>},
      {HillsVortex::kName, &build<HillsVortex>},
      {PotentialSphere::kName, &build<PotentialSphere>},
      {StokesSphere::kName, &build<StokesSphere>},
      {Lorenz::kName, &build<Lorenz>},
      {Vortical::kName, &build<Vortical>},
  };
  return r;
}

const Entry& find_entry(const std::string& name) {
  for (const auto& e : registry())
    if (name == e.name) return e;
  std::string list;
  for (const auto& e : registry()) list += (list.empty() ? "" : ", ") + std::string(e.name);
  throw InvalidInput("unknown analytic field '" + name + "' (known: " + list + ")");
}

}  // namespace

void RigidRotation::prepare() {
  const double len = axis.norm();
  if (!(len > 0) || !std::isfinite(len))
    throw InvalidInput(std::string(kName) +
                       ": parameters 'axis_x', 'axis_y', 'axis_z' must give a non-zero axis");
  axis /= len;
  angular_velocity_ = omega * axis;
}

void Linear::prepare() {
  if (!A.allFinite() || !b.allFinite())
    throw InvalidInput(std::string(kName) +
                       ": parameters 'a11'...'a33', 'b1'...'b3' must be finite");
}

void Saddle::prepare() {
  if (!rate.allFinite() || !centre.allFinite())
    throw InvalidInput(std::string(kName) + ": parameters must be finite");
}

void RankineVortex::prepare() {
  require_positive(kName, "core_radius", core_radius);
  r2_ = core_radius * core_radius;
  k_ = circulation / kTwoPi;
  inner_rate_ = k_ / r2_;
}

void BurgersVortex::prepare() {
  require_positive(kName, "viscosity", viscosity);
  require_positive(kName, "strain", strain);
  k_ = circulation / kTwoPi;
  inv_d2_ = strain / (4 * viscosity);
}

void HillsVortex::prepare() {
  require_positive(kName, "radius", radius);
  a2_ = radius * radius;
  a3_ = a2_ * radius;
  c_ = 1.5 * speed / a2_;
}

void PotentialSphere::prepare() {
  require_positive(kName, "radius", radius);
  a2_ = radius * radius;
  a3_ = a2_ * radius;
}

void StokesSphere::prepare() {
  require_positive(kName, "radius", radius);
  a2_ = radius * radius;
}

std::string describe_analytic(const AnalyticVectorField& field) {
  std::string s = std::string(field.name()) + "(";
  bool first = true;
  for (const auto& p : field.parameters()) {
    s += (first ? "" : ", ") + p.name + "=" + number(p.value);
    first = false;
  }
  return s + ")";
}

const std::vector<std::string>& analytic_field_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& e : registry()) n.emplace_back(e.name);
    return n;
  }();
  return names;
}

std::vector<FieldParameter> analytic_field_defaults(const std::string& name) {
  return find_entry(name).make({})->parameters();
}

std::unique_ptr<AnalyticVectorField> make_analytic_field(
    const std::string& name, const std::map<std::string, double>& params) {
  return find_entry(name).make(params);
}

void Vortical::prepare() {
  if (!(swirl_decay >= 0))
    throw InvalidInput(std::string(kName) + ": parameter 'swirl_decay' must be >= 0, got " +
                       number(swirl_decay));
  c_ = 0.5 * (stretch - expansion);
}

}  // namespace bubbles::flow
