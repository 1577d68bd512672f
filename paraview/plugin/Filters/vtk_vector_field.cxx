#include "vtk_vector_field.h"

#include <vtkCellData.h>
#include <vtkCharArray.h>
#include <vtkDataArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

#include "geometry/exceptions.h"

namespace bubbles::paraview {

struct VtkVectorField::ThreadCache {
  vtkSmartPointer<vtkGenericCell> cell = vtkSmartPointer<vtkGenericCell>::New();
  std::vector<double> weights;
  vtkSmartPointer<vtkIdList> candidates = vtkSmartPointer<vtkIdList>::New();
};

std::vector<std::uint8_t> hidden_entries(vtkDataSetAttributes* attributes, vtkIdType count,
                                         unsigned char bit) {
  vtkDataArray* ghost = attributes->GetArray(vtkDataSetAttributes::GhostArrayName());
  if (ghost == nullptr || ghost->GetNumberOfComponents() != 1 ||
      ghost->GetNumberOfTuples() != count)
    return {};
  std::vector<std::uint8_t> out(static_cast<std::size_t>(count), 0);
  bool any = false;
  for (vtkIdType i = 0; i < count; ++i)
    if (static_cast<unsigned>(ghost->GetTuple1(i)) & bit) out[i] = 1, any = true;
  if (!any) out.clear();
  return out;
}

namespace {
std::atomic<std::uint64_t> next_instance{1};

// Per cell 1 when it is hidden or has a hidden point (docs/paraview.md, "Blanked points");
// empty when nothing is hidden. Serial, once per field.
std::vector<std::uint8_t> blanked_cells(vtkDataSet* data, const std::vector<std::uint8_t>& points,
                                        std::vector<std::uint8_t> cells) {
  if (points.empty()) return cells;
  const vtkIdType n = data->GetNumberOfCells();
  cells.resize(static_cast<std::size_t>(n), 0);
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < n; ++c) {
    if (cells[c]) continue;
    data->GetCellPoints(c, ids);
    for (vtkIdType j = 0; j < ids->GetNumberOfIds() && !cells[c]; ++j)
      if (points[static_cast<std::size_t>(ids->GetId(j))]) cells[c] = 1;
  }
  return cells;
}
}  // namespace

