# Type stubs of the extension module bubbles._core (python/src/*.cpp), for editors and type
# checkers. Cells are (8, 3) float64 arrays in VTK corner order; points (n, 3) float64;
# triangles (m, 3) integer arrays (returned as int32). Docstrings are on the runtime objects.
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union, overload
import enum
import os

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]
I32 = npt.NDArray[np.int32]
Observer = Callable[[int, int, F64], None]

class Error(RuntimeError): ...
class InvalidInput(Error, ValueError): ...
class InvalidCell(InvalidInput): ...
class IoError(Error, OSError): ...

HEX_EDGES: List[List[int]]
HEX_FACES: List[List[int]]
CELL_KINDS: Tuple[str, ...]
PRESETS: Tuple[str, ...]
MAX_DEPTH: int
VALIDITY: Tuple[str, str, str, str]

# ---- cells -------------------------------------------------------------------------------------
class CellDefect(enum.IntEnum):
    none = 0
    degenerate = 1
    inverted = 2
    twisted = 3

class CellCheck:
    defect: CellDefect
    volume: float
    message: str
    ok: bool
    def __bool__(self) -> bool: ...

def unit_cube() -> F64: ...
def random_cell(kind: str, seed: int) -> F64: ...
def preset_cell(name: str, seed: int = 1) -> F64: ...
def parse_cell(text: str, source: str = "<text>") -> F64: ...
def check_cell(cell: ArrayLike, degenerate_tolerance: float = 1e-9) -> CellCheck: ...
def require_valid_cell(cell: ArrayLike, degenerate_tolerance: float = 1e-9) -> None: ...
def trilinear(cell: ArrayLike, u: float, v: float, w: float) -> F64: ...
def control_mesh_self_intersects(cell: ArrayLike) -> bool: ...

# ---- topology and surfaces ---------------------------------------------------------------------
class VertexClass(enum.IntEnum):
    corner = 0
    edge = 1
    face_centre = 2
    face = 3

class TopologyLevel:
    n_vertices: int
    triangles: I32
    edges: I32
    tex_coords: F64
    control_triangle: I32
    ring_offsets: I32
    ring: I32
    face_offsets: I32
    vertex_faces: I32

class Topology:
    depth: int
    levels: List[TopologyLevel]
    n_vertices: int
    triangles: I32
    tex_coords: F64
    vertex_class: npt.NDArray[np.uint8]
    vertex_parents: I32
    vertex_birth_level: npt.NDArray[np.int8]

def topology(depth: int) -> Topology: ...
def vertex_count(depth: int) -> int: ...
def triangle_count(depth: int) -> int: ...

class Surface:
    depth: int
    vertices: F64            # (n, 3); n > uniform_vertex_count when adaptive
    triangles: I32           # (m, 3): the topology's, or the adaptive surface's own
    vertex_class: npt.NDArray[np.uint8]  # 255 for vertices adaptive subdivision added
    tex_coords: F64          # (m, 3, 2)
    adaptive: bool           # refined by adaptive subdivision (has its own triangles)
    uniform_vertex_count: int
    cell: F64
    kernel_point: F64
    status: str
    ok: bool
    stats: Dict[str, int]

def surface(cell: ArrayLike, depth: int = 2, fairing: str = "curvature-weighted",
            iterations_per_level: int = 2, final_iterations: int = 0, finishing_pairs: int = 2,
            finishing_lambda: float = 0.5, finishing_mu: float = -0.53, normalised_frame: bool = True,
            radial_iterations: int = 100, radial_threshold_deg: float = 10.0,
            radial_volume_weight: float = 0.02, radial_volume_weight_hard: float = 0.04,
            radial_volume_floor: float = 0.8, radial_volume_weight_floor: float = 0.025,
            refinish_rounds: int = 1, refinish_threshold_deg: float = 20.0,
            sliver_edge_ratio: float = 0.05,
            lambda_: float = 0.5,
            hibernate_face_centres: bool = True, hard_rule: str = "reflex-hex-edges",
            containment_margin: float = 1e-6, adaptive: bool = True, max_triangles: int = 0,
            adaptive_threshold_deg: float = 20.0, adaptive_rounds: int = 3,
            adaptive_radial_iterations: int = 400,
            observer: Optional[Observer] = None) -> Surface: ...
