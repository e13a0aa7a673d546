"""
ltlplan C++ core: maps, cell decomposition, DFA product search, sampling planners
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Cell', 'CellEdge', 'DEFAULT_MAX_CELLS', 'DeadlineExceeded', 'Decomposition', 'Dfa', 'GoalSchedule', 'HoaError', 'IoError', 'Map', 'Obstacle', 'ObstacleOutline', 'OneWayZone', 'PlanResult', 'Region', 'Route', 'ScheduledLeg', 'Stage', 'StageResult', 'builtin_planner_names', 'cell_letters', 'decompose', 'default_plan_options_json', 'dfa_from_hoa', 'goal_schedule', 'has_ompl', 'high_level_names', 'plan', 'plan_option_keys', 'planner_names', 'run_config_file', 'search_product', 'segment_rect_distance', 'shortest_path', 'task_optimum', 'timeout_result', 'visit_dfa']
class Region:
    @property
    def aliases(self) -> list[str]:
        ...
    @property
    def description(self) -> str:
        ...
    @property
    def heading_tolerance(self) -> float:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def pieces(self) -> list[tuple[float, float, float, float]]:
        """
        The rectangles (disjoint interiors) whose union is the region.
        """
    @property
    def polygon(self) -> list[tuple[float, float]] | None:
        """
        A polygon region's vertices (counter-clockwise), else None; rect is then its bounding box.
        """
    @property
    def rect(self) -> tuple[float, float, float, float]:
        ...
    @property
    def target(self) -> tuple[float, float] | None:
        """
        The point the robot must reach to visit the region (x, y), else None.
        """
    @property
    def target_heading(self) -> float | None:
        ...
    @property
    def target_tolerance(self) -> float:
        ...
class Obstacle:
    @property
    def name(self) -> str:
        ...
    @property
    def outline(self) -> int:
        """
        For a piece of a polygon obstacle: its index in Map.obstacle_outlines, else -1.
        """
    @property
    def part(self) -> int:
        ...
    @property
    def rect(self) -> tuple[float, float, float, float]:
        ...
class ObstacleOutline:
    @property
    def index(self) -> int:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def vertices(self) -> list[tuple[float, float]]:
        ...
class OneWayZone:
    @property
    def direction(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def rect(self) -> tuple[float, float, float, float]:
        ...
class Map:
    @staticmethod
    def from_dict(data: dict[str, typing.Any], base_dir: str = '') -> Map:
        """
        Parse and validate a map from a dict with the JSON format's keys (raises ValueError naming the field). base_dir: where a relative "grid" path is read from.
        """
    @staticmethod
    def from_grid(values: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], resolution: typing.SupportsFloat | typing.SupportsIndex, origin: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], data: dict, occupied_thresh: typing.SupportsFloat | typing.SupportsIndex = 0.65, free_thresh: typing.SupportsFloat | typing.SupportsIndex = 0.196) -> Map:
        """
        A grid map from nav_msgs/OccupancyGrid values (integers, rows from the bottom; -1 unknown, 0..100) and a dict of the other map keys (raises ValueError).
        """
    @staticmethod
    def from_json_text(text: str) -> Map:
        """
        Parse and validate a map from JSON text (raises ValueError).
        """
    def region_names(self) -> list[str]:
        ...
    def to_json_text(self) -> str:
        ...
    @property
    def frame_id(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def obstacle_outlines(self) -> list[ObstacleOutline]:
        ...
    @property
    def obstacles(self) -> list[Obstacle]:
        ...
    @property
    def one_way(self) -> list[OneWayZone]:
        ...
    @property
    def regions(self) -> list[Region]:
        ...
    @property
    def robot_radius(self) -> float:
        ...
    @property
    def start(self) -> tuple[float, float]:
        ...
    @property
    def tasks_json(self) -> str:
        ...
    @property
    def warnings(self) -> list[str]:
        ...
    @property
    def workspace(self) -> tuple[float, float, float, float]:
        ...
class Cell:
    def __repr__(self) -> str:
        ...
    @property
    def area(self) -> float:
        ...
    @property
    def center(self) -> tuple[float, float]:
        ...
    @property
    def id(self) -> int:
        ...
    @property
    def label_indices(self) -> list[int]:
        ...
    @property
    def rect(self) -> tuple[float, float, float, float]:
        ...
    @property
    def visit_indices(self) -> list[int]:
        ...
class CellEdge:
    @property
    def midpoint(self) -> tuple[float, float]:
        ...
    @property
    def portal(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def side(self) -> str:
        ...
    @property
    def source(self) -> int:
        ...
    @property
    def target(self) -> int:
        ...
    @property
    def width(self) -> float:
        ...
class Decomposition:
    def __len__(self) -> int:
        ...
    def cell(self, id: typing.SupportsInt | typing.SupportsIndex) -> Cell:
        ...
    def cells_intersecting(self, rect: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]) -> list[int]:
        ...
    def first_collision(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], margin: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[int, int] | None:
        """
        First segment i (points[i] -> points[i+1]) where the robot touches an obstacle or leaves the workspace, as (i, obstacle index or -1 for the boundary); None when the polyline is free.
        """
    def has_edge(self, arg0: typing.SupportsInt | typing.SupportsIndex, arg1: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def label_names(self, cell: typing.SupportsInt | typing.SupportsIndex) -> list[str]:
        ...
    def letters(self) -> list[list[str]]:
        """
        Distinct cell labels (lists of region names) plus the empty letter.
        """
    def locate(self, point: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]) -> int:
        """
        Cell containing the point, or -1.
        """
    def locate_many(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.int32]:
        ...
    def neighbors(self, cell: typing.SupportsInt | typing.SupportsIndex) -> list[int]:
        ...
    def out_edges(self, cell: typing.SupportsInt | typing.SupportsIndex) -> list[CellEdge]:
        ...
    def regions_without_cells(self) -> list[str]:
        ...
    def segment_obstacle_distance(self, a: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], b: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]) -> float:
        ...
    def segment_valid(self, a: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], b: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], margin: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> bool:
        ...
    def trace_polyline(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list[int]:
        """
        Cells a polyline passes through, in order (-1: outside free cells).
        """
    def visit_label_names(self, cell: typing.SupportsInt | typing.SupportsIndex) -> list[str]:
        """
        Regions visited in the cell, then those it is in without visiting them, each with a trailing '?'.
        """
    @property
    def alphabet_key(self) -> str:
        """
        One string naming the map's regions and cell letters: what a task's DFA depends on.
        """
    @property
    def cells(self) -> list[Cell]:
        ...
    @property
    def edges(self) -> list[CellEdge]:
        ...
    @property
    def free_area(self) -> float:
        ...
    @property
    def has_visit_bands(self) -> bool:
        ...
    @property
    def map(self) -> Map:
        ...
    @property
    def merged(self) -> bool:
        ...
    @property
    def num_cells(self) -> int:
        ...
    @property
    def rects(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 4) array of the cells' [xmin, ymin, xmax, ymax].
        """
    @property
    def start_cell(self) -> int:
        ...
    @property
    def visit_depth(self) -> float:
        """
        The visit_depth the cells were built for (m; the robot's radius unless given).
        """
    @property
    def visit_depths(self) -> list[float]:
        """
        Per region: the depth its visit reaches (visit_depth, 0 after the small-region fallback, -1 with a target).
        """
    @property
    def visit_notes(self) -> list[str]:
        ...
    @property
    def visit_pieces(self) -> list[list[tuple[float, float, float, float]]]:
        """
        Per region (map order): its visit area as rectangles with disjoint interiors.
        """
    @property
    def visit_rects(self) -> list[tuple[float, float, float, float]]:
        """
        Per region (map order): its visit area [xmin, ymin, xmax, ymax] (a polygon region's: the bounding box).
        """
