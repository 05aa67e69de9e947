# Type stubs of the semex module (the compiled semex._semex re-exported by semex).
from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathArg = Union[str, "PathLike[str]"]
ConfigArg = Union[None, str, "PathLike[str]", Dict[str, Any]]
PoseArg = Union[Sequence[float], npt.NDArray[np.float64]]
FloatArray = npt.NDArray[np.float64]
ImageArray = npt.NDArray[np.uint8]

class Error(ValueError):
    """A bad file, setting or input; the message is the one `semex` prints after 'semex: error: '."""

def config_yaml() -> str:
    """Every setting with its default, unit and range, as YAML."""

# Worlds
class World:
    """A building: occupancy grid, regions, doors, furniture (ground truth)."""
    name: str
    source: str
    resolution: float
    origin: FloatArray
    shape: Tuple[int, int]
    size_m: FloatArray
    occupancy: ImageArray
    region_ids: npt.NDArray[np.uint16]
    furniture_ids: npt.NDArray[np.uint16]
    regions: List[Dict[str, Any]]
    doors: List[Dict[str, Any]]
    furniture: List[Dict[str, Any]]
    notes: List[str]
    def region_at(self, x: float, y: float) -> int: ...
    def is_blocked(self, x: float, y: float) -> bool: ...
    def start_pose(self) -> FloatArray: ...
    def render(self, pose: PoseArg, seed: int = 1, config: ConfigArg = None,
               depth: bool = False) -> Union[ImageArray, Tuple[ImageArray, npt.NDArray[np.float32]]]:
        """The camera view from pose (x, y, yaw) as an HxWx3 uint8 array (and the depth with depth=True)."""

def load_world(name_or_path: PathArg, resolution: Optional[float] = None, convention: Optional[str] = None,
               config: ConfigArg = None) -> World:
    """A built-in world or a world file (semex YAML, ROS map YAML, PNG/PGM, HouseExpo JSON)."""
def builtin_worlds() -> List[str]: ...
def generate_world(seed: int = 1, rooms: int = 8, style: str = "office", loop_probability: float = 0.35,
                   furniture_density: float = 1.0, allow_l_shape: bool = True) -> World: ...
def generate_world_yaml(seed: int = 1, rooms: int = 8, style: str = "office", loop_probability: float = 0.35,
                        furniture_density: float = 1.0, allow_l_shape: bool = True) -> str: ...

# The hybrid map
class NodeView:
    image: str
    yaw_in_robot: float
    keypoints: int
    probabilities: List[float]
    label: str
    localization_only: bool

class Node:
    id: int
    construct: int
    pose: FloatArray
    odometry_pose: FloatArray
    covariance: FloatArray
    stamp_s: float
    views: List[NodeView]
    probabilities: List[float]

class Construct:
    id: int
    label: str
    name: str
    probabilities: List[float]
    nodes: List[int]

class Edge:
    from_node: int
    to_node: int
    transform: FloatArray
    information: FloatArray
    kind: str

class TransitionRegion:
    id: int
    midpoint: FloatArray
    covariance: FloatArray
    endpoints: Tuple[FloatArray, FloatArray]
    width_m: float
    normal: FloatArray
    construct_a: int
    construct_b: int
    seen_from: List[int]
    status: str
    visited: bool
    loop_closed: bool
    far_side_image: str
    verification_image: str

class HybridMap:
    """Constructs joined by TRs, image nodes, poses with covariance and relative transforms."""
    classes: List[str]
    camera: Dict[str, float]
    nodes: List[Node]
    constructs: List[Construct]
    edges: List[Edge]
    trs: List[TransitionRegion]
    grid: Optional[Dict[str, Any]]
    folder: str
    node_ids: npt.NDArray[np.int32]
    poses: FloatArray
    odometry_poses: FloatArray
    covariances: FloatArray
    edge_array: npt.NDArray[np.int32]
    edge_kinds: List[str]
    tr_midpoints: FloatArray
    def validate(self) -> List[str]: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(text: str, source: str = "map.json") -> HybridMap: ...
    def save(self, folder: PathArg) -> None: ...
    def image(self, path: str) -> ImageArray: ...
    def node_image(self, node: int, view: int = 0) -> ImageArray: ...
    def draw(self, max_side_px: int = 1400) -> ImageArray: ...
    def to_g2o(self) -> str: ...
    def pose_graph(self) -> PoseGraph: ...
    def apply_pose_graph(self, graph: PoseGraph) -> None: ...