def vertex_roles(cell: ArrayLike, depth: int = 2, fairing: str = "curvature-weighted",
                 iterations_per_level: int = 2, final_iterations: int = 0,
                 finishing_pairs: int = 2, finishing_lambda: float = 0.5,
                 finishing_mu: float = -0.53, normalised_frame: bool = True,
            radial_iterations: int = 100, radial_threshold_deg: float = 10.0,
            radial_volume_weight: float = 0.02, radial_volume_weight_hard: float = 0.04,
            radial_volume_floor: float = 0.8, radial_volume_weight_floor: float = 0.025,
            refinish_rounds: int = 1, refinish_threshold_deg: float = 20.0,
            sliver_edge_ratio: float = 0.05,
            lambda_: float = 0.5,
                 hibernate_face_centres: bool = True, hard_rule: str = "reflex-hex-edges",
                 containment_margin: float = 1e-6, adaptive: bool = True,
                 max_triangles: int = 0, adaptive_threshold_deg: float = 20.0,
                 adaptive_rounds: int = 3, adaptive_radial_iterations: int = 400,
                 observer: Optional[Observer] = None) -> npt.NDArray[np.uint8]: ...
def refined_control_positions(cell: ArrayLike, depth: int = 2) -> F64: ...
def kernel_point(cell: ArrayLike) -> Optional[F64]: ...

# ---- verification and metrics ------------------------------------------------------------------
class VerifyReport:
    vertices: int
    triangles: int
    vertices_outside: int
    vertices_on_boundary: int
    triangles_crossing: int
    self_intersecting_pairs: int
    outside_vertices: I32
    intersecting_pairs: I32
    contained: bool
    valid: bool
    verdict: str
    def __bool__(self) -> bool: ...

def verify(vertices: ArrayLike, triangles: ArrayLike, cell: ArrayLike, max_listed: int = 20,
           check_self_intersection: bool = True) -> VerifyReport: ...

class ShapeAxes:
    centroid: F64
    axes: F64
    extents: List[float]
    aspect_ratio: float

class Smoothness:
    mean_dihedral_deg: float
    max_dihedral_deg: float
    p95_dihedral_deg: float
    willmore: float

class SurfaceMetrics:
    volume: float
    bounding_volume: float
    volume_ratio: float
    axes: ShapeAxes
    smooth: Smoothness

def enclosed_volume(vertices: ArrayLike, triangles: ArrayLike) -> float: ...
def bounding_volume(cell: ArrayLike) -> float: ...
def principal_axes(vertices: ArrayLike, triangles: ArrayLike) -> ShapeAxes: ...
def smoothness(vertices: ArrayLike, triangles: ArrayLike) -> Smoothness: ...
def surface_metrics(vertices: ArrayLike, triangles: ArrayLike, cell: ArrayLike) -> SurfaceMetrics: ...
def hausdorff_distance(vertices_a: ArrayLike, triangles_a: ArrayLike, vertices_b: ArrayLike,
                       triangles_b: ArrayLike) -> float: ...
def opensubdiv_loop_topology(depth: int) -> List[Dict[str, Any]]: ...
def opensubdiv_loop_positions(cell: ArrayLike, depth: int) -> F64: ...
def opensubdiv_loop_limit(cell: ArrayLike, depth: int) -> F64: ...
def loop_positions(cell: ArrayLike, depth: int) -> F64: ...
def loop_limit_positions(cell: ArrayLike, depth: int) -> F64: ...
def spline_bubble(cell: ArrayLike, depth: int) -> Tuple[F64, I32]: ...

# ---- obstacles ---------------------------------------------------------------------------------
class Obstacle:
    name: str
    vertices: F64
    triangles: I32
    volume: float
    reoriented: bool
    is_wall: bool
    bounds: Tuple[F64, F64]
    def __init__(self, name: str, vertices: ArrayLike, triangles: ArrayLike,
                 reorient: bool = False, check_self_intersection: bool = True) -> None: ...
    def inside(self, points: ArrayLike) -> npt.NDArray[np.bool_]: ...
    def distance(self, points: ArrayLike) -> F64: ...
    def signed_distance(self, points: ArrayLike) -> F64: ...
    def closest(self, points: ArrayLike) -> Dict[str, np.ndarray]: ...
    def segment_hits(self, a: ArrayLike, b: ArrayLike) -> bool: ...
    def intersects_cell(self, cell: ArrayLike) -> bool: ...

def icosphere(centre: ArrayLike, radius: float, subdivisions: int = 3) -> Tuple[F64, I32]: ...
def box_mesh(lo: ArrayLike, hi: ArrayLike) -> Tuple[F64, I32]: ...
def cylinder_mesh(base: ArrayLike, top: ArrayLike, radius: float,
                  segments: int = 32) -> Tuple[F64, I32]: ...

