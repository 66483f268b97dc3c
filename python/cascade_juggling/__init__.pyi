# Type stubs of cascade_juggling. Written by tools/make_stubs.py: do not edit by hand.
from __future__ import annotations

import os
from typing import Any, Dict, List, Literal, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
STANDARD_GRAVITY_M_S2: float
FLIGHT_COLUMNS: Tuple[str, ...]
AIM_COLUMNS: Tuple[str, ...]

_Point = Sequence[float]
_Path = Union[str, os.PathLike[str]]
_Method = Literal["hodograph", "integrator"]
_Ball = Literal["beanbag", "stage"]

class CascadeError(Exception): ...
class ParameterError(CascadeError, ValueError):
    parameter: Optional[str]
    value: Optional[str]
    allowed: Optional[str]
    def __init__(self, message: str, parameter: Optional[str] = ...) -> None: ...
class SiteswapError(CascadeError, ValueError): ...
class UnreachableError(CascadeError): ...
class MergeError(CascadeError, ValueError): ...
class CascadeIOError(CascadeError, OSError): ...
class InternalError(CascadeError): ...

class Positions(NamedTuple):
    t_s: npt.NDArray[np.float64]
    xyz_m: npt.NDArray[np.float64]
    in_flight: npt.NDArray[np.bool_]

class Siteswap:
    def __init__(self, pattern: str) -> None: ...
    @property
    def pattern(self) -> str: ...
    @property
    def valid(self) -> bool: ...
    @property
    def reason(self) -> Optional[str]: ...
    @property
    def balls(self) -> Optional[int]: ...
    @property
    def period(self) -> int: ...
    @property
    def position(self) -> Optional[int]: ...
    @property
    def jugglers(self) -> int: ...
    @property
    def minimal_period(self) -> int: ...
    @property
    def states(self) -> List[str]: ...
    @property
    def orbits(self) -> List[Dict[str, Any]]: ...
    @property
    def ground_state(self) -> bool: ...
    @property
    def prime(self) -> bool: ...
    def check(self) -> Siteswap: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def fly(self, **kwargs: Any) -> Dict[str, Any]: ...