VtkVectorField::VtkVectorField(vtkDataSet* data, const std::string& array_name,
                               std::vector<std::shared_ptr<const geometry::Obstacle>> obstacles,
                               const VtkFieldOptions& options)
    : data_(data), array_name_(array_name), obstacles_(std::move(obstacles)), options_(options) {
  if (data == nullptr || data->GetNumberOfCells() == 0)
    throw InvalidInput("Input: the flow data has no cells");
  vtkDataArray* array = data->GetPointData()->GetArray(array_name.c_str());
  if (array == nullptr) {
    std::string what = array_name.empty() ? std::string("no vector array is selected")
                                          : "there is no point array '" + array_name + "'";
    if (data->GetCellData()->GetArray(array_name.c_str()) != nullptr)
      what = "'" + array_name +
             "' is a cell array; the filter needs point vectors "
             "(apply Cell Data to Point Data first)";
    throw InvalidInput("Input: " + what);
  }
  if (array->GetNumberOfComponents() != 3)
    throw InvalidInput("Input: point array '" + array_name + "' has " +
                       std::to_string(array->GetNumberOfComponents()) +
                       " components; the filter needs 3-component vectors");
  const vtkIdType n = data->GetNumberOfPoints();
  velocity_.resize(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) array->GetTuple(i, &velocity_[3 * i]);
  // VTK's structured grids give hidden cells as empty cells, which no locator finds: the field
  // locates in a copy without the ghost arrays and answers blanked from its own flags instead.
  vtkSmartPointer<vtkDataSet> located;
  located.TakeReference(data->NewInstance());
  located->ShallowCopy(data);
  located->GetPointData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  located->GetCellData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  data_ = located;
  blanked_ = blanked_cells(
      data_, hidden_entries(data->GetPointData(), n, vtkDataSetAttributes::HIDDENPOINT),
      hidden_entries(data->GetCellData(), data->GetNumberOfCells(),
                     vtkDataSetAttributes::HIDDENCELL));
  // Blanked data may be NaN: only the points of a live cell are ever interpolated, and only
  // they must be finite (the others are set to 0).
  std::vector<std::uint8_t> used;
  if (!blanked_.empty()) {
    used.resize(static_cast<std::size_t>(n), 0);
    auto ids = vtkSmartPointer<vtkIdList>::New();
    for (vtkIdType c = 0; c < data_->GetNumberOfCells(); ++c) {
      if (blanked_[c]) continue;
      data_->GetCellPoints(c, ids);
      for (vtkIdType j = 0; j < ids->GetNumberOfIds(); ++j) used[ids->GetId(j)] = 1;
    }
  }
  for (std::size_t i = 0; i < velocity_.size(); ++i) {
    if (!used.empty() && !used[i / 3]) {
      velocity_[i] = 0;
    } else if (!std::isfinite(velocity_[i])) {
      throw InvalidInput("Input: point array '" + array_name + "' is not finite at point " +
                         std::to_string(i / 3));
    }
  }
  data = data_;
  double b[6];
  data->GetBounds(b);
  bounds_.lo = flow::Vec3(b[0], b[2], b[4]);
  bounds_.hi = flow::Vec3(b[1], b[3], b[5]);
  const double diagonal = (bounds_.hi - bounds_.lo).norm();
  tolerance2_ = (1e-9 * diagonal) * (1e-9 * diagonal);
  max_cell_size_ = std::max(8, data->GetMaxCellSize());
  // The first GetCell / FindCell call must be serial for the later calls to be thread-safe
  // (vtkDataSet's documentation); building the locator makes it.
  if (vtkImageData::SafeDownCast(data) == nullptr) {
    auto locator = vtkSmartPointer<vtkStaticCellLocator>::New();
    locator->SetDataSet(data);
    locator->BuildLocator();
    locator_ = locator;
  }
  auto cell = vtkSmartPointer<vtkGenericCell>::New();
  data->GetCell(0, cell);
  instance_ = next_instance++;
}

VtkVectorField::~VtkVectorField() = default;

VtkVectorField::ThreadCache& VtkVectorField::cache() const {
  // One lookup per sample() call (not per point), and a lock only on a thread's first call.
  thread_local const VtkVectorField* owner = nullptr;
  thread_local std::uint64_t owner_instance = 0;
  thread_local ThreadCache* last = nullptr;
  if (owner == this && owner_instance == instance_) return *last;
  std::lock_guard<std::mutex> lock(caches_mutex_);
  auto& slot = caches_[std::this_thread::get_id()];
  if (!slot) {
    slot = std::make_unique<ThreadCache>();
    slot->weights.resize(max_cell_size_);
  }
  owner = this;
  owner_instance = instance_;
  last = slot.get();
  return *last;
}

vtkIdType VtkVectorField::locate(const double x[3], std::int64_t hint, ThreadCache& c) const {
  double pcoords[3], closest[3], dist2;
  int sub_id = 0;
  double* w = c.weights.data();
  if (hint >= 0 && hint < data_->GetNumberOfCells()) {
    data_->GetCell(hint, c.cell);
    if (c.cell->EvaluatePosition(x, closest, sub_id, pcoords, dist2, w) == 1) return hint;
  }
  if (locator_) {
    return locator_->FindCell(const_cast<double*>(x), tolerance2_, c.cell, sub_id, pcoords, w);
  }
  const vtkIdType id =
      data_->FindCell(const_cast<double*>(x), nullptr, c.cell, -1, tolerance2_, sub_id, pcoords, w);
  if (id >= 0) data_->GetCell(id, c.cell);  // vtkImageData::FindCell leaves the cell unset
  return id;
}

