"""paraview.parallel_np* and paraview.pvserver_np2: the filter under `mpirun -np N pvbatch`, or
in `mpirun -np N pvserver` driven by this script in `pvpython` (ABC flow on image data, which the
reader partitions, eight seeds along a line, break on, down to the seed size): every rank advances
its share of the seeds; the bubbles of the last step, gathered to this process, are written to the
file named by the argument for compare_outputs.py, and the same run with Max Bubbles low enough to
be reached, and bubbles split at the walls of an O-grid post. Arguments: output file, expected number of ranks, and for pvserver its port."""
import math
import os
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import *
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

import test_data as td

out_path, ranks = sys.argv[1], int(sys.argv[2])
if len(sys.argv) > 3:  # a client of pvserver: the filter runs in the server's ranks
    Connect("localhost", int(sys.argv[3]))
    partitions = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    td.check(partitions == ranks, "pvserver runs on %d rank(s)" % partitions)
    LoadPlugin(td.plugin_path(), remote=True, ns=globals())
else:
    LoadPlugin(td.plugin_path(), ns=globals())
    pm = servermanager.vtkProcessModule.GetProcessModule()
    td.check(pm.GetNumberOfLocalPartitions() == ranks,
             "pvbatch runs on %d rank(s)" % pm.GetNumberOfLocalPartitions())


def abc(x, y, z, A=math.sqrt(3), B=math.sqrt(2), C=1.0):
    return (A * math.sin(z) + C * math.cos(y), B * math.sin(x) + A * math.cos(z),
            C * math.sin(y) + B * math.cos(x))


path = os.path.join(os.getcwd(), "abc_np%d.vti" % ranks)
td.write(td.image(abc, (0, 0, 0), (4, 4, 4), (33, 33, 33)), path)
reader = XMLImageDataReader(FileName=[path])
reader.UpdatePipeline()
td.check(reader.GetDataInformation().GetNumberOfPoints() >= 33 ** 3,
         "the reader's output is partitioned over the ranks (%d points in all)"
         % reader.GetDataInformation().GetNumberOfPoints())
seeds = Line(Point1=[1, 1, 1], Point2=[3, 3, 3], Resolution=7)
# ABC flow stretches bubbles fast: breaking stops at the seed size (Break Min Size), or the
# population would grow to ~1e5 by step 60.
sb = StreamBubbles(Input=reader, Seeds=seeds, SeedSize=0.3, NumberOfSteps=30, TimeStepSize=0.02,
                   Break=1, BreakMinSize=0.3, RibbonEdge=0, TubeFace=5)
sb.Vectors = ["POINTS", "velocity"]
t = 30 * 0.02
bubbles = td.fetch(sb, 0, t)
traces = td.fetch(sb, 1, t)
ids = td.point_array(bubbles, "bubble_id")
td.check(len(set(ids)) > 8, "bubbles broke: %d bubbles alive from 8 seeds" % len(set(ids)))
if ranks > 1:
    share = [td.fetch(sb, 0, t, rank=r).GetNumberOfPoints() for r in range(ranks)]
    td.check(all(s > 0 for s in share) and sum(share) == bubbles.GetNumberOfPoints(),
             "every rank holds a share of the bubbles (%s vertices)" % share)
# Max Bubbles counts the whole population: a cap the run reaches (the population stops at
# 12 bubbles, from 8 seeds) gives the same bubbles on any number of ranks.
capped_filter = StreamBubbles(Input=reader, Seeds=seeds, SeedSize=0.3, NumberOfSteps=30,
                              TimeStepSize=0.02, Break=1, BreakMinSize=0.3, MaxBubbles=12)
capped_filter.Vectors = ["POINTS", "velocity"]
capped = td.fetch(capped_filter, 0, t)
capped_ids = set(td.point_array(capped, "bubble_id"))
td.check(8 < len(capped_ids) <= 2 * 12,
         "the cap stopped breaking: %d bubbles alive (cap 12)" % len(capped_ids))
td.check(len(capped_ids) < len(set(ids)), "the cap was reached (%d < %d bubbles)"
         % (len(capped_ids), len(set(ids))))
# Walls (docs/paraview.md, "Walls of structured data"): every rank builds the same wall obstacle
# from the whole O-grid around a post at rest, so the bubbles that split at it are the same too.
post = td.write(td.post_o_grid(), os.path.join(os.getcwd(), "post_np%d.vts" % ranks))
walled_filter = StreamBubbles(Input=XMLStructuredGridReader(FileName=[post]),
                              Seeds=Line(Point1=[-1.3, -0.2, 0.5], Point2=[-1.3, 0.2, 0.5],
                                         Resolution=3),
                              SeedSize=0.3, NumberOfSteps=150, TimeStepSize=0.02, SurfaceDepth=1)
walled_filter.Vectors = ["POINTS", "velocity"]
walled = td.fetch(walled_filter, 0, 3.0)
splits = walled.GetFieldData().GetArray("event_counts").GetValue(1)
td.check(splits >= 4, "the 4 bubbles split at the post's walls (%d splits)" % splits)
for data, suffix in ((bubbles, ""), (traces, "_traces"), (capped, "_capped"), (walled, "_walls")):
    w = vtkXMLPolyDataWriter()
    w.SetInputData(data)
    w.SetDataModeToBinary()
    w.SetFileName(out_path.replace(".vtp", suffix + ".vtp"))
    td.check(w.Write() == 1, "wrote " + w.GetFileName())
print("PASSED")
