#ifndef vtkStreamBubbles_h
#define vtkStreamBubbles_h
// The Stream Bubbles filter (docs/paraview.md): hexahedral seed cells advected through the steady
// flow of the Input's point vectors, faired into bubble surfaces (Zhang and Pang 2001).
//
// Ports: input 0 "Input" (a vtkDataSet or composite dataset with a point vector array, chosen
// with SetInputArrayToProcess(0, ...)), input 1 "Seeds" (hexahedra, or points as cube centres),
// optional input 2 "Obstacles" (closed surfaces). Output 0: the bubbles at the requested time;
// output 1: their traces up to that time. The filter advertises TIME_STEPS 0, dt, ..., N dt and
// runs the whole simulation once per change of inputs or simulation properties, keeping every
// step; a time request then only builds the surfaces of the cached step.
//
// In parallel (pvbatch / pvserver under MPI) every rank is given the whole Input, Seeds and
// Obstacles (piece 0 of 1) and advances its share of the seeds; the result is the same bubbles,
// bitwise, as on one rank. Structured Input data (image, rectilinear, structured grids, and
// multiblocks of them) has walls as `bubbles run` does: boundary faces at rest, and the sides
// WallSides names, and the faces of holes of hidden points (WallBlanked), become a wall obstacle
// (Wall Obstacles, docs/paraview.md); points in hidden cells, or cells with a hidden point, are
// blanked data, where bubbles erode. Errors (no vector
// array, seeds that are not hexahedra, seeds outside the data, open obstacles) are reported with
// vtkErrorMacro and GetLastError(), and leave the outputs empty.
#include <memory>

#include "BubblesStreamBubblesModule.h"  // for export macro
#include "vtkPolyDataAlgorithm.h"

class BUBBLESSTREAMBUBBLES_EXPORT vtkStreamBubbles : public vtkPolyDataAlgorithm {
 public:
  static vtkStreamBubbles* New();
  vtkTypeMacro(vtkStreamBubbles, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Seeds on port 1, obstacles on port 2.
  void SetSeedsConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetObstaclesConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }

