"""The sizes docs/distributed.md estimates its traffic from: how often a bubble would change owner
between two slab pieces split at x = pi, how many straddle the split, and how far bubbles spread
(the ghost width), for the benchmark's ABC run (64 seeds of edge 0.2, 100 RK4 steps of dt 0.01,
life cycle off). Run bench_stream_bubbles.py --work DIR first (it writes the data):

  pvbatch measure_migration.py PLUGIN DIR
"""
import math
import os
import sys

import numpy as np
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

plugin, work = sys.argv[1], sys.argv[2]
LoadPlugin(plugin, ns=globals())
flow = XMLImageDataReader(FileName=[os.path.join(work, "abc_64.vti")])
seeds = XMLPolyDataReader(FileName=[os.path.join(work, "centres_64.vtp")])
steps = 100
sb = StreamBubbles(Input=flow, Seeds=seeds, SeedSize=0.2, NumberOfSteps=steps, TimeStepSize=0.01,
                   Erode=0, Split=0, Break=0, Streamlines=1, InterpolateFlowArrays=0,
                   SurfaceDepth=0)
sb.Vectors = ["POINTS", "velocity"]
sb.UpdatePipeline(steps * 0.01)
traces = sb.GetClientSideObject().GetOutputDataObject(1)
ids = vtk_to_numpy(traces.GetPointData().GetArray("bubble_id"))
n = int(ids.max()) + 1
# 8 corner polylines of steps + 1 points per bubble, in bubble and corner order.
corners = vtk_to_numpy(traces.GetPoints().GetData()).reshape(n, 8, steps + 1, 3)
owner = (corners[:, 0, :, 0] >= math.pi).astype(int)  # by corner 0
changes = int((owner[:, 1:] != owner[:, :-1]).sum())
lo, hi = corners[..., 0].min(axis=1), corners[..., 0].max(axis=1)
straddling = int(((lo < math.pi) & (hi >= math.pi)).sum())
extent = (corners.max(axis=1) - corners.min(axis=1)).max(axis=-1)
print("bubbles %d, steps %d: %d owner changes (%.2f %% of the bubbles per step), %.1f %% of "
      "bubble-steps straddle x = pi, extent mean %.3f max %.3f"
      % (n, steps, changes, 100.0 * changes / steps / n, 100.0 * straddling / (n * (steps + 1)),
         extent.mean(), extent.max()))
