#!/usr/bin/python3
"""MeshLab (meshlabserver under xvfb-run) measures every kind of bubble file the project writes:
`bubbles surface` PLY (binary, ASCII, float32) and OFF for cells of several kinds, and the step
PLYs of a run with the checker texture and of one coloured by a dataset's point array, and adaptive surfaces
(`--adaptive`, `surface.adaptive`) of both kinds. Each must be two-manifold with no boundary edge, no hole,
one connected component per bubble, and MeshLab's volume must equal the project's (the surface
volume bubbles reports) to 1e-6. Texture coordinates must reach MeshLab as wedge coordinates.

Usage: meshlab_check.py --bubbles PATH/bubbles --scenes DIR
Exit 0 when every check passes, 1 otherwise (each failure printed), 77 when meshlabserver or
xvfb-run is missing (ctest SKIP).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

SCRIPT = """<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Compute Topological Measures"/>
 <filter name="Compute Geometric Measures"/>
</FilterScript>
"""
FAILURES = []


def check(ok, message):
    if not ok:
        FAILURES.append(message)
        print("FAIL:", message)
    return ok


def meshlab(path, work, save=None):
    """MeshLab's topological and geometric measures of `path` (dict)."""
    script = os.path.join(work, "measure.mlx")
    with open(script, "w") as f:
        f.write(SCRIPT)
    log = os.path.join(work, "log.txt")
    if os.path.exists(log):
        os.remove(log)
    cmd = ["xvfb-run", "-a", "meshlabserver", "-i", path, "-s", script, "-l", log]
    if save:
        cmd += ["-o", save, "-m", "wt"]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=300, check=False)
    text = open(log).read() if os.path.exists(log) else ""
    m = {}

    def grab(pattern, key, conv=float):
        found = re.findall(pattern, text)
        if found:
            m[key] = conv(found[-1])

    grab(r"V:\s+(\d+)\s+E:", "vertices", int)
    grab(r"F:\s+(\d+)", "faces", int)
    grab(r"Boundary Edges (\d+)", "boundary_edges", int)
    grab(r"composed by (\d+) connected component", "components", int)
    grab(r"Mesh has (\d+) holes", "holes", int)
    grab(r"Mesh Volume\s+is ([-0-9.e+]+)", "volume")
    m["two_manifold"] = "Mesh is two-manifold" in text
    m["log"] = text
    return m


def ply_header(path):
    with open(path, "rb") as f:
        lines = []
        while True:
            line = f.readline().decode("ascii").strip()
            lines.append(line)
            if line == "end_header":
                return lines, f.tell()


def ply_vertex_table(path):
    """The vertex element of a binary little-endian PLY written by bubbles, as a numpy record array."""
    lines, offset = ply_header(path)
    types = {"double": "<f8", "float": "<f4", "int": "<i4", "uchar": "u1"}
    fields, count, in_vertex = [], 0, False
    for line in lines:
        t = line.split()
        if t[:2] == ["element", "vertex"]:
            count, in_vertex = int(t[2]), True
        elif t[:1] == ["element"]:
            in_vertex = False
        elif t[:1] == ["property"] and in_vertex:
            fields.append((t[2], types[t[1]]))
    return np.frombuffer(open(path, "rb").read(), dtype=np.dtype(fields), count=count, offset=offset)