vtkIdType VtkVectorField::live_cell(const double x[3], ThreadCache& c) const {
  if (!locator_) return -1;  // an image's cells never overlap
  const double t = std::sqrt(tolerance2_);
  double box[6] = {x[0] - t, x[0] + t, x[1] - t, x[1] + t, x[2] - t, x[2] + t};
  locator_->FindCellsWithinBounds(box, c.candidates);  // thread-safe (vtkAbstractCellLocator)
  double pcoords[3], closest[3], dist2;
  int sub_id = 0;
  for (vtkIdType k = 0; k < c.candidates->GetNumberOfIds(); ++k) {
    const vtkIdType id = c.candidates->GetId(k);
    if (blanked(id)) continue;
    data_->GetCell(id, c.cell);
    if (c.cell->EvaluatePosition(x, closest, sub_id, pcoords, dist2, c.weights.data()) == 1)
      return id;
  }
  return -1;
}

flow::Validity VtkVectorField::classify_miss(const flow::Vec3& p) const {
  for (const auto& o : obstacles_)
    if (o->inside(p)) return flow::Validity::inside_obstacle;
  if (options_.walls) {
    flow::Vec3 v;
    flow::Validity w = flow::Validity::outside_domain;
    options_.walls->sample(&p, 1, &v, &w);
    if (w == flow::Validity::inside_obstacle) return w;
  }
  if (options_.holes_are_walls && bounds_.contains(p)) return flow::Validity::inside_obstacle;
  return flow::Validity::outside_domain;
}

void VtkVectorField::sample(const flow::Vec3* points, std::size_t n, flow::Vec3* velocity,
                            flow::Validity* validity, std::int64_t* hints) const {
  ThreadCache& c = cache();
  for (std::size_t i = 0; i < n; ++i) {
    const double x[3] = {points[i].x(), points[i].y(), points[i].z()};
    vtkIdType id = locate(x, hints ? hints[i] : -1, c);
    if (id < 0) {
      velocity[i].setZero();
      validity[i] = classify_miss(points[i]);
      continue;
    }
    if (blanked(id)) {
      const vtkIdType live = live_cell(x, c);
      if (live < 0) {
        if (hints) hints[i] = id;
        velocity[i].setZero();
        validity[i] = flow::Validity::blanked;
        continue;
      }
      id = live;
    }
    if (hints) hints[i] = id;
    double v[3] = {0, 0, 0};
    const vtkIdType m = c.cell->GetNumberOfPoints();
    for (vtkIdType j = 0; j < m; ++j) {
      const double* vj = &velocity_[3 * c.cell->GetPointId(j)];
      const double wj = c.weights[j];
      v[0] += wj * vj[0];
      v[1] += wj * vj[1];
      v[2] += wj * vj[2];
    }
    velocity[i] = flow::Vec3(v[0], v[1], v[2]);
    validity[i] = flow::Validity::valid;
  }
}

flow::Bounds VtkVectorField::bounds() const {
  return bounds_;
}

std::string VtkVectorField::describe() const {
  std::ostringstream s;
  s << data_->GetClassName() << " (" << data_->GetNumberOfPoints() << " points, "
    << data_->GetNumberOfCells() << " cells), point vectors '" << array_name_ << "'";
  return s.str();
}

void VtkVectorField::interpolate_point_data(vtkPoints* points, vtkPointData* out) const {
  vtkPointData* in = data_->GetPointData();
  const vtkIdType n = points->GetNumberOfPoints();
  out->InterpolateAllocate(in, n, n);
  auto mask = vtkSmartPointer<vtkCharArray>::New();
  mask->SetName("vtkValidPointMask");
  mask->SetNumberOfTuples(n);
  ThreadCache& c = cache();
  std::int64_t hint = -1;
  for (vtkIdType i = 0; i < n; ++i) {
    double x[3];
    points->GetPoint(i, x);
    vtkIdType id = locate(x, hint, c);
    if (id >= 0) hint = id;  // consecutive vertices of one bubble are near each other
    if (id >= 0 && blanked(id)) id = live_cell(x, c);
    if (id < 0) {
      out->NullData(i);
      mask->SetValue(i, 0);
      continue;
    }
    out->InterpolatePoint(in, i, c.cell->PointIds, c.weights.data());
    mask->SetValue(i, 1);
  }
  out->AddArray(mask);
}

}  // namespace bubbles::paraview
