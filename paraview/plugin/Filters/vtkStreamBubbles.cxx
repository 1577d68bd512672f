#include "vtkStreamBubbles.h"

#include <vtkAppendFilter.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnstructuredGrid.h>

#include <array>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "bubble_run.h"
#include "geometry/exceptions.h"
#include "geometry/surface.h"
#include "vtk_grid_walls.h"
#include "vtk_inputs.h"
#include "vtk_outputs.h"
#include "vtk_vector_field.h"

namespace bp = bubbles::paraview;

namespace {

// What a run depends on, besides the inputs' data: compared value by value, so that changing a
// surface or trace property (or the time) never re-runs the simulation.
struct RunKey {
  std::vector<double> input, seeds, obstacles;
  std::string array;
  int method = 0, steps = 0, max_bubbles = 0, threads = 0, seed_type = 0, piece = 0, pieces = 1;
  double dt = 0, erode_clearance = 0, split_clearance = 0, split_fraction = 0, break_size = 0,
         break_ratio = 0, seed_size = 0, wall_fraction = 0;
  bool erode = false, split = false, break_on = false, holes = false, walls = false,
       wall_blanked = false;
  std::array<bool, 6> wall_sides{};
  auto tie() const {
    return std::tie(input, seeds, obstacles, array, method, steps, max_bubbles, threads, seed_type,
                    piece, pieces, dt, erode_clearance, split_clearance, split_fraction, break_size,
                    break_ratio, seed_size, wall_fraction, erode, split, break_on, holes, walls,
                    wall_blanked, wall_sides);
  }
  bool operator==(const RunKey& o) const { return tie() == o.tie(); }
};

// What identifies an input's content without reading it: per leaf the sizes, the bounds and the
// modification times of the arrays that hold its points, cells and point data. Not the data
// object's own MTime: ParaView hands filters a shallow copy of each output (its post filter)
// that is made again for every time request, with a new MTime but the same arrays.
std::vector<double> fingerprint(vtkDataObject* data) {
  std::vector<double> f;
  auto add_leaf = [&f](vtkDataSet* ds) {
    f.push_back(ds->GetDataObjectType());
    f.push_back(static_cast<double>(ds->GetNumberOfPoints()));
    f.push_back(static_cast<double>(ds->GetNumberOfCells()));
    double b[6];
    ds->GetBounds(b);
    f.insert(f.end(), b, b + 6);
    if (auto* ps = vtkPointSet::SafeDownCast(ds))
      if (ps->GetPoints()) f.push_back(static_cast<double>(ps->GetPoints()->GetData()->GetMTime()));
    if (auto* ug = vtkUnstructuredGrid::SafeDownCast(ds))
      if (ug->GetCells()) f.push_back(static_cast<double>(ug->GetCells()->GetMTime()));
    if (auto* pd = vtkPolyData::SafeDownCast(ds))
      for (vtkCellArray* c : {pd->GetVerts(), pd->GetLines(), pd->GetPolys(), pd->GetStrips()})
        if (c) f.push_back(static_cast<double>(c->GetMTime()));
    if (auto* img = vtkImageData::SafeDownCast(ds)) {
      int e[6];
      img->GetExtent(e);
      f.insert(f.end(), e, e + 6);
      f.insert(f.end(), img->GetSpacing(), img->GetSpacing() + 3);
    }
    vtkPointData* pd = ds->GetPointData();
    for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
      if (vtkAbstractArray* array = pd->GetAbstractArray(a))
        f.push_back(static_cast<double>(array->GetMTime()));
  };
  if (auto* ds = vtkDataSet::SafeDownCast(data)) {
    add_leaf(ds);
  } else if (auto* composite = vtkCompositeDataSet::SafeDownCast(data)) {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      if (auto* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject())) add_leaf(leaf);
  }
  return f;
}