def load_map(path: PathArg) -> HybridMap:
    """A map folder written by semex explore (or its map.json)."""

# Pose graphs
class PoseGraph:
    ids: npt.NDArray[np.int32]
    poses: FloatArray
    fixed: List[bool]
    edges: npt.NDArray[np.int32]
    measurements: FloatArray
    def __init__(self) -> None: ...
    @staticmethod
    def from_arrays(poses: npt.ArrayLike, edges: npt.ArrayLike, measurements: npt.ArrayLike,
                    information: Optional[npt.ArrayLike] = None, ids: Optional[Sequence[int]] = None,
                    fixed: Optional[Sequence[bool]] = None) -> PoseGraph: ...
    @staticmethod
    def from_g2o(text: str, name: str = "g2o") -> PoseGraph: ...
    def add_vertex(self, id: int, pose: PoseArg, fixed: bool = False) -> int: ...
    def add_edge(self, from_id: int, to_id: int, measurement: PoseArg, information: Optional[npt.ArrayLike] = None) -> None: ...
    def pose(self, id: int) -> FloatArray: ...
    def chi2(self) -> float: ...
    def to_g2o(self) -> str: ...
    def optimize(self, method: str = "gn", max_iterations: Optional[int] = None, max_sweeps: Optional[int] = None,
                 robust_kernel: str = "none", robust_delta: float = 3.0) -> Dict[str, Any]: ...
    def __len__(self) -> int: ...

def read_g2o(path: PathArg) -> PoseGraph: ...
def optimize(graph: Union[PoseGraph, PathArg], method: str = "gn", max_iterations: Optional[int] = None,
             max_sweeps: Optional[int] = None, robust_kernel: str = "none", robust_delta: float = 3.0) -> Dict[str, Any]:
    """Optimises as `semex relax`; the report dict holds the optimised graph under 'graph'."""

# Perception and localization
class Model:
    classes: List[str]
    def classify(self, image: ImageArray) -> Dict[str, Any]: ...
    def save(self, path: PathArg) -> None: ...

def default_model(on_progress: Optional[Callable[[str, int, int], None]] = None) -> Model: ...
def load_model(path: PathArg) -> Model: ...
def train_model(worlds: Sequence[Union[World, PathArg]], views_per_world: int = 200, seed: int = 1,
                words: Optional[int] = None, c_grid: Optional[Sequence[float]] = None,
                gamma_grid: Optional[Sequence[float]] = None,
                on_progress: Optional[Callable[[str, int, int], None]] = None) -> Model: ...
def classify(image: ImageArray, model: Optional[Model] = None) -> Dict[str, Any]: ...
def detect_gaps(ranges: npt.ArrayLike, angle_min: float, angle_increment: float, range_min: float = 0.05,
                range_max: float = 10.0, pose: PoseArg = (0.0, 0.0, 0.0), pose_covariance: Optional[npt.ArrayLike] = None,
                config: ConfigArg = None) -> Dict[str, Any]: ...
def localize(map_folder: PathArg, image: Union[ImageArray, PathArg], config: ConfigArg = None,
             model: Optional[Model] = None) -> Dict[str, Any]: ...

# Exploration
class ExploreResult:
    map: Optional[HybridMap]
    summary: Dict[str, Any]
    log: List[str]
    trajectory: FloatArray
    odometry: FloatArray
    grid: Optional[Dict[str, Any]]

def explore(world: Union[World, PathArg], seed: int = 1, config: ConfigArg = None,
            on_progress: Optional[Callable[[Dict[str, Any]], None]] = None, model: Optional[Model] = None) -> ExploreResult: ...
def frontier(world: Union[World, PathArg], seed: int = 1, config: ConfigArg = None,
             on_progress: Optional[Callable[[Dict[str, Any]], None]] = None) -> ExploreResult: ...
