#!/usr/bin/python3
"""VTK's side of the advection benchmark (docs/performance.md); see bench/bench_advect.cpp.

Builds the same 64^3 vtkImageData as bench_advect (the "vortical" field at the grid points, the
parameters read from DIR/params.txt), runs vtkStreamTracer from the same seeds (DIR/seeds.txt):
RK4, fixed step h in LENGTH_UNIT (Initial = Minimum = Maximum step), forward, no vorticity,
MaximumNumberOfSteps chosen so that a line that stays inside has exactly S steps, unbounded
propagation. It times Update() (median of --repeat runs), counts the steps VTK took (points per
line minus one), and compares each line's end with the project's end point (DIR/ends_arc.txt).

Why the project's "arc" run: with LENGTH_UNIT, vtkStreamTracer integrates the interpolated
vector normalised to unit length at every RK4 stage, so a step is h of arc length. bench_advect's
arc run samples the same grid through a field divided by its speed after interpolation, so both
integrate the same ODE dx/ds = v(x)/|v(x)| with the same RK4 and trilinear interpolation; the
ends must then agree to rounding. VTK stores its line points as float32, so the stated
tolerance is half a float32 ulp of the coordinate (at most 3e-8 in [-1, 1]) plus 1e-9 for the
difference of the two double computations (about 3e-8 of a cell).

With --grid structured the same points and vectors are a vtkStructuredGrid instead (VTK then
locates cells with its cell locator and inverts each hexahedron's trilinear map), and the ends are
compared with the project's run through the same points as a curvilinear grid
(DIR/ends_curvilinear_arc.txt): the like-for-like comparison for curvilinear data.

Prints "VTK_RESULT <steps/s of wall time> <steps/s of CPU time>" and "MATCH ..." lines for scripts/bench-advect.sh.
"""
import argparse
import statistics
import sys
import time

import numpy as np
import vtk
from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

TOLERANCE = 1e-9


def read_params(path):
    params = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.strip().partition(" ")
            params[key] = value
    return params


def vortical(params, x, y, z):
    """flow::Vortical::eval, term by term in the same order (so the vectors match to the bit)."""
    omega = float(params["param_omega"])
    w0 = float(params["param_w0"])
    stretch = float(params["param_stretch"])
    shear = float(params["param_shear"])
    expansion = float(params["param_expansion"])
    c = 0.5 * (stretch - expansion)
    s2 = x * x + y * y
    return np.stack([-omega * y - c * x, omega * x - c * y, w0 + stretch * z + shear * s2], axis=1)


def make_image(params):
    n = int(params["grid"])
    lo, hi = float(params["lo"]), float(params["hi"])
    d = (hi - lo) / (n - 1)
    k, j, i = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    x, y, z = (lo + a.ravel().astype(np.float64) * d for a in (i, j, k))  # i fastest, as VTK
    image = vtk.vtkImageData()
    image.SetDimensions(n, n, n)
    image.SetOrigin(lo, lo, lo)
    image.SetSpacing(d, d, d)
    vectors = numpy_to_vtk(np.ascontiguousarray(vortical(params, x, y, z)), deep=True)
    vectors.SetName("velocity")
    image.GetPointData().SetVectors(vectors)
    return image


def make_structured(params):
    """The points and vectors of make_image as a vtkStructuredGrid (i fastest, as VTK)."""
    image = make_image(params)
    n = int(params["grid"])
    points = vtk.vtkPoints()
    points.SetDataTypeToDouble()
    points.SetNumberOfPoints(n * n * n)
    for p in range(n * n * n):
        points.SetPoint(p, image.GetPoint(p))
    grid = vtk.vtkStructuredGrid()
    grid.SetDimensions(n, n, n)
    grid.SetPoints(points)
    grid.GetPointData().SetVectors(image.GetPointData().GetVectors())
    return grid


def make_seeds(points):
    vp = vtk.vtkPoints()
    vp.SetData(numpy_to_vtk(np.ascontiguousarray(points), deep=True))
    pd = vtk.vtkPolyData()
    pd.SetPoints(vp)
    return pd


def make_tracer(image, seeds, h, steps):
    t = vtk.vtkStreamTracer()
    t.SetInputData(image)
    t.SetSourceData(seeds)
    t.SetIntegratorTypeToRungeKutta4()
    t.SetIntegrationStepUnit(vtk.vtkStreamTracer.LENGTH_UNIT)
    t.SetInitialIntegrationStep(h)
    t.SetMinimumIntegrationStep(h)
    t.SetMaximumIntegrationStep(h)
    t.SetMaximumNumberOfSteps(steps)
    t.SetMaximumPropagation(1e30)
    t.SetTerminalSpeed(1e-300)
    t.SetIntegrationDirectionToForward()
    t.SetComputeVorticity(False)
    t.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "velocity")
    return t