// The Input as one dataset: a composite's leaves appended into one unstructured grid.
vtkSmartPointer<vtkDataSet> flow_data(vtkDataObject* input) {
  if (auto* ds = vtkDataSet::SafeDownCast(input)) {
    vtkSmartPointer<vtkDataSet> copy;
    copy.TakeReference(ds->NewInstance());
    copy->ShallowCopy(ds);  // the field keeps it; the upstream may reuse its output object
    return copy;
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(input);
  if (!composite) return nullptr;
  std::vector<vtkDataSet*> leaves;
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(composite->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    if (auto* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject()))
      if (leaf->GetNumberOfCells() > 0) leaves.push_back(leaf);
  if (leaves.empty()) return nullptr;
  // vtkAppendFilter keeps only the arrays every leaf has: a leaf without a ghost array gets one
  // of zeros (nothing hidden), so that another leaf's blanking survives the append.
  const char* ghost = vtkDataSetAttributes::GhostArrayName();
  bool point_ghosts = false, cell_ghosts = false;
  for (vtkDataSet* leaf : leaves) {
    point_ghosts = point_ghosts || leaf->GetPointData()->HasArray(ghost);
    cell_ghosts = cell_ghosts || leaf->GetCellData()->HasArray(ghost);
  }
  auto append = vtkSmartPointer<vtkAppendFilter>::New();
  for (vtkDataSet* leaf : leaves) {
    const bool add_points = point_ghosts && !leaf->GetPointData()->HasArray(ghost);
    const bool add_cells = cell_ghosts && !leaf->GetCellData()->HasArray(ghost);
    if (!add_points && !add_cells) {
      append->AddInputData(leaf);
      continue;
    }
    vtkSmartPointer<vtkDataSet> copy;
    copy.TakeReference(leaf->NewInstance());
    copy->ShallowCopy(leaf);
    if (add_points) copy->AllocatePointGhostArray();  // zero-filled
    if (add_cells) copy->AllocateCellGhostArray();
    append->AddInputData(copy);
  }
  append->MergePointsOff();
  append->Update();
  return vtkSmartPointer<vtkDataSet>(append->GetOutput());
}

// The name of the active point vectors (of the first leaf of a composite), "" when none.
std::string active_vectors(vtkDataObject* input) {
  vtkDataSet* ds = vtkDataSet::SafeDownCast(input);
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(input)) {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !ds && !it->IsDoneWithTraversal(); it->GoToNextItem())
      ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
  }
  vtkDataArray* v = ds ? ds->GetPointData()->GetVectors() : nullptr;
  return v && v->GetName() ? v->GetName() : "";
}

// The run's key from the filter's simulation properties and its inputs' fingerprints.
RunKey run_key(vtkStreamBubbles* f, vtkDataObject* input, vtkDataObject* seeds,
               vtkDataObject* obstacles, int piece, int pieces) {
  RunKey key;
  key.input = fingerprint(input);
  key.seeds = fingerprint(seeds);
  key.obstacles = fingerprint(obstacles);
  vtkInformation* array_info = f->GetInputArrayInformation(0);
  if (array_info && array_info->Has(vtkDataObject::FIELD_NAME()))
    key.array = array_info->Get(vtkDataObject::FIELD_NAME());
  if (key.array.empty()) key.array = active_vectors(input);
  key.method = f->GetIntegrationMethod();
  key.steps = f->GetNumberOfSteps();
  key.max_bubbles = f->GetMaxBubbles();
  key.threads = f->GetNumberOfThreads();
  key.seed_type = f->GetSeedType();
  key.piece = piece;
  key.pieces = pieces;
  key.dt = f->GetTimeStepSize();
  key.erode_clearance = f->GetErodeClearance();
  key.split_clearance = f->GetSplitClearance();
  key.split_fraction = f->GetSplitMinChildFraction();
  key.break_size = f->GetBreakMinSize();
  key.break_ratio = f->GetBreakMaxAspectRatio();
  key.seed_size = f->GetSeedSize();
  key.erode = f->GetErode();
  key.split = f->GetSplit();
  key.break_on = f->GetBreak();
  key.holes = f->GetHolesAreWalls();
  key.walls = f->GetWallObstacles();
  key.wall_fraction = f->GetWallSpeedFraction();
  key.wall_blanked = f->GetWallBlanked();
  for (int s = 0; s < 6; ++s) key.wall_sides[s] = f->GetWallSides()[s] != 0;
  return key;
}

}  // namespace

struct vtkStreamBubbles::Internals {
  bool valid = false;
  RunKey key;
  std::shared_ptr<bp::VtkVectorField> field;
  bp::RunRecord record;
  std::string last_error;
};

vtkStandardNewMacro(vtkStreamBubbles);

vtkStreamBubbles::vtkStreamBubbles() : Internal(new Internals) {
  // The adaptive defaults are the library's (a default-constructed AdaptiveOptions).
  const bubbles::geometry::AdaptiveOptions adaptive;
  this->AdaptiveSubdivision = adaptive.enabled;
  this->AdaptiveMaxTriangles = adaptive.max_triangles;
  this->AdaptiveThreshold = adaptive.angle_threshold_deg;
  this->AdaptiveRounds = adaptive.rounds;
  this->AdaptiveRadialIterations = adaptive.radial_iterations;
  this->SetNumberOfInputPorts(3);
  this->SetNumberOfOutputPorts(2);
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS,
                               vtkDataSetAttributes::VECTORS);
}

