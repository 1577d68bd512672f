<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="StreamBubbles" class="vtkStreamBubbles" label="Stream Bubbles">
      <Documentation
        long_help="Stream bubbles (Zhang and Pang 2001): hexahedral seed cells advected through a steady flow and faired into surfaces."
        short_help="Volume seeds advected through a steady flow.">
        Every hexahedral cell of Seeds (or a cube of Seed Size at every point of Seeds) is a
        bubble whose 8 corners are advected in lock-step through the point vectors of Input;
        its surface is refined and faired inside the cell's bounding volume. Near Obstacles
        (closed surfaces) and holes of the data bubbles erode or split; over-stretched bubbles
        break when Break is on. Output 0 holds the bubbles at the animation time (arrays
        bubble_id, volume, relative_volume, speed and the Input's point arrays), output 1
        their streamlines, ribbons and tubes. The whole run is computed once per change of
        inputs or properties; playing the animation only builds surfaces. See docs/paraview.md.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_vectors" attribute_type="point" number_of_components="3"/>
        <Documentation>The flow: any dataset with a point vector array.</Documentation>
      </InputProperty>
      <InputProperty name="Seeds" command="SetSeedsConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <Documentation>Seed cells: a dataset whose hexahedra (or voxels) are the seeds, or
        whose points are seed centres (Seed Type, Seed Size): Box, Line, Point Cloud sources.</Documentation>
      </InputProperty>
      <InputProperty name="Obstacles" command="SetObstaclesConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional closed surfaces the flow goes around.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputVectors" label="Vectors" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Vectors" input_domain_name="input_vectors">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point vector array that is the flow.</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="SeedType" label="Seed Type" command="SetSeedType" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="1" text="Hexahedral Cells"/>
          <Entry value="2" text="Points"/>
        </EnumerationDomain>
        <Documentation>Automatic: the hexahedra when Seeds has 3-D cells, otherwise a cube at every point.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SeedSize" label="Seed Size" command="SetSeedSize" number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Edge length of the cube seeded at each point.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="IntegrationMethod" label="Integration Method" command="SetIntegrationMethod" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Euler"/>
          <Entry value="1" text="Runge-Kutta 2"/>
          <Entry value="2" text="Runge-Kutta 4"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimeStepSize" label="Time Step Size" command="SetTimeStepSize" number_of_elements="1" default_values="0.01">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Fixed step dt of the integration (> 0); the animation's time steps are 0, dt, ..., N dt.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfSteps" label="Number Of Steps" command="SetNumberOfSteps" number_of_elements="1" default_values="100">
        <IntRangeDomain name="range" min="0" max="10000"/>
      </IntVectorProperty>

      <IntVectorProperty name="Erode" command="SetErode" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <DoubleVectorProperty name="ErodeClearance" label="Erode Clearance" command="SetErodeClearance" number_of_elements="1" default_values="0.001" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>How far outside the obstacle an eroded corner is put, relative to the cell size.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Split" command="SetSplit" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <DoubleVectorProperty name="SplitClearance" label="Split Clearance" command="SetSplitClearance" number_of_elements="1" default_values="0.01" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SplitMinChildFraction" label="Split Min Child Fraction" command="SetSplitMinChildFraction" number_of_elements="1" default_values="0.1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
      </DoubleVectorProperty>
      <IntVectorProperty name="Break" command="SetBreak" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <DoubleVectorProperty name="BreakMinSize" label="Break Min Size" command="SetBreakMinSize" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BreakMaxAspectRatio" label="Break Max Aspect Ratio" command="SetBreakMaxAspectRatio" number_of_elements="1" default_values="4">
        <DoubleRangeDomain name="range" min="1"/>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaxBubbles" label="Max Bubbles" command="SetMaxBubbles" number_of_elements="1" default_values="100000" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
      </IntVectorProperty>
      <IntVectorProperty name="HolesAreWalls" label="Holes Are Walls" command="SetHolesAreWalls" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Points inside the data's bounds but in no cell (holes cut around solids) erode bubbles instead of retiring them.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="WallObstacles" label="Wall Obstacles" command="SetWallObstacles" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Structured Input (image, rectilinear, structured grids, multiblocks of them): the boundary faces at rest (every point slower than Wall Speed Fraction of the largest speed) and the Wall Sides are walls, as in bubbles run: bubbles split at them and erode against them.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="WallSpeedFraction" label="Wall Speed Fraction" command="SetWallSpeedFraction" number_of_elements="1" default_values="0.001" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="WallObstacles" value="1"/>
        </Hints>
        <Documentation>A boundary face is a wall when the speed at each of its 4 points is below this fraction of the largest speed; 0 turns the rule off.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="WallSides" label="Wall Sides" command="SetWallSides" number_of_elements="6" default_values="0 0 0 0 0 0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="WallObstacles" value="1"/>
        </Hints>
        <Documentation>Whole grid boundaries that are walls whatever the speed: i-, i+, j-, j+, k-, k+ (1: a wall).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="WallBlanked" label="Wall Blanked" command="SetWallBlanked" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="WallObstacles" value="1"/>
        </Hints>
        <Documentation>The faces between live cells and cells with a blanked (hidden) point, such as a PLOT3D IBLANK hole, are walls too, unless another block's data covers the hole. Points in blanked cells erode bubbles either way.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
      </IntVectorProperty>

      <IntVectorProperty name="SurfaceDepth" label="Surface Depth" command="SetSurfaceDepth" number_of_elements="1" default_values="2">
        <IntRangeDomain name="range" min="0" max="6"/>
        <Documentation>Refinement depth: 48 * 4^depth triangles per bubble.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Fairing" command="SetFairing" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None"/>
          <Entry value="1" text="Umbrella"/>
          <Entry value="2" text="Curvature Weighted"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="AdaptiveSubdivision" label="Adaptive Subdivision" command="SetAdaptiveSubdivision" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Refine each bubble's faired surface where it bends, after the uniform depth (red-green, no T-junctions; docs/adaptive-subdivision.md): each bubble then has its own triangles, up to Adaptive Max Triangles. On by default; at Surface Depth 0 the surface stays the control mesh. Smoother folds (sheared, twisted, needle and thin cells) at 1.6 (cube-like cells) to 4 times (thin and needle cells) the surface time of uniform depth. Off: uniform depth only, the paper's 48 * 4^d triangles.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AdaptiveMaxTriangles" label="Adaptive Max Triangles" command="SetAdaptiveMaxTriangles" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="196608"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="AdaptiveSubdivision" value="1"/>
        </Hints>
        <Documentation>Triangle budget of each bubble: 0 is twice the uniform count (1,536 at depth 2); otherwise at least the depth's uniform count 48 * 4^depth.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AdaptiveThreshold" label="Adaptive Threshold" command="SetAdaptiveThreshold" number_of_elements="1" default_values="20" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="179.999"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="AdaptiveSubdivision" value="1"/>
        </Hints>
        <Documentation>Edges whose two triangles' normals differ by more than this many degrees are refined.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="AdaptiveRounds" label="Adaptive Rounds" command="SetAdaptiveRounds" number_of_elements="1" default_values="3" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="8"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="AdaptiveSubdivision" value="1"/>
        </Hints>
        <Documentation>Refinement rounds; each can split a triangle the one before made.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AdaptiveRadialIterations" label="Adaptive Radial Iterations" command="SetAdaptiveRadialIterations" number_of_elements="1" default_values="400" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="10000"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="AdaptiveSubdivision" value="1"/>
        </Hints>
        <Documentation>Radial smoothing steps on the refined surface.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InterpolateFlowArrays" label="Interpolate Flow Arrays" command="SetInterpolateFlowArrays" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Every point array of Input (the Vectors too, with their 3 components) interpolated at the bubble vertices with the containing cell's weights; vertices in no cell get 0 and vtkValidPointMask = 0.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Streamlines" command="SetStreamlines" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="RibbonEdge" label="Ribbon Edge" command="SetRibbonEdge" number_of_elements="1" default_values="-1">
        <IntRangeDomain name="range" min="-1" max="11"/>
        <Documentation>Hex edge (0..11) whose two corners span a stream ribbon; -1 for none.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TubeFace" label="Tube Face" command="SetTubeFace" number_of_elements="1" default_values="-1">
        <IntRangeDomain name="range" min="-1" max="5"/>
        <Documentation>Hex face (0..5) whose polygon sweeps a stream tube; -1 for none.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfRuns" command="GetNumberOfRuns" information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>How many times the simulation has run (time requests do not run it).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfWallTriangles" command="GetNumberOfWallTriangles" information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>Triangles of the last run's wall obstacle, 2 per wall face (0: no walls).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="LastError" command="GetLastError" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>The last error, empty after a successful update.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1">
        <TimeStepsInformationHelper/>
      </DoubleVectorProperty>
      <OutputPort name="Bubbles" index="0"/>
      <OutputPort name="Traces" index="1"/>
      <Hints>
        <ShowInMenu category="Flow Field Analysis"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