def lines_of(output):
    """(seed id, point ids) for each line of the tracer's output."""
    seed_ids = vtk_to_numpy(output.GetCellData().GetArray("SeedIds"))
    lines = output.GetLines()
    offsets = vtk_to_numpy(lines.GetOffsetsArray())
    conn = vtk_to_numpy(lines.GetConnectivityArray())
    return [(int(seed_ids[c]), conn[offsets[c]:offsets[c + 1]]) for c in range(len(seed_ids))]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default="bench-advect-out")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--grid", choices=["image", "structured"], default="image")
    ap.add_argument("--step-offset", type=int, default=None,
                    help="MaximumNumberOfSteps = S + offset (default: found by a 1-seed probe)")
    args = ap.parse_args()

    params = read_params(args.dir + "/params.txt")
    steps, h = int(params["steps"]), float(params["h"])
    seeds = np.loadtxt(args.dir + "/seeds.txt", ndmin=2)
    structured = args.grid == "structured"
    ends = np.loadtxt(args.dir + ("/ends_curvilinear_arc.txt" if structured else "/ends_arc.txt"),
                      ndmin=2)
    image = make_structured(params) if structured else make_image(params)

    # vtkStreamTracer's step limit counts differently across versions: find the setting that
    # gives S steps on a line that stays inside (the first seed the project kept valid).
    offset = args.step_offset
    if offset is None:
        probe = int(np.argmax(ends[:, 3] == 1))
        for offset in (0, -1, 1, -2, 2):
            t = make_tracer(image, make_seeds(seeds[probe:probe + 1]), h, steps + offset)
            t.Update()
            got = [len(ids) - 1 for _, ids in lines_of(t.GetOutput())]
            if got == [steps]:
                break
        else:
            sys.exit(f"vtk_stream_tracer: no MaximumNumberOfSteps near {steps} gives {steps} "
                     f"steps on seed {probe} (got {got})")

    seed_data = make_seeds(seeds)
    times, cpu_times, output = [], [], None
    for _ in range(args.repeat):
        t = make_tracer(image, seed_data, h, steps + offset)
        t0, c0 = time.perf_counter(), time.process_time()
        t.Update()
        times.append(time.perf_counter() - t0)
        cpu_times.append(time.process_time() - c0)
        output = t.GetOutput()

    lines = lines_of(output)
    pts = vtk_to_numpy(output.GetPoints().GetData())
    total_steps = sum(len(ids) - 1 for _, ids in lines)
    rates = [total_steps / s for s in times]
    cpu_rates = [total_steps / s for s in cpu_times]
    print(f"vtk_stream_tracer: VTK {vtk.vtkVersion.GetVTKVersion()}, {image.GetClassName()}, "
          f"{len(seeds)} seeds, "
          f"MaximumNumberOfSteps {steps + offset}, {len(lines)} lines, {total_steps} steps taken")
    # Fields 2 and 3 are what scripts/bench-advect.sh reads.
    print(f"VTK_RESULT {statistics.median(rates) / 1e6:.3f} {statistics.median(cpu_rates) / 1e6:.3f}"
          "  M steps/s of wall, CPU time (runs: "
          + " ".join(f"{r / 1e6:.3f}" for r in rates) + "; "
          + " ".join(f"{r / 1e6:.3f}" for r in cpu_rates) + ")")

    # End points: compare where both kept the point inside for all S steps.
    full = {sid: ids[-1] for sid, ids in lines if len(ids) - 1 == steps}
    project_valid = ends[:, 3] == 1
    both = [s for s in range(len(seeds)) if project_valid[s] and s in full]
    only_vtk = sum(1 for s in full if not project_valid[s])
    only_project = int(project_valid.sum()) - len(both)
    # vtkStreamTracer integrates in double but stores its line points as float32 (vtkPoints'
    # default), so its end is the double end rounded to float: allow half a float ulp of the
    # coordinate for that rounding plus TOLERANCE for the two double computations' drift.
    if both:
        vtk_end = pts[[full[s] for s in both]].astype(np.float64)
        ours = ends[both, :3]
        diff = np.abs(vtk_end - ours)
        allowed = 0.5 * np.spacing(np.abs(ours).astype(np.float32)).astype(np.float64) + TOLERANCE
        excess = float((diff - allowed).max())
        worst, med = float(diff.max()), float(np.median(diff.max(axis=1)))
    else:
        excess, worst, med = 0.0, 0.0, 0.0
    ok = len(both) > 0 and excess <= 0
    print(f"MATCH compared {len(both)} of {len(seeds)} end points (full {steps} steps in both); "
          f"max |difference| {worst:.3g}, median {med:.3g} (VTK stores float32 points: allowed "
          f"half a float ulp + {TOLERANCE:g}); complete only in VTK: {only_vtk}, only in the "
          f"project: {only_project}; {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