def throw(
    *,
    speed: float,
    angle: float,
    azimuth: float = ...,
    from_: _Point = ...,
    catch_height: float = ...,
    wind: Optional[_Point] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[_Ball] = ...,
    drag_coefficient: Union[float, Literal["morrison"], None] = ...,
    method: _Method = ...,
) -> Dict[str, Any]: ...
def flights(
    speed: npt.ArrayLike,
    angle: npt.ArrayLike,
    *,
    azimuth: npt.ArrayLike = ...,
    catch_height: npt.ArrayLike = ...,
    wind: Optional[_Point] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[_Ball] = ...,
    drag_coefficient: Union[float, Literal["morrison"], None] = ...,
    method: _Method = ...,
    on_error: Literal["raise", "nan"] = ...,
    frame: bool = ...,
) -> Any: ...
def aim(
    to: npt.ArrayLike,
    *,
    from_: npt.ArrayLike = ...,
    flight_time: Optional[npt.ArrayLike] = ...,
    speed: Optional[npt.ArrayLike] = ...,
    arc: Literal["low", "high"] = ...,
    wind: Optional[_Point] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[_Ball] = ...,
    drag_coefficient: Union[float, Literal["morrison"], None] = ...,
    method: _Method = ...,
    on_error: Literal["raise", "nan"] = ...,
    frame: bool = ...,
) -> Any: ...
def merge(shards: Sequence[Union[Dict[str, Any], str, os.PathLike[str]]]) -> Dict[str, Any]: ...
def sweep(function: Any, parameter: str, values: Any, *, client: Any = ..., **kwargs: Any) -> List[Any]: ...
def schedule(
    *,
    balls: int,
    period: Optional[float] = ...,
    beat: Optional[float] = ...,
    dwell: float = ...,
    speed: float,
    angle: float,
    cycles: float = ...,
    step: float = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
) -> Dict[str, Any]: ...
def stability(
    *,
    balls: int,
    period: Optional[float] = ...,
    beat: Optional[float] = ...,
    dwell: float = ...,
    speed: float,
    angle: float,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
) -> Dict[str, Any]: ...
def design(
    *,
    balls: int,
    period: Optional[float] = ...,
    beat: Optional[float] = ...,
    dwell: float = ...,
    angle: Optional[float] = ...,
    catch_distance: Optional[float] = ...,
    flight_time: Optional[float] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
) -> Dict[str, Any]: ...
def lagrange(
    *,
    coords: Optional[str] = ...,
    lagrangian: Optional[str] = ...,
    dissipation: Optional[str] = ...,
    param: Optional[str] = ...,
    initial: Optional[str] = ...,
    until: Optional[str] = ...,
    t_end: float = ...,
    step: float = ...,
    tolerance: float = ...,
    check: bool = ...,
) -> Dict[str, Any]: ...
def pattern(
    pattern: str,
    *,
    beat: float,
    dwell_ratio: Optional[float] = ...,
    dwell: Optional[float] = ...,
    early_ones: bool = ...,
    hand_separation: float = ...,
    catch_offset: float = ...,
    catch_height: float = ...,
    depth_offset: Optional[Sequence[float]] = ...,
    passing_distance: float = ...,
    juggler_at: Optional[Sequence[str]] = ...,
    floor_height: float = ...,
    restitution: float = ...,
    ball_radius: Optional[float] = ...,
    periods: float = ...,
    trajectory: Optional[_Path] = ...,
    sample_step: float = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
) -> Dict[str, Any]: ...
def animate(
    pattern: str,
    *,
    beat: float = ...,
    dwell_ratio: Optional[float] = ...,
    dwell: Optional[float] = ...,
    hand_separation: float = ...,
    catch_offset: float = ...,
    catch_height: float = ...,
    depth_offset: Optional[Sequence[float]] = ...,
    passing_distance: float = ...,
    juggler_at: Optional[Sequence[str]] = ...,
    floor_height: float = ...,
    restitution: float = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
    out: Optional[_Path] = ...,
    interactive: bool = ...,
    gif: Optional[_Path] = ...,
    fps: float = ...,
    width: int = ...,
    height: int = ...,
    seconds: Optional[float] = ...,
) -> Dict[str, Any]: ...
def fit(
    *,
    input: _Path,
    format: Literal['auto', 'qtm', 'csv', 'video'] = ...,
    model: Literal['ideal', 'linear', 'quadratic'] = ...,
    fit_gravity: bool = ...,
    gravity: float = ...,
    fps: Optional[float] = ...,
    metres_per_pixel: Optional[float] = ...,
    unit: Optional[Literal['mm', 'cm', 'm']] = ...,
    up: Optional[Literal['x', 'y', 'z']] = ...,
    flights: Optional[_Path] = ...,
    page: Optional[_Path] = ...,
    plot: Optional[_Path] = ...,
) -> Dict[str, Any]: ...
def take(
    pattern: str,
    *,
    out: _Path,
    truth: Optional[_Path] = ...,
    beat: float = ...,
    dwell: float = ...,
    rate: float = ...,
    seconds: float = ...,
    noise: float = ...,
    tilt: float = ...,
    scale_error: float = ...,
    timing_sd: float = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
    clean: bool = ...,
    seed: int = ...,
) -> str: ...
def siteswap(
    pattern: str,
) -> Dict[str, Any]: ...
def generate(
    *,
    balls: int,
    max_throw: int,
    period: Optional[str] = ...,
    ground: bool = ...,
    excited: bool = ...,
    prime: bool = ...,
    sync: bool = ...,
    multiplex: int = ...,
    jugglers: int = ...,
    simultaneous_catches: bool = ...,
    no_clusters: bool = ...,
    true_multiplex: bool = ...,
    connected: bool = ...,
    juggler_permutations: bool = ...,
    include: Optional[Sequence[str]] = ...,
    exclude: Optional[Sequence[str]] = ...,
    rotations: bool = ...,
    count: bool = ...,
    limit: Optional[int] = ...,
) -> Dict[str, Any]: ...
def transition(
    from_: str,
    to: str,
    *,
    all: bool = ...,
) -> Dict[str, Any]: ...
def robot(
    pattern: str,
    *,
    beat: float,
    dwell_ratio: Optional[float] = ...,
    dwell: Optional[float] = ...,
    early_ones: bool = ...,
    hand_separation: float = ...,
    catch_offset: float = ...,
    catch_height: float = ...,
    depth_offset: Optional[Sequence[float]] = ...,
    passing_distance: float = ...,
    juggler_at: Optional[Sequence[str]] = ...,
    floor_height: float = ...,
    restitution: float = ...,
    cycles: float = ...,
    reach: float = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
) -> Any: ...
def export(
    pattern: str,
    *,
    beat: float,
    dwell_ratio: Optional[float] = ...,
    dwell: Optional[float] = ...,
    early_ones: bool = ...,
    hand_separation: float = ...,
    catch_offset: float = ...,
    catch_height: float = ...,
    depth_offset: Optional[Sequence[float]] = ...,
    passing_distance: float = ...,
    juggler_at: Optional[Sequence[str]] = ...,
    floor_height: float = ...,
    restitution: float = ...,
    format: Literal['jml', 'jif'],
    title: Optional[str] = ...,
    output: Optional[_Path] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
) -> str: ...
def import_pattern(
    file: _Path,
) -> Dict[str, Any]: ...
def reproduce(
    *,
    out: _Path,
) -> Dict[str, Any]: ...
def flights_file(
    *,
    input: _Path,
    output: _Path,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
    wind: Optional[_Point] = ...,
    chunk_rows: int = ...,
) -> str: ...
def positions(
    pattern: str,
    *,
    beat: float,
    dwell_ratio: Optional[float] = ...,
    dwell: Optional[float] = ...,
    early_ones: bool = ...,
    hand_separation: float = ...,
    catch_offset: float = ...,
    catch_height: float = ...,
    depth_offset: Optional[Sequence[float]] = ...,
    passing_distance: float = ...,
    juggler_at: Optional[Sequence[str]] = ...,
    floor_height: float = ...,
    restitution: float = ...,
    ball_radius: Optional[float] = ...,
    periods: float = ...,
    sample_step: float = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
) -> Positions: ...
def montecarlo(
    *,
    pattern: str,
    beat: float,
    dwell_ratio: Optional[float] = ...,
    dwell: Optional[float] = ...,
    early_ones: bool = ...,
    hand_separation: float = ...,
    catch_offset: float = ...,
    catch_height: float = ...,
    depth_offset: Optional[Sequence[float]] = ...,
    passing_distance: float = ...,
    juggler_at: Optional[Sequence[str]] = ...,
    floor_height: float = ...,
    restitution: float = ...,
    sigma_time: float = ...,
    sigma_speed: float = ...,
    sigma_angle: float = ...,
    sigma_azimuth: float = ...,
    speed_angle_correlation: float = ...,
    distribution: Literal['gaussian', 'student-t'] = ...,
    nu: Optional[float] = ...,
    timing_correction: float = ...,
    reach_radius: float = ...,
    ball_radius: Optional[float] = ...,
    min_phase_fraction: float = ...,
    trials: int = ...,
    throws: int = ...,
    no_work_limit: bool = ...,
    seed: int = ...,
    threads: Optional[int] = ...,
    output: Optional[_Path] = ...,
    sweep: Optional[Literal['sigma-time', 'sigma-speed', 'sigma-angle', 'sigma-azimuth']] = ...,
    values: Optional[Sequence[float]] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[Literal['beanbag', 'stage']] = ...,
    drag_coefficient: Optional[str] = ...,
    method: Literal['hodograph', 'integrator'] = ...,
    plot: Optional[_Path] = ...,
    shard: Optional[Tuple[int, int]] = ...,
    client: Any = ...,
    shards: Optional[int] = ...,
) -> Dict[str, Any]: ...