class DeadlineExceeded(TimeoutError):
    pass
class IoError(OSError):
    pass
class HoaError(ValueError):
    pass
class Dfa:
    @staticmethod
    def from_dict(data: dict[str, typing.Any]) -> Dfa:
        """
        Read an "ltlplan.dfa" document given as a dict: converted once into a JSON document and read by the same reader as from_json_text (raises ValueError naming the field).
        """
    @staticmethod
    def from_json_text(text: str) -> Dfa:
        """
        Read the "ltlplan.dfa" JSON format (raises ValueError naming the field).
        """
    def __init__(self, propositions: collections.abc.Sequence[str], letters: collections.abc.Sequence[collections.abc.Sequence[str]], num_states: typing.SupportsInt | typing.SupportsIndex, initial: typing.SupportsInt | typing.SupportsIndex, accepting: typing.Annotated[numpy.typing.ArrayLike, numpy.int64] | collections.abc.Iterable[typing.SupportsInt | typing.SupportsIndex], transitions: typing.Annotated[numpy.typing.ArrayLike, numpy.int64] | collections.abc.Iterable[collections.abc.Iterable[typing.SupportsInt | typing.SupportsIndex]], trap: typing.SupportsInt | typing.SupportsIndex | None = None, state_formulas: collections.abc.Sequence[str] = []) -> None:
        """
        A DFA table, built directly (no JSON): transitions[state][letter] as a (num_states, num_letters) integer array or rows of ints; accepting as integers; letters are lists of proposition names; trap: the non-accepting sink or None (none); state_formulas: one text per state or none. Raises ValueError naming the field.
        """
    def accepts(self, trace: collections.abc.Sequence[collections.abc.Sequence[str]]) -> bool:
        ...
    def is_empty(self) -> bool:
        ...
    def letter_index(self, letter: collections.abc.Sequence[str]) -> int:
        ...
    def step(self, state: typing.SupportsInt | typing.SupportsIndex, letter: collections.abc.Sequence[str]) -> int:
        ...
    def to_json_text(self) -> str:
        ...
    @property
    def accepting(self) -> set[int]:
        ...
    @property
    def initial(self) -> int:
        ...
    @property
    def letters(self) -> list[list[str]]:
        ...
    @property
    def num_letters(self) -> int:
        ...
    @property
    def num_states(self) -> int:
        ...
    @property
    def propositions(self) -> list[str]:
        ...
    @property
    def state_formulas(self) -> list[str]:
        ...
    @property
    def transitions(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        transitions[state][letter]: a (num_states, num_letters) int32 array (a copy).
        """
    @property
    def trap(self) -> int | None:
        """
        The non-accepting sink, or None.
        """
class Stage:
    def __repr__(self) -> str:
        ...
    @property
    def cells(self) -> list[int]:
        ...
    @property
    def dfa_state(self) -> int:
        ...
    @property
    def target_cell(self) -> int:
        ...
class Route:
    @property
    def cells(self) -> list[int]:
        ...
    @property
    def cost(self) -> float:
        ...
    @property
    def expanded(self) -> int:
        ...
    @property
    def generated(self) -> int:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def stages(self) -> list[Stage]:
        ...
    @property
    def status(self) -> str:
        ...
    @property
    def steps(self) -> list[tuple[int, int]]:
        ...
    @property
    def time_s(self) -> float:
        ...
class ScheduledLeg:
    @property
    def dfa_state(self) -> int:
        ...
    @property
    def excluded(self) -> list[str]:
        ...
    @property
    def goal(self) -> str:
        ...
    @property
    def next_state(self) -> int:
        ...
class GoalSchedule:
    @property
    def legs(self) -> list[ScheduledLeg]:
        ...
    @property
    def reason(self) -> str:
        ...
    @property
    def satisfiable(self) -> bool:
        ...
    @property
    def supported(self) -> bool:
        ...
class StageResult:
    @property
    def cells(self) -> list[int]:
        ...
    @property
    def channel_path(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        the stage's route-channel path (empty with low_level="sampling")
        """
    @property
    def channel_s(self) -> float:
        """
        seconds spent building the route-channel path
        """
    @property
    def clearance_share(self) -> float:
        """
        share of the soft clearance the stage kept (1, 0.25 or 0)
        """
    @property
    def dfa_state(self) -> int:
        ...
    @property
    def excluded_regions(self) -> list[str]:
        ...
    @property
    def first_solution_s(self) -> float:
        """
        seconds from the stage's beginning to its first solution (hierarchical planning: the route-channel path's construction included)
        """
    @property
    def goal_region(self) -> str:
        ...
    @property
    def graph_edge_index(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        Tree/roadmap edges as (M, 2) node indices (with record_graph=True).
        """
    @property
    def graph_edges(self) -> int:
        ...
    @property
    def graph_nodes(self) -> int:
        ...
    @property
    def graph_points(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Tree/roadmap nodes (with record_graph=True).
        """
    @property
    def index(self) -> int:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def motion_checks(self) -> int:
        ...
    @property
    def path(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The stage's part of the final (shortened) path.
        """
    @property
    def radius_only(self) -> bool:
        """
        the stage's motions were checked against the robot radius alone
        """
    @property
    def raw_path(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The stage's path as the planner returned it.
        """
    @property
    def samples(self) -> int:
        ...
    @property
    def source(self) -> str:
        """
        "sampling" (the planner's path) or "channel" (the route-channel path)
        """
    @property
    def status(self) -> str:
        ...
    @property
    def target_cell(self) -> int:
        ...
    @property
    def time_s(self) -> float:
        ...
class PlanResult:
    def to_json_text(self) -> str:
        ...
    @property
    def counts(self) -> dict:
        ...
    @property
    def message(self) -> str:
        ...
    @property
    def options_json(self) -> str:
        ...
    @property
    def path(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def path_length(self) -> float:
        ...
    @property
    def raw_path(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def replans(self) -> int:
        ...
    @property
    def route(self) -> Route:
        ...
    @property
    def stages(self) -> list[StageResult]:
        ...
    @property
    def status(self) -> str:
        ...
    @property
    def timings(self) -> dict:
        ...
def builtin_planner_names() -> list[str]:
    """
    The built-in low-level planners (the one list of their names).
    """
def cell_letters(decomposition: Decomposition, dfa: Dfa) -> list[int]:
    """
    Index of each cell's letter in the DFA's alphabet.
    """
def decompose(map: Map, merge: bool = True, timeout_s: typing.SupportsFloat | typing.SupportsIndex = 0.0, max_cells: typing.SupportsInt | typing.SupportsIndex = 4000000, progress: collections.abc.Callable[[float], typing.Any] | None = None, visit_depth: typing.SupportsFloat | typing.SupportsIndex | None = None) -> Decomposition:
    """
    Rectangular cell decomposition of the map's free space. timeout_s > 0: raise DeadlineExceeded (a TimeoutError) when it takes longer; more than max_cells cells (0 = no limit): ValueError with the numbers. progress: called with the share done (0 to 1) now and then. visit_depth: how far (m) inside a region the robot's centre must get to visit it (None: the robot's radius); cells are split at the visit areas.
    """
def default_plan_options_json() -> str:
    ...
def dfa_from_hoa(text: str, letters: collections.abc.Sequence[collections.abc.Sequence[str]] | None = None, alive: str | None = 'auto', minimize: bool = True) -> Dfa:
    """
    Read one deterministic HOA v1 automaton as a DFA over finite traces (the C++ reader dfaFromHoa). letters: the letters that can occur (each projected onto the automaton's propositions, the empty letter added); None: an ltlplan-letters header's, else every subset. alive: the proposition of Spot's LTLf encoding, "auto" ("alive" when there is one) or None (read the automaton as it is). Raises HoaError (a ValueError) for malformed or unsupported input.
    """
def goal_schedule(decomposition: Decomposition, dfa: Dfa) -> GoalSchedule:
    """
    The goal-scheduling baseline's legs, read off the DFA.
    """
def has_ompl() -> bool:
    """
    Whether the OMPL backend (planner="ompl:<Name>") was built in.
    """
def high_level_names() -> list[str]:
    """
    The values of the high_level option (the one list; the default first).
    """
def plan(decomposition: Decomposition, dfa: Dfa, options: dict[str, typing.Any] = {}, handle_sigint: bool = False, elapsed_s: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> PlanResult:
    """
    Plan with options given as a dict (keys: plan_option_keys(), as in the JSON config). With handle_sigint (main thread only), Ctrl-C stops planning and the result has status "cancelled". elapsed_s: time the caller already spent (decomposition, DFA); timeout_s counts it.
    """
def plan_option_keys() -> list[str]:
    """
    The plan options' keys (the one list: JSON config, Python keywords, command line), in reading order.
    """
def planner_names() -> list[str]:
    """
    Low-level planners this build offers (built-in, then ompl:NAME).
    """
def run_config_file(path: str) -> str:
    """
    What ltlplan-run does: load a JSON config, plan, return the result JSON text.
    """
def search_product(decomposition: Decomposition, dfa: Dfa, algorithm: str = 'dijkstra', max_expansions: typing.SupportsInt | typing.SupportsIndex = 0, timeout_s: typing.SupportsFloat | typing.SupportsIndex = 0.0, blocked_cells: collections.abc.Sequence[bool] = [], cell_penalty: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] = []) -> Route:
    """
    Search the transition system x DFA product for an accepting route (BFS: fewest cells; Dijkstra: shortest).
    """
def segment_rect_distance(a: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], b: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], rect: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]) -> float:
    ...
def shortest_path(obstacles: collections.abc.Sequence[tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]], bounds: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], start: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], goal: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]) -> tuple[float, numpy.typing.NDArray[numpy.float64]] | None:
    """
    Exact shortest path for a point from start into the goal rectangle among rectangles (visibility graph): (length, path) or None.
    """
def task_optimum(map: Map, dfa: Dfa, spacing: typing.SupportsFloat | typing.SupportsIndex = 0.0, corner_steps: typing.SupportsInt | typing.SupportsIndex = 8, timeout_s: typing.SupportsFloat | typing.SupportsIndex = 120.0) -> dict:
    """
    The whole task's optimum on a rectangle map as a certified interval (visibility graph x DFA): a dict with found, lower, upper (lower <= optimum <= upper), path (of length upper), spacing, events, vertices, expanded, time_s, timed_out, lower_certified, message.
    """
def timeout_result(options: dict[str, typing.Any], message: str, decomposition_s: typing.SupportsFloat | typing.SupportsIndex = 0.0, total_s: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> PlanResult:
    """
    A result with status "timeout", no route and no path (options given as a dict, as for plan, validated).
    """
def visit_dfa(decomposition: Decomposition, dfa: Dfa) -> Dfa:
    """
    The automaton planning runs on this decomposition: the task's DFA read over three-valued letters where the decomposition has visit bands, else the task's DFA.
    """
DEFAULT_MAX_CELLS: int = 4000000