# ---- fields and seeds --------------------------------------------------------------------------
class Field:
    bounds: Tuple[F64, F64]
    def sample(self, points: ArrayLike) -> Tuple[F64, npt.NDArray[np.uint8]]: ...
    def describe(self) -> str: ...

class AnalyticField(Field):
    name: str
    divergence_free: bool
    parameters: Dict[str, float]
    def divergence(self, points: ArrayLike) -> F64: ...

class GridField(Field):
    dims: List[int]
    vectors: F64
    max_speed: float
    has_walls: bool
    hole_face_count: int
    cell_count: int

def analytic_field_names() -> List[str]: ...
def analytic_field_defaults(name: str) -> Dict[str, float]: ...
def analytic_field(name: str, **parameters: float) -> Field: ...
def uniform_grid_field(vectors: ArrayLike, origin: ArrayLike, spacing: ArrayLike,
                       dims: Optional[Sequence[int]] = None, iblank: Optional[ArrayLike] = None,
                       wall_speed_fraction: float = 1e-3,
                       wall_sides: Sequence[str] = (),
                       blanked_walls: bool = True) -> GridField: ...
def rectilinear_grid_field(x: Sequence[float], y: Sequence[float], z: Sequence[float],
                           vectors: ArrayLike, iblank: Optional[ArrayLike] = None,
                           wall_speed_fraction: float = 1e-3,
                           wall_sides: Sequence[str] = (),
                       blanked_walls: bool = True) -> GridField: ...
def curvilinear_grid_field(points: ArrayLike, vectors: ArrayLike,
                           dims: Optional[Sequence[int]] = None, iblank: Optional[ArrayLike] = None,
                           wall_speed_fraction: float = 1e-3,
                           wall_sides: Sequence[str] = (),
                       blanked_walls: bool = True) -> GridField: ...
def seed_box(centre: ArrayLike, size: ArrayLike, orientation: Optional[ArrayLike] = None) -> F64: ...
def seed_rake(start: ArrayLike, end: ArrayLike, sizes: Sequence[float]) -> F64: ...
def seed_grid_cell(grid: GridField, i: int, j: int, k: int) -> F64: ...
def check_seed(cell: ArrayLike, field: Field, obstacle: Optional[Obstacle] = None,
               name: str = "seed") -> None: ...

# ---- simulation --------------------------------------------------------------------------------
class SurfaceBatch:
    # Uniform (adaptive=False): vertices (k, n, 3), triangles / tex_coords shared by every
    # surface, offsets None. Adaptive: every bubble's own mesh concatenated: vertices (V, 3),
    # triangles (T, 3) with indices local to their bubble, tex_coords (T, 3, 2); bubble i owns
    # rows vertex_offsets[i]:vertex_offsets[i + 1] and triangle_offsets[i]:triangle_offsets[i + 1].
    depth: int
    adaptive: bool
    ids: npt.NDArray[np.int64]
    vertices: F64
    status: npt.NDArray[np.uint8]
    kernel_points: F64
    triangles: I32
    tex_coords: F64
    vertex_offsets: Optional[npt.NDArray[np.int64]]
    triangle_offsets: Optional[npt.NDArray[np.int64]]
    def bubble(self, i: int) -> Tuple[F64, I32]: ...
    def __len__(self) -> int: ...

