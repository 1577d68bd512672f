#include "io/point_arrays.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <utility>

#include "geometry/exceptions.h"
#include "io/scene.h"

namespace bubbles::io {
namespace {

// The names of the bubble files' own properties, which a point array must not take.
constexpr const char* kPlyTaken[] = {"x",        "y",          "z",
                                     "nx",       "ny",         "nz",
                                     "red",      "green",      "blue",
                                     "alpha",    "s",          "t",
                                     "texcoord", "vertex_indices", "bubble_id",
                                     "volume",   "relative_volume", "speed",
                                     "surface_volume", "colour_value"};
constexpr const char* kVtpTaken[] = {"bubble_id", "parent_id",       "erosions",
                                     "volume",    "relative_volume", "speed",
                                     "surface_volume", "Normals"};

template <std::size_t N>
bool taken(const std::string& name, const char* const (&list)[N]) {
  return std::any_of(std::begin(list), std::end(list), [&](const char* t) { return name == t; });
}

// `name`, or `name` with "_2", "_3", ... appended, whichever `used` does not hold yet.
std::string unique(const std::string& name, std::vector<std::string>& used) {
  std::string out = name;
  for (int k = 2; std::find(used.begin(), used.end(), out) != used.end(); ++k)
    out = name + "_" + std::to_string(k);
  used.push_back(out);
  return out;
}

// The arrays' names for a message: each is what a scene must spell, so it is shown, but only
// when it is a short printable name (the names come from a data file, whose other text messages
// never copy: io/message_text.h).
std::string shown_names(const flow::PointArrays& arrays) {
  if (arrays.size() == 0) return "none";
  std::string out;
  for (const std::string& n : arrays.names()) {
    const bool printable = n.size() <= 64 && std::all_of(n.begin(), n.end(), [](char c) {
                             return std::isprint(static_cast<unsigned char>(c)) != 0;
                           });
    out += (out.empty() ? "" : ", ") +
           (printable ? n : "(a " + std::to_string(n.size()) + "-byte name not shown)");
  }
  return out;
}

}  // namespace

std::shared_ptr<const flow::PointArrays> make_point_arrays(
    const StructuredDataset& dataset, std::shared_ptr<const flow::VectorField> field) {
  auto arrays = std::make_shared<flow::PointArrays>(std::move(field));
  if (arrays->block_count() != dataset.blocks.size())
    throw InvalidInput("make_point_arrays: the field has " +
                       std::to_string(arrays->block_count()) + " blocks, the dataset " +
                       std::to_string(dataset.blocks.size()));
  // Every name any block has, in name order.
  std::vector<std::string> scalars, vectors;
  auto note = [](std::vector<std::string>& list, const std::string& name) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  for (const StructuredBlock& b : dataset.blocks) {
    for (const auto& s : b.scalars) note(scalars, s.first);
    if (!b.vectors.empty()) note(vectors, b.vectors_name.empty() ? "vectors" : b.vectors_name);
    for (const auto& v : b.vector_arrays) note(vectors, v.first);
  }
  std::sort(scalars.begin(), scalars.end());
  std::sort(vectors.begin(), vectors.end());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> used;  // a file's names may collide once "_magnitude" is added
  for (const std::string& name : scalars) {
    std::vector<std::vector<double>> values;
    for (const StructuredBlock& b : dataset.blocks) {
      const auto it = b.scalars.find(name);
      values.push_back(it != b.scalars.end() ? it->second
                                             : std::vector<double>(b.point_count(), nan));
    }
    arrays->add(unique(name.empty() ? "unnamed" : name, used), std::move(values));
  }
  for (const std::string& name : vectors) {
    std::vector<std::vector<double>> values;
    for (const StructuredBlock& b : dataset.blocks) {
      const std::vector<Vec3>* v = nullptr;
      if (!b.vectors.empty() && (b.vectors_name.empty() ? "vectors" : b.vectors_name) == name)
        v = &b.vectors;
      const auto it = b.vector_arrays.find(name);
      if (v == nullptr && it != b.vector_arrays.end()) v = &it->second;
      std::vector<double> m(b.point_count(), nan);
      if (v != nullptr)
        for (std::size_t p = 0; p < v->size() && p < m.size(); ++p) m[p] = (*v)[p].norm();
      values.push_back(std::move(m));
    }
    arrays->add(unique(name + "_magnitude", used), std::move(values));
  }
  return arrays;
}

std::string ply_property_name(const std::string& array) {
  std::string out;
  for (const char c : array)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "_" + out;
  if (taken(out, kPlyTaken)) out = "field_" + out;
  return out;
}

PointArraySelection select_point_arrays(const Scene& scene, const flow::PointArrays* arrays) {
  PointArraySelection sel;
  const std::string file = scene.source.string();
  auto need = [&](const std::string& key, const std::string& name) {
    const std::size_t k = arrays ? arrays->find(name) : 0;
    if (arrays == nullptr || k == arrays->size()) {
      std::string what = "scene '" + file + "': " + key + ": the field has no point array '" +
                         name + "' (";
      what += arrays ? "its point arrays: " + shown_names(*arrays)
                     : "it has no point arrays: only a gridded field read from a file has them";
      throw InvalidInput(what + ")");
    }
    return k;
  };
  auto write = [&](std::size_t k) {
    if (std::find(sel.written.begin(), sel.written.end(), k) == sel.written.end())
      sel.written.push_back(k);
  };
  if (!scene.colour.array.empty()) {
    sel.colour = need("colour.array", scene.colour.array);
    write(sel.colour);
  }
  if (scene.output.all_point_arrays && arrays != nullptr) {
    for (std::size_t k = 0; k < arrays->size(); ++k) write(k);
  }
  for (std::size_t i = 0; i < scene.output.point_arrays.size(); ++i)
    write(need("output.point_arrays[" + std::to_string(i) + "]", scene.output.point_arrays[i]));
  std::vector<std::string> ply_used, vtp_used;
  for (const std::size_t k : sel.written) {
    const std::string& name = arrays->names()[k];
    sel.ply_names.push_back(unique(ply_property_name(name), ply_used));
    sel.vtp_names.push_back(unique(taken(name, kVtpTaken) ? "field_" + name : name, vtp_used));
  }
  return sel;
}

}  // namespace bubbles::io
