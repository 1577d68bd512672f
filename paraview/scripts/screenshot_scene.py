"""The pipeline of docs/images/paraview-window.png, run inside the ParaView GUI
(paraview --script=...): a uniform stream on an unstructured grid with a spherical hole, the
sphere as the Obstacles input, one wide bubble split by it; bubbles coloured by relative volume,
their corner streamlines by time, at t = 1.2. The data files are written by screenshot.sh
(make_screenshot_data.py) first; BUBBLES_PARAVIEW_PLUGIN and BUBBLES_SHOT_DIR name the plugin
and that folder."""
import os

from paraview.simple import *

LoadPlugin(os.environ["BUBBLES_PARAVIEW_PLUGIN"], ns=globals())
d = os.environ["BUBBLES_SHOT_DIR"]
grid = XMLUnstructuredGridReader(registrationName="hole.vtu",
                                 FileName=[os.path.join(d, "hole.vtu")])
grid.UpdatePipeline()  # so that the Vectors list of the filter's panel is filled
sphere = Sphere(registrationName="Sphere", Radius=0.3, ThetaResolution=48, PhiResolution=24)
seeds = Line(registrationName="Seeds", Point1=[-1.2, 0, -0.45], Point2=[-1.2, 0, 0.45],
             Resolution=1)
sb = StreamBubbles(registrationName="StreamBubbles1", Input=grid, Seeds=seeds, Obstacles=sphere,
                   SeedSize=0.7, NumberOfSteps=200, TimeStepSize=0.01)
sb.Vectors = ["POINTS", "velocity"]
sb.UpdatePipelineInformation()
sb.UpdatePipeline(1.2)  # the run, so that colour ranges are known when the arrays are shown
view = GetActiveViewOrCreate("RenderView")
# The time first: at t = 0 the traces are empty (a path needs two steps) and have no arrays.
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = 1.2
GetTimeKeeper().Time = 1.2
outline = Show(Outline(Input=grid), view)
outline.DiffuseColor = [0.6, 0.6, 0.6]
Show(sphere, view).DiffuseColor = [0.85, 0.85, 0.8]
bubbles = Show(OutputPort(sb, 0), view)
ColorBy(bubbles, ("POINTS", "relative_volume"))
bubbles.LookupTable = GetColorTransferFunction("relative_volume")
bubbles.LookupTable.ApplyPreset("Viridis (matplotlib)", True)
bubbles.LookupTable.RescaleTransferFunction(0.7, 1.0)
bubbles.SetScalarBarVisibility(view, True)
bar = GetScalarBar(bubbles.LookupTable, view)
bar.WindowLocation = "Upper Right Corner"
bar.ScalarBarLength = 0.3
bar.TitleFontSize = 12
bar.LabelFontSize = 10
traces = Show(OutputPort(sb, 1), view)
ColorBy(traces, ("POINTS", "time"))
traces.LookupTable = GetColorTransferFunction("time")
traces.LookupTable.ApplyPreset("Cool to Warm", True)
traces.LookupTable.RescaleTransferFunction(0.0, 1.2)
traces.LineWidth = 2
view.CameraPosition = [-1.0, -2.9, 1.5]
view.CameraFocalPoint = [0.0, 0, 0]
view.CameraViewUp = [0, 0, 1]
view.OrientationAxesVisibility = 1
SetActiveSource(sb)
Render()