vtkStreamBubbles::~vtkStreamBubbles() = default;

const char* vtkStreamBubbles::GetLastError() const {
  return this->Internal->last_error.c_str();
}

int vtkStreamBubbles::FillInputPortInformation(int port, vtkInformation* info) {
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  if (port == 2) info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkStreamBubbles::RequestInformation(vtkInformation*, vtkInformationVector**,
                                         vtkInformationVector* outputs) {
  const int n = this->NumberOfSteps;
  std::vector<double> times(n + 1);
  for (int k = 0; k <= n; ++k) times[k] = k * this->TimeStepSize;
  const double range[2] = {0, n * this->TimeStepSize};
  for (int p = 0; p < 2; ++p) {
    vtkInformation* out = outputs->GetInformationObject(p);
    out->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), n + 1);
    out->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    out->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  }
  return 1;
}

int vtkStreamBubbles::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputs,
                                          vtkInformationVector*) {
  // Every rank needs all of the flow, the seeds and the obstacles (docs/paraview.md), at the
  // (steady) flow's own time: the bubbles' time is the filter's, not the data's.
  for (int port = 0; port < 3; ++port)
    for (int c = 0; c < inputs[port]->GetNumberOfInformationObjects(); ++c) {
      vtkInformation* in = inputs[port]->GetInformationObject(c);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
      in->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    }
  return 1;
}