class Simulation:
    def __init__(self, field: Field, method: str = "rk4", dt: float = 0.01, erode: bool = True,
                 erode_clearance: float = 1e-3, erode_max_iterations: int = 8, split: bool = True,
                 split_clearance: float = 1e-2, split_min_child_fraction: float = 0.1,
                 wall_obstacles: bool = True,
                 break_enabled: bool = False, break_min_size: float = 0.0,
                 break_max_aspect_ratio: float = 4.0, max_bubbles: int = 100000,
                 threads: int = 0) -> None: ...
    field: Field
    obstacles: List[Obstacle]
    step_index: int
    time: float
    total_volume: float
    alive: npt.NDArray[np.int64]
    ids: npt.NDArray[np.int64]
    parents: npt.NDArray[np.int64]
    birth_steps: npt.NDArray[np.int32]
    end_steps: npt.NDArray[np.int32]
    alive_mask: npt.NDArray[np.bool_]
    volumes: F64
    initial_volumes: F64
    relative_volumes: F64
    speeds: F64
    corners: F64
    names: List[str]
    end_reasons: List[str]
    events: List[Dict[str, Any]]
    def add_obstacle(self, obstacle: Obstacle) -> None: ...
    def add_seed(self, cell: ArrayLike, name: str = "seed") -> int: ...
    def step(self) -> None: ...
    def run(self, n: int) -> None: ...
    def surfaces(self, depth: int = 2, fairing: str = "curvature-weighted",
                 iterations_per_level: int = 2, final_iterations: int = 0,
                 finishing_pairs: int = 2, finishing_lambda: float = 0.5,
                 finishing_mu: float = -0.53, normalised_frame: bool = True,
            radial_iterations: int = 100, radial_threshold_deg: float = 10.0,
            radial_volume_weight: float = 0.02, radial_volume_weight_hard: float = 0.04,
            radial_volume_floor: float = 0.8, radial_volume_weight_floor: float = 0.025,
            refinish_rounds: int = 1, refinish_threshold_deg: float = 20.0,
            sliver_edge_ratio: float = 0.05,
            lambda_: float = 0.5,
                 hibernate_face_centres: bool = True, hard_rule: str = "reflex-hex-edges",
                 containment_margin: float = 1e-6, adaptive: bool = True,
                 max_triangles: int = 0, adaptive_threshold_deg: float = 20.0,
                 adaptive_rounds: int = 3, adaptive_radial_iterations: int = 400,
                 observer: None = None) -> SurfaceBatch: ...
    def __len__(self) -> int: ...

class Recording:
    def __init__(self) -> None: ...
    bubble_count: int
    def record(self, simulation: Simulation) -> None: ...
    def __len__(self) -> int: ...
    def step(self, k: int) -> Dict[str, Any]: ...
    def history(self, id: int, last: int = -1) -> Dict[str, np.ndarray]: ...
    def streamlines(self, id: int, last: int = -1) -> List[Dict[str, Any]]: ...
    def stream_ribbon(self, id: int, a: int, b: int, last: int = -1) -> Dict[str, np.ndarray]: ...
    def stream_tube(self, id: int, face: int, last: int = -1) -> Dict[str, np.ndarray]: ...

# ---- files and scenes --------------------------------------------------------------------------
def read_mesh(path: str) -> Dict[str, np.ndarray]: ...
@overload
def write_surface(path: str, vertices: ArrayLike, binary: bool = True, normals: bool = True,
                  tex_coords: bool = True, precision: str = "float64",
                  scalar: Optional[ArrayLike] = None,
                  scalar_min: float = 0.0, scalar_max: float = 1.0,
                  colour_map: str = "viridis") -> None: ...
@overload
def write_surface(path: str, surface: Surface, binary: bool = True, normals: bool = True,
                  tex_coords: bool = True, precision: str = "float64",
                  scalar: Optional[ArrayLike] = None,
                  scalar_min: float = 0.0, scalar_max: float = 1.0,
                  colour_map: str = "viridis") -> None: ...
def write_mesh(path: str, vertices: ArrayLike, triangles: ArrayLike, binary: bool = True,
               normals: bool = True, precision: str = "float64",
               scalar: Optional[ArrayLike] = None, scalar_min: float = 0.0,
               scalar_max: float = 1.0, colour_map: str = "viridis") -> None: ...
def read_vtk_field(path: str, vectors: str = "", wall_speed_fraction: float = 1e-3,
                   wall_sides: Sequence[str] = (),
                   blanked_walls: bool = True) -> GridField: ...
def read_plot3d_field(grid: str, solution: str, wall_speed_fraction: float = 1e-3,
                      wall_sides: Sequence[str] = (),
                      blanked_walls: bool = True) -> Field: ...

class Scene:
    source: str
    directory: str
    description: str
    steps: int
    surface_options: Dict[str, Any]
    point_arrays: List[str]
    def sample_point_array(self, name: str, points: ArrayLike) -> F64: ...

class SceneObjects:
    field: Field
    obstacles: List[Obstacle]
    seeds: List[Tuple[str, F64]]
    steps: int
    surface_options: Dict[str, Any]

def load_scene(path: str) -> Scene: ...
def build_scene(scene: Scene) -> SceneObjects: ...
def make_simulation(objects: SceneObjects) -> Simulation: ...
def run_scene(path: str, steps: Optional[int] = None,
              output: Optional[Union[str, "os.PathLike[str]"]] = None) -> Simulation: ...
