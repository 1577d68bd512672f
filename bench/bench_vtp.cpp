// Writing one step of the Fig. 15 scene as .vtp: io::to_vtp (inline base64 arrays, the encoding
// every VTK reads with current libexpat1, docs/architecture.md) against the baseline of the raw
// appended encoding the project wrote before (the same arrays as raw bytes after
// <AppendedData encoding="raw">, written here by a minimal encoder of its own), in the same run.
// Both are timed building the file's bytes and writing them to disk (io::write_file_atomically).
//
// Usage: bench_vtp [--steps S] [--repeat R]   (the scene runs S steps first; default 500)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/topology.h"
#include "io/atomic_file.h"
#include "io/scene.h"
#include "io/vtk_xml.h"

using namespace bubbles;

namespace {

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// The baseline: the raw appended layout (UInt64 count, then the values) of every array.
std::string raw_appended_vtp(const io::PolyData& d) {
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n<Piece NumberOfPoints=\"" +
      std::to_string(d.points.size()) + "\" NumberOfPolys=\"" + std::to_string(d.triangles.size()) +
      "\">\n";
  std::string raw;
  auto header = [&](const std::string& name, const char* type, int comps) {
    xml += "<DataArray type=\"" + std::string(type) + "\" Name=\"" + name +
           "\" NumberOfComponents=\"" + std::to_string(comps) + "\" format=\"appended\" offset=\"" +
           std::to_string(raw.size()) + "\"/>\n";
  };
  xml += "<PointData>\n";
  for (const io::DataArray& a : d.point_data) {
    const bool f32 = a.type == io::VtkType::float32;
    const bool real = a.type == io::VtkType::float32 || a.type == io::VtkType::float64;
    header(a.name, io::vtk_type_name(a.type), a.components);
    const std::size_t n = real ? a.reals.size() : a.integers.size();
    put<std::uint64_t>(raw, n * (f32 || a.type == io::VtkType::int32 ? 4 : 8));
    for (std::size_t i = 0; i < n; ++i) {
      if (f32)
        put<float>(raw, static_cast<float>(a.reals[i]));
      else if (real)
        put<double>(raw, a.reals[i]);
      else
        put<std::int64_t>(raw, a.integers[i]);
    }
  }
  xml += "</PointData>\n<Points>\n";
  header("Points", "Float64", 3);
  put<std::uint64_t>(raw, 24 * d.points.size());
  for (const auto& p : d.points) raw.append(reinterpret_cast<const char*>(p.data()), 24);
  xml += "</Points>\n<Polys>\n";
  header("connectivity", "Int64", 1);
  put<std::uint64_t>(raw, 24 * d.triangles.size());
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) put<std::int64_t>(raw, t[k]);
  header("offsets", "Int64", 1);
  put<std::uint64_t>(raw, 8 * d.triangles.size());
  for (std::size_t t = 0; t < d.triangles.size(); ++t)
    put<std::int64_t>(raw, 3 * static_cast<std::int64_t>(t + 1));
  xml += "</Polys>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  xml += raw;
  xml += "\n</AppendedData>\n</VTKFile>\n";
  return xml;
}

double median_ms(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 500, repeat = 30;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
  }
  const io::Scene scene =
      io::load_scene(std::string(BUBBLES_SOURCE_DIR) + "/data/scenes/fig15-vortical-break.json");
  const io::SceneObjects objects = io::build_scene(scene);
  auto sim = io::make_simulation(objects);
  sim->run(steps);
  std::vector<geometry::Surface> surfaces;
  sim->build_surfaces(scene.surface, surfaces);
  io::BubblePolyDataBuilder builder;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    builder.add(geometry::surface_triangles(surfaces[i]), surfaces[i].positions,
                io::bubble_values(sim->bubbles()[sim->alive()[i]], 0.0));
  }
  const io::PolyData& d = builder.poly_data();
  const std::string dir = std::filesystem::temp_directory_path() / "bubbles_bench_vtp";
  std::filesystem::create_directories(dir);
  std::vector<double> inline_ms, raw_ms;
  std::size_t inline_bytes = 0, raw_bytes = 0;
  for (int r = 0; r < repeat; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    const std::string a = io::to_vtp(d);
    io::write_file_atomically(dir + "/inline.vtp", a);
    auto t1 = std::chrono::steady_clock::now();
    const std::string b = raw_appended_vtp(d);
    io::write_file_atomically(dir + "/raw.vtp", b);
    auto t2 = std::chrono::steady_clock::now();
    inline_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    raw_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    inline_bytes = a.size();
    raw_bytes = b.size();
  }
  std::filesystem::remove_all(dir);
  std::printf("fig15 step %d: %zu bubbles, %zu points, %zu triangles\n", steps, surfaces.size(),
              d.points.size(), d.triangles.size());
  std::printf("inline base64 (io::to_vtp): %.2f ms, %zu bytes\n", median_ms(inline_ms),
              inline_bytes);
  std::printf("raw appended (baseline):    %.2f ms, %zu bytes\n", median_ms(raw_ms), raw_bytes);
  std::printf("ratio: %.2fx the time, %.2fx the bytes (medians of %d, fsync included)\n",
              median_ms(inline_ms) / median_ms(raw_ms), double(inline_bytes) / raw_bytes, repeat);
  return 0;
}