def check_closed(where, m, components, volume):
    check(m.get("two_manifold", False), f"{where}: not two-manifold\n{m.get('log', '')[:400]}")
    check(m.get("boundary_edges") == 0, f"{where}: {m.get('boundary_edges')} boundary edges")
    check(m.get("holes") == 0, f"{where}: {m.get('holes')} holes")
    check(m.get("components") == components, f"{where}: {m.get('components')} components, expected {components}")
    if check("volume" in m, f"{where}: MeshLab reported no volume"):
        check(abs(m["volume"] - volume) <= 1e-6, f"{where}: MeshLab volume {m['volume']} vs bubbles' {volume}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bubbles", required=True)
    ap.add_argument("--scenes", required=True)
    args = ap.parse_args()
    if not shutil.which("meshlabserver") or not shutil.which("xvfb-run"):
        print("meshlabserver or xvfb-run not found: skipped")
        return 77
    work = tempfile.mkdtemp(prefix="bubbles-meshlab-")
    measured = 0
    try:
        # One bubble per file: presets and random cells of several kinds, every format.
        cells = [["--preset", "cube"], ["--preset", "concave"], ["--preset", "twisted"],
                 ["--preset", "thin"], ["--preset", "random", "--seed", "7"],
                 ["--preset", "random", "--seed", "31"]]
        formats = [("b.ply", []), ("a.ply", ["--ascii"]), ("f.ply", ["--float32"]), ("o.off", [])]
        for i, cell in enumerate(cells):
            for name, extra in formats:
                out = os.path.join(work, f"cell{i}-{name}")
                metrics = os.path.join(work, f"cell{i}-{name}.json")
                r = subprocess.run([args.bubbles, "surface", *cell, "--depth", "2", "--uniform",
                                    "--out", out, "--metrics", metrics, *extra],
                                   capture_output=True, text=True)
                if not check(r.returncode == 0 and os.path.exists(out),
                             f"bubbles surface {' '.join(cell + extra)}: exit {r.returncode}: {r.stdout}{r.stderr}"):
                    continue
                ours = json.load(open(metrics))["volume"]
                m = meshlab(out, work, save=os.path.join(work, "saved.ply") if name == "b.ply" else None)
                where = f"{' '.join(cell)} {name}"
                check_closed(where, m, 1, ours)
                check(m.get("vertices") == 386 and m.get("faces") == 768,
                      f"{where}: MeshLab sees {m.get('vertices')} vertices, {m.get('faces')} faces (expected 386, 768)")
                if name == "b.ply":
                    header, _ = ply_header(os.path.join(work, "saved.ply"))
                    check(any("texcoord" in h for h in header),
                          f"{where}: MeshLab did not keep the wedge texture coordinates")
                measured += 1
        # Adaptive surfaces (the default; --adaptive says it): their own triangles, still one
        # closed component whose volume is ours, within the triangle budget, with the wedge
        # texture coordinates kept.
        # (The random preset's seed 2 is refined; the thin preset no longer is: its refinished
        # uniform surface stays under the refinement threshold.)
        for cell in (["--preset", "random", "--seed", "2"], ["--preset", "twisted", "--adaptive"]):
            for name, extra in (("b.ply", []), ("a.ply", ["--ascii"]), ("o.off", [])):
                out = os.path.join(work, f"adaptive-{cell[1]}-{name}")
                metrics = out + ".json"
                r = subprocess.run([args.bubbles, "surface", *cell, "--out", out,
                                    "--metrics", metrics, *extra], capture_output=True, text=True)
                where = f"adaptive {cell[1]} {name}"
                if not check(r.returncode == 0 and os.path.exists(out),
                             f"bubbles surface {where}: exit {r.returncode}: {r.stdout}{r.stderr}"):
                    continue
                ours = json.load(open(metrics))["volume"]
                saved = os.path.join(work, "saved-adaptive.ply")
                m = meshlab(out, work, save=saved if name == "b.ply" else None)
                check_closed(where, m, 1, ours)
                faces = m.get("faces") or 0
                check(768 < faces <= 1536, f"{where}: MeshLab sees {faces} faces (expected 769..1536)")
                check(m.get("vertices") == faces // 2 + 2,
                      f"{where}: {m.get('vertices')} vertices for {faces} faces of a closed surface")
                if name == "b.ply":
                    header, _ = ply_header(saved)
                    check(any("texcoord" in h for h in header),
                          f"{where}: MeshLab did not keep the wedge texture coordinates")
                measured += 1
        # Runs' step PLYs: one bubble with the checker texture (Fig. 3), and the many bubbles a
        # break cascade makes (Fig. 15), each file one closed component per bubble; Fig. 15 also
        # with uniform surfaces ("adaptive": false), whose bubbles all have 768 triangles; the
        # bundled scenes' own (adaptive by default) bubbles differ in size.
        with open(os.path.join(args.scenes, "fig15-vortical-break.json")) as f:
            uniform_scene = json.load(f)
        uniform_scene.setdefault("surface", {})["adaptive"] = False
        uniform_path = os.path.join(work, "fig15-uniform.json")
        with open(uniform_path, "w") as f:
            json.dump(uniform_scene, f)
        for scene, steps, every, at_least in (("fig03-textured", "20", "10", 1),
                                              ("fig15-vortical-break", "300", "150", 8),
                                              ("fig15-uniform", "300", "150", 8)):
            run_dir = os.path.join(work, scene)
            scene_file = uniform_path if scene == "fig15-uniform" else os.path.join(args.scenes, scene + ".json")
            r = subprocess.run([args.bubbles, "run", scene_file,
                                "--out", run_dir, "--steps", steps, "--every", every, "--quiet"],
                               capture_output=True, text=True)
            if not check(r.returncode == 0, f"bubbles run {scene}: exit {r.returncode}: {r.stderr}"):
                continue
            plys = sorted(f for f in os.listdir(run_dir) if f.startswith("bubbles_") and f.endswith(".ply"))
            check(len(plys) == 3, f"{scene}: {len(plys)} step PLYs, expected 3")
            most = 0
            for f in plys:
                path = os.path.join(run_dir, f)
                table = ply_vertex_table(path)
                ids = np.unique(table["bubble_id"])
                most = max(most, len(ids))
                volume = sum(float(table["surface_volume"][table["bubble_id"] == i][0]) for i in ids)
                m = meshlab(path, work)
                check_closed(f"{scene} {f}", m, len(ids), volume)
                measured += 1
            check(most >= at_least, f"{scene}: at most {most} bubbles in a step, expected {at_least}")
        # Step PLYs coloured per vertex by a dataset's point array (the blunt fin's Pressure) and
        # carrying its Density: still one closed component per bubble for MeshLab, the arrays'
        # float properties positive at every vertex.
        with open(os.path.join(args.scenes, "real-bluntfin.json")) as f:
            scene = json.load(f)
        for key in ("grid", "solution"):
            scene["field"][key] = os.path.normpath(os.path.join(args.scenes, scene["field"][key]))
        scene["colour"] = {"array": "Pressure", "map": "coolwarm"}
        scene["output"] = {"formats": ["ply"], "point_arrays": ["Density"]}
        scene_path = os.path.join(work, "bluntfin-pressure.json")
        with open(scene_path, "w") as f:
            json.dump(scene, f)
        run_dir = os.path.join(work, "bluntfin-pressure")
        r = subprocess.run([args.bubbles, "run", scene_path, "--out", run_dir, "--steps", "20",
                            "--every", "10", "--quiet"], capture_output=True, text=True)
        if check(r.returncode == 0, f"bubbles run bluntfin-pressure: exit {r.returncode}: {r.stderr}"):
            plys = sorted(f for f in os.listdir(run_dir) if f.startswith("bubbles_") and f.endswith(".ply"))
            check(len(plys) == 3, f"bluntfin-pressure: {len(plys)} step PLYs, expected 3")
            for f in plys:
                path = os.path.join(run_dir, f)
                table = ply_vertex_table(path)
                for array in ("Pressure", "Density"):
                    if check(array in table.dtype.names, f"bluntfin-pressure {f}: no {array} property"):
                        values = table[array]
                        check(bool(np.all(np.isfinite(values)) and np.all(values > 0)),
                              f"bluntfin-pressure {f}: {array} not finite and positive everywhere")
                ids = np.unique(table["bubble_id"])
                volume = sum(float(table["surface_volume"][table["bubble_id"] == i][0]) for i in ids)
                check_closed(f"bluntfin-pressure {f}", meshlab(path, work), len(ids), volume)
                measured += 1
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"meshlab_check: {measured} files measured by MeshLab, {len(FAILURES)} checks failed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
