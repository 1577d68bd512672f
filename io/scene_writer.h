#pragma once
// Writing scenes back to JSON (docs/scenes.md; the viewer's "Save"): the inverse of
// io/scene.h's reader. Every key the reader knows is written, defaults included, so that a saved
// file documents the whole run; load_scene(save_scene(s)) gives back s, field by field (the
// analytic field's parameters come back with their defaults filled in, which builds the same
// field).
//
// What the written text cannot keep: a "cell" seed is written as its 8 corners (a `file` or
// `preset` and its `scale` / `translate` are already applied in the Scene), a box size given as
// one number is written as a vector, comments and key order are the writer's own.
#include <filesystem>
#include <string>

#include "geometry/hex_cell.h"
#include "io/scene.h"

namespace bubbles::io {

/// The scene as JSON text (2-space indent, short arrays on one line, numbers written so that they
/// read back bit for bit). File paths are written relative to `relative_to` (an absolute
/// directory; empty: every path absolute) when the two share more than the file-system root, else
/// absolute. Does not check the values: see save_scene().
std::string to_json(const Scene& scene, const std::filesystem::path& relative_to = {});

/// Writes to_json(scene, <path's directory>) to `path` atomically (io/atomic_file.h), after
/// checking that the text loads as a scene from there (parse_scene): a value out of range, e.g. a
/// dt <= 0 edited in the viewer, throws InvalidInput with the reader's message (naming `path` and
/// the key) and writes nothing. IoError when the file cannot be written.
void save_scene(const Scene& scene, const std::filesystem::path& path);

/// A seed for an explicit cell (e.g. one moved or scaled in the viewer): a "box" seed when the
/// cell is a rectangular box (edges 0-1, 0-3 and 0-4 orthogonal, to 1e-10, and flow::seed_box of
/// the box rebuilds every corner to 1e-9 of its smallest edge), so that the file stays readable;
/// else a "cell" seed with the 8 corners exactly. `key` is left empty.
SceneSeed seed_from_cell(const std::string& name, const geometry::HexCell& cell);

}  // namespace bubbles::io