  // Integration (flow::SimulationOptions; defaults are the library's).
  vtkSetClampMacro(IntegrationMethod, int, 0, 2);  ///< 0 Euler, 1 RK2, 2 RK4 (default)
  vtkGetMacro(IntegrationMethod, int);
  vtkSetMacro(TimeStepSize, double);  ///< dt, finite and > 0 (0.01)
  vtkGetMacro(TimeStepSize, double);
  vtkSetClampMacro(NumberOfSteps, int, 0, 1000000);  ///< 100
  vtkGetMacro(NumberOfSteps, int);
  // Life cycle.
  vtkSetMacro(Erode, bool);  ///< on
  vtkGetMacro(Erode, bool);
  vtkSetMacro(ErodeClearance, double);  ///< 1e-3 of the cell size
  vtkGetMacro(ErodeClearance, double);
  vtkSetMacro(Split, bool);  ///< on
  vtkGetMacro(Split, bool);
  vtkSetMacro(SplitClearance, double);  ///< 1e-2 of the cell size
  vtkGetMacro(SplitClearance, double);
  vtkSetMacro(SplitMinChildFraction, double);  ///< 0.1
  vtkGetMacro(SplitMinChildFraction, double);
  vtkSetMacro(Break, bool);  ///< off, as in the paper's Fig. 13
  vtkGetMacro(Break, bool);
  vtkSetMacro(BreakMinSize, double);  ///< 0
  vtkGetMacro(BreakMinSize, double);
  vtkSetMacro(BreakMaxAspectRatio, double);  ///< 4
  vtkGetMacro(BreakMaxAspectRatio, double);
  vtkSetClampMacro(MaxBubbles, int, 1, 100000000);  ///< 100000 (per rank in parallel)
  vtkGetMacro(MaxBubbles, int);
  vtkSetMacro(HolesAreWalls, bool);  ///< on: points in holes of the data erode (VtkFieldOptions)
  vtkGetMacro(HolesAreWalls, bool);
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);  ///< 0: all cores
  vtkGetMacro(NumberOfThreads, int);
  // Walls of structured Input data (vtk_grid_walls.h; flow::WallOptions, flow::wall_obstacle).
  vtkSetMacro(WallObstacles, bool);  ///< on: the grid's wall faces are the first obstacle
  vtkGetMacro(WallObstacles, bool);
  vtkSetMacro(WallSpeedFraction, double);  ///< 1e-3: faces whose 4 points are this slow
  vtkGetMacro(WallSpeedFraction, double);
  vtkSetVector6Macro(WallSides, int);  ///< i-, i+, j-, j+, k-, k+ (non-zero: a wall); all 0
  vtkGetVector6Macro(WallSides, int);
  vtkSetMacro(WallBlanked, bool);  ///< on: faces between live and blanked cells are walls
  vtkGetMacro(WallBlanked, bool);
  // Seeds.
  vtkSetClampMacro(SeedType, int, 0, 2);  ///< 0 automatic, 1 hexahedral cells, 2 points
  vtkGetMacro(SeedType, int);
  vtkSetMacro(SeedSize, double);  ///< edge of the cube seeded at a point (0.1)
  vtkGetMacro(SeedSize, double);
  // Surfaces (geometry::SurfaceOptions).
  vtkSetClampMacro(SurfaceDepth, int, 0, 6);  ///< 2
  vtkGetMacro(SurfaceDepth, int);
  vtkSetClampMacro(Fairing, int, 0, 2);  ///< 0 none, 1 umbrella, 2 curvature-weighted (default)
  vtkGetMacro(Fairing, int);
  // Adaptive subdivision (geometry::AdaptiveOptions; docs/adaptive-subdivision.md): on by
  // default, as in the library; the budget, threshold, rounds and smoothing steps are the library's defaults.
  vtkSetMacro(AdaptiveSubdivision, bool);  ///< on
  vtkGetMacro(AdaptiveSubdivision, bool);
  vtkSetMacro(AdaptiveMaxTriangles, int);  ///< 0: twice the uniform count
  vtkGetMacro(AdaptiveMaxTriangles, int);
  vtkSetMacro(AdaptiveThreshold, double);  ///< 20 degrees
  vtkGetMacro(AdaptiveThreshold, double);
  vtkSetMacro(AdaptiveRounds, int);  ///< 3
  vtkGetMacro(AdaptiveRounds, int);
  vtkSetMacro(AdaptiveRadialIterations, int);  ///< 400
  vtkGetMacro(AdaptiveRadialIterations, int);
  vtkSetMacro(InterpolateFlowArrays, bool);  ///< on: the Input's point arrays at the vertices
  vtkGetMacro(InterpolateFlowArrays, bool);
  // Traces on output 1.
  vtkSetMacro(Streamlines, bool);  ///< on
  vtkGetMacro(Streamlines, bool);
  vtkSetClampMacro(RibbonEdge, int, -1, 11);  ///< -1: no ribbon
  vtkGetMacro(RibbonEdge, int);
  vtkSetClampMacro(TubeFace, int, -1, 5);  ///< -1: no tube
  vtkGetMacro(TubeFace, int);

  /// How many times the simulation has run (a time request does not run it).
  vtkGetMacro(NumberOfRuns, int);
  /// Triangles of the last run's wall obstacle (2 per wall face; 0 without walls).
  vtkGetMacro(NumberOfWallTriangles, int);
  /// The last error message, empty after a successful update.
  const char* GetLastError() const;

 protected:
  vtkStreamBubbles();
  ~vtkStreamBubbles() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int IntegrationMethod = 2;
  double TimeStepSize = 0.01;
  int NumberOfSteps = 100;
  bool Erode = true;
  double ErodeClearance = 1e-3;
  bool Split = true;
  double SplitClearance = 1e-2;
  double SplitMinChildFraction = 0.1;
  bool Break = false;
  double BreakMinSize = 0;
  double BreakMaxAspectRatio = 4;
  int MaxBubbles = 100000;
  bool HolesAreWalls = true;
  int NumberOfThreads = 0;
  bool WallObstacles = true;
  double WallSpeedFraction = 1e-3;
  int WallSides[6] = {0, 0, 0, 0, 0, 0};
  bool WallBlanked = true;
  int SeedType = 0;
  double SeedSize = 0.1;
  int SurfaceDepth = 2;
  int Fairing = 2;
  bool AdaptiveSubdivision;
  int AdaptiveMaxTriangles;
  double AdaptiveThreshold;
  int AdaptiveRounds;
  int AdaptiveRadialIterations;
  bool InterpolateFlowArrays = true;
  bool Streamlines = true;
  int RibbonEdge = -1;
  int TubeFace = -1;
  int NumberOfRuns = 0;
  int NumberOfWallTriangles = 0;

 private:
  vtkStreamBubbles(const vtkStreamBubbles&) = delete;
  void operator=(const vtkStreamBubbles&) = delete;
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
