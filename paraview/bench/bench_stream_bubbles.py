"""Benchmark: the StreamBubbles filter's cost per step against vtkStreamTracer tracing the same
corners in the same ParaView (pvbatch), on as many ranks as mpirun gives it.

  pvbatch bench_stream_bubbles.py PLUGIN [--seeds N] [--steps S] [--grid G] [--csv FILE]
  mpirun --allow-run-as-root --oversubscribe -np 2 pvbatch bench_stream_bubbles.py PLUGIN ...

The flow is ABC (steady, smooth, chaotic) sampled on a G^3 image written as .vti, which
ParaView's reader partitions over the ranks. N cube seeds of edge 0.2 on a line, S RK4 steps of
dt 0.01, erode / split / break off (no obstacle; the cells stay valid). Measured, best of 3:
  bubbles_run: the whole run (S steps of 8 N corners, the life cycle and one surface build);
  bubbles_surfaces: a time request on the cached run (surfaces of one step, no simulation);
  tracer: vtkStreamTracer (StreamTracerWithCustomSource, RK4, fixed step dt |v| in length
      units, S steps) from the 8 N corners of the same seeds.
Per step: bubbles (run - surfaces) / S, tracer / S. Printed and appended to the CSV on rank 0.
"""
import argparse
import math
import os
import time

import numpy as np
from paraview import servermanager
from paraview.simple import *
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter, vtkXMLPolyDataWriter

p = argparse.ArgumentParser()
p.add_argument("plugin")
p.add_argument("--seeds", type=int, default=64)
p.add_argument("--steps", type=int, default=100)
p.add_argument("--grid", type=int, default=64)
p.add_argument("--repeats", type=int, default=3)
p.add_argument("--csv", default="")
p.add_argument("--work", default=".")
a = p.parse_args()
LoadPlugin(a.plugin, ns=globals())
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
A, B, C = math.sqrt(3), math.sqrt(2), 1.0

# The flow, written once per grid size (inline base64: see paraview/tests/test_data.py).
n = a.grid
vti = os.path.abspath(os.path.join(a.work, "abc_%d.vti" % n))
if not os.path.exists(vti):
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    img.SetSpacing(*(2 * math.pi / (n - 1),) * 3)
    x = np.arange(n) * 2 * math.pi / (n - 1)
    Z, Y, X = np.meshgrid(x, x, x, indexing="ij")  # VTK order: x fastest
    v = np.stack([A * np.sin(Z) + C * np.cos(Y), B * np.sin(X) + A * np.cos(Z),
                  C * np.sin(Y) + B * np.cos(X)], axis=-1).reshape(-1, 3)
    from vtkmodules.util.numpy_support import numpy_to_vtk
    arr = numpy_to_vtk(np.ascontiguousarray(v), deep=1)
    arr.SetName("velocity")
    img.GetPointData().AddArray(arr)
    w = vtkXMLImageDataWriter()
    w.SetInputData(img)
    w.SetDataModeToBinary()
    w.SetFileName(vti)
    w.Write()

# Seeds: N cube centres on a line through the box, and their 8 N corners for the tracer.
size = 0.2
centres = [np.array([1.0, 1.0, 1.0]) + k * np.array([4.0, 3.0, 2.0]) / max(a.seeds - 1, 1)
           for k in range(a.seeds)]
seed_vtp = os.path.abspath(os.path.join(a.work, "centres_%d.vtp" % a.seeds))
corner_vtp = os.path.abspath(os.path.join(a.work, "corners_%d.vtp" % a.seeds))
for path, pts in ((seed_vtp, centres),
                  (corner_vtp, [c + size * (np.array(o) - 0.5) for c in centres
                                for o in np.ndindex(2, 2, 2)])):
    poly = vtkPolyData()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for q in pts:
        points.InsertNextPoint(*q)
    poly.SetPoints(points)
    w = vtkXMLPolyDataWriter()
    w.SetInputData(poly)
    w.SetDataModeToBinary()
    w.SetFileName(path)
    w.Write()

flow = XMLImageDataReader(FileName=[vti])
seeds = XMLPolyDataReader(FileName=[seed_vtp])
corners = XMLPolyDataReader(FileName=[corner_vtp])
dt = 0.01
sb = StreamBubbles(Input=flow, Seeds=seeds, SeedSize=size, NumberOfSteps=a.steps,
                   TimeStepSize=dt, Erode=0, Split=0, Break=0, Streamlines=0,
                   InterpolateFlowArrays=0)
sb.Vectors = ["POINTS", "velocity"]
mean_speed = math.sqrt(A * A + B * B + C * C)  # rms |v| of ABC flow over its period box
tracer = StreamTracerWithCustomSource(Input=flow, SeedSource=corners)
tracer.Vectors = ["POINTS", "velocity"]
tracer.IntegrationDirection = "FORWARD"
tracer.IntegratorType = "Runge-Kutta 4"
tracer.IntegrationStepUnit = "Length"
tracer.InitialStepLength = dt * mean_speed
tracer.MaximumSteps = a.steps
tracer.MaximumStreamlineLength = 1e6
tracer.TerminalSpeed = 0


def best(fn):
    times = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def run_bubbles():
    # A changed simulation property makes the filter run again (its cache compares property
    # values): the erode clearance, which does nothing with erosion off.
    sb.ErodeClearance = 1.0001e-3 if sb.ErodeClearance == 1e-3 else 1e-3
    sb.UpdatePipeline(a.steps * dt)


flow.UpdatePipeline()
run = best(run_bubbles)
sb.UpdatePropertyInformation()
assert sb.GetProperty("NumberOfRuns").GetData() >= a.repeats, "the run was not repeated"
k = [0]


def surfaces_only():
    k[0] += 1
    sb.UpdatePipeline((k[0] % a.steps) * dt)


surf = best(surfaces_only)


def run_tracer():
    tracer.MaximumSteps = a.steps + 1
    tracer.MaximumSteps = a.steps
    tracer.UpdatePipeline()


trace = best(run_tracer)
traced_points = tracer.GetDataInformation().GetNumberOfPoints()
row = dict(ranks=ranks, seeds=a.seeds, corners=8 * a.seeds, steps=a.steps, grid=n,
           bubbles_run_s=run, bubbles_surfaces_s=surf,
           bubbles_ms_per_step=1e3 * (run - surf) / a.steps,
           tracer_s=trace, tracer_ms_per_step=1e3 * trace / a.steps,
           tracer_points=traced_points)
print("BENCH " + " ".join("%s=%s" % (k2, ("%.4g" % v) if isinstance(v, float) else v)
                          for k2, v in row.items()))
if a.csv:
    new = not os.path.exists(a.csv)
    with open(a.csv, "a") as f:
        if new:
            f.write(",".join(row) + "\n")
        f.write(",".join(str(v) for v in row.values()) + "\n")