int vtkStreamBubbles::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                  vtkInformationVector* outputs) {
  Internals& I = *this->Internal;
  vtkInformation* out0 = outputs->GetInformationObject(0);
  vtkPolyData* bubbles_out = vtkPolyData::GetData(outputs, 0);
  vtkPolyData* traces_out = vtkPolyData::GetData(outputs, 1);
  vtkDataObject* input = vtkDataObject::GetData(inputs[0], 0);
  vtkDataObject* seeds = vtkDataObject::GetData(inputs[1], 0);
  vtkDataObject* obstacles = inputs[2]->GetNumberOfInformationObjects() > 0
                                 ? vtkDataObject::GetData(inputs[2], 0)
                                 : nullptr;

  // The partition: the piece ParaView asks this rank for, when the pieces are the ranks.
  int piece = out0->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  int pieces = out0->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool collective = controller && controller->GetNumberOfProcesses() == pieces &&
                          controller->GetLocalProcessId() == piece && pieces > 1;
  if (!collective) piece = 0, pieces = 1;

  const RunKey key = run_key(this, input, seeds, obstacles, piece, pieces);

  try {
    if (!(I.valid && I.key == key)) {
      I.valid = false;
      I.record = {};
      I.field.reset();
      this->NumberOfWallTriangles = 0;
      vtkSmartPointer<vtkDataSet> data = flow_data(input);
      auto obstacle_list = bp::obstacles_from_vtk(obstacles);
      // The grid's walls, built by the library as for `bubbles run`; the VTK-backed field has
      // none of its own, so the obstacle goes first into the run's obstacles here, where
      // SimulationOptions::wall_obstacles would put it for a grid field (flow/simulation.h).
      bp::GridWalls walls;
      if (this->WallObstacles) {
        bp::WallSettings wall_settings;
        wall_settings.speed_fraction = this->WallSpeedFraction;
        wall_settings.sides = key.wall_sides;
        wall_settings.blanked_walls = this->WallBlanked;
        walls = bp::grid_walls(input, key.array, wall_settings);
      }
      bp::VtkFieldOptions field_options;
      field_options.holes_are_walls = this->HolesAreWalls;
      field_options.walls = walls.grid;
      I.field = std::make_shared<bp::VtkVectorField>(data, key.array, obstacle_list, field_options);
      if (walls.obstacle) {
        obstacle_list.insert(obstacle_list.begin(), walls.obstacle);
        this->NumberOfWallTriangles = static_cast<int>(walls.obstacle->triangles().size());
      }
      bp::SeedOptions seed_options;
      seed_options.mode = static_cast<bp::SeedMode>(this->SeedType);
      seed_options.size = this->SeedSize;
      const auto seed_cells = bp::seeds_from_vtk(seeds, seed_options);

      bp::RunSettings settings;
      auto& o = settings.simulation;
      o.method = static_cast<bubbles::flow::Method>(this->IntegrationMethod);
      o.dt = this->TimeStepSize;
      o.erode = this->Erode;
      o.erode_options.clearance = this->ErodeClearance;
      o.split = this->Split;
      o.split_options.clearance = this->SplitClearance;
      o.split_options.min_child_fraction = this->SplitMinChildFraction;
      o.break_enabled = this->Break;
      o.break_options.min_size = this->BreakMinSize;
      o.break_options.max_aspect_ratio = this->BreakMaxAspectRatio;
      o.max_bubbles = this->MaxBubbles;
      o.threads = this->NumberOfThreads;
      settings.steps = this->NumberOfSteps;
      bp::SumOverRanks sum = [&](std::vector<std::int64_t>& v) {
        if (!collective) return;
        std::vector<long long> send(v.begin(), v.end()), receive(v.size());
        controller->AllReduce(send.data(), receive.data(), static_cast<vtkIdType>(v.size()),
                              vtkCommunicator::SUM_OP);
        for (std::size_t i = 0; i < v.size(); ++i) v[i] = receive[i];
      };
      I.record = bp::run_bubbles(I.field, obstacle_list, seed_cells, settings, piece, pieces, sum);
      I.key = key;
      I.valid = true;
      ++this->NumberOfRuns;
    }

    // The requested time's step (the nearest; times outside the run are clamped).
    int step = 0;
    if (out0->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())) {
      const double t = out0->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
      step = static_cast<int>(std::lround(t / I.record.dt));
    }
    step = std::max(0, std::min(step, I.record.recording.size() - 1));

    bubbles::geometry::SurfaceOptions surface;
    surface.depth = this->SurfaceDepth;
    surface.fairing = static_cast<bubbles::geometry::FairingOperator>(this->Fairing);
    // Checked by the library (make_surface): a bad value is an InvalidInput naming it.
    surface.adaptive.enabled = this->AdaptiveSubdivision;
    surface.adaptive.max_triangles = this->AdaptiveMaxTriangles;
    surface.adaptive.angle_threshold_deg = this->AdaptiveThreshold;
    surface.adaptive.rounds = this->AdaptiveRounds;
    surface.adaptive.radial_iterations = this->AdaptiveRadialIterations;
    int must_break = 0;
    auto surfaces = bp::bubble_surfaces(I.record.recording.step(step), surface, must_break);
    if (must_break > 0)
      vtkWarningMacro(<< must_break << " bubble(s) at step " << step
                      << " cannot be faired (not star-shaped) and are shown unfaired; "
                         "turn Break on to cut them");
    if (this->InterpolateFlowArrays) {
      vtkNew<vtkPointData> flow_arrays;
      I.field->interpolate_point_data(surfaces->GetPoints(), flow_arrays);
      // Under their own names, except where a bubble array has the name (an Input array
      // "speed"): then as "input_<name>", so that neither hides the other (docs/paraview.md).
      for (int a = 0; a < flow_arrays->GetNumberOfArrays(); ++a) {
        vtkAbstractArray* array = flow_arrays->GetAbstractArray(a);
        const std::string name = array->GetName() ? array->GetName() : "";
        if (surfaces->GetPointData()->HasArray(name.c_str()))
          array->SetName(("input_" + name).c_str());
        surfaces->GetPointData()->AddArray(array);
      }
    }
    bubbles_out->ShallowCopy(surfaces);
    auto counts = vtkSmartPointer<vtkIdTypeArray>::New();
    counts->SetName("event_counts");  // erode, split, break, extinguish, leave, seed (all ranks)
    for (auto c : I.record.event_counts) counts->InsertNextValue(c);
    bubbles_out->GetFieldData()->AddArray(counts);

    bp::TraceSettings traces;
    traces.streamlines = this->Streamlines;
    traces.ribbon_edge = this->RibbonEdge;
    traces.tube_face = this->TubeFace;
    traces_out->ShallowCopy(bp::bubble_traces(I.record, step, traces));

    const double t = step * I.record.dt;
    bubbles_out->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
    traces_out->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
    I.last_error.clear();
  } catch (const std::exception& e) {
    I.valid = false;
    I.last_error = e.what();
    bubbles_out->Initialize();
    traces_out->Initialize();
    vtkErrorMacro(<< "Stream Bubbles: " << e.what());
    return 1;  // the error is reported; the empty outputs keep downstream filters working
  }
  return 1;
}

void vtkStreamBubbles::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfSteps: " << this->NumberOfSteps << "\n"
     << indent << "TimeStepSize: " << this->TimeStepSize << "\n"
     << indent << "NumberOfRuns: " << this->NumberOfRuns << "\n";
}
