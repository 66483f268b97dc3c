"""The public functions of cascade_juggling (see the package docstring)."""

from __future__ import annotations

import inspect
import json
import os
from typing import Any, Dict, List, Mapping, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from . import _native
from ._cli import COMMANDS, argv, call, command, docstring, parameters
from ._errors import ParameterError, SiteswapError, from_native

STANDARD_GRAVITY_M_S2 = 9.80665

# ---------------------------------------------------------------------------------
# The model keywords every flying call takes (the CLI's model and wind flags).

MODEL_KEYWORDS = ("gravity", "linear_drag", "quadratic_drag", "ball", "drag_coefficient", "method", "wind")


def _model_argv(model: Mapping[str, Any]) -> List[str]:
    """The model flags of keyword arguments (those left at None are not given)."""
    return argv("throw", {k: v for k, v in model.items() if v is not None})[1:]


_THROWERS: Dict[Tuple[Any, ...], Any] = {}
_MAX_THROWERS = 64
_ORIGIN = (0.0, 0.0, 0.0)


def _thrower(key: Tuple[Any, ...]) -> Any:
    """The native model for the model keywords ``key`` (in MODEL_KEYWORDS order), made
    once and kept (at most _MAX_THROWERS of them)."""
    try:
        t, hashable = _THROWERS.get(key), True
    except TypeError:  # an unhashable value: checked (and refused) by the flags
        t, hashable = None, False
    if t is None:
        try:
            t = _native.Thrower(_model_argv(dict(zip(MODEL_KEYWORDS, key))))
        except _native.NativeError as e:
            raise from_native(e) from None
        if hashable:
            if len(_THROWERS) >= _MAX_THROWERS:
                _THROWERS.clear()
            _THROWERS[key] = t
    return t


def _f(name: str, v: Any) -> float:
    if isinstance(v, bool):
        raise ParameterError(f"{name} must be a number, got {v!r}", name)
    try:
        return float(v)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {v!r}", name) from None


def _point(name: str, v: Any) -> List[float]:
    try:
        p = [float(x) for x in v]
        if len(p) == 3:
            return p
    except (TypeError, ValueError):
        pass
    raise ParameterError(f"{name} must be three numbers x, y, z, got {v!r}", name)


def throw(
    *,
    speed: float,
    angle: float,
    azimuth: float = 0.0,
    from_: Sequence[float] = _ORIGIN,
    catch_height: float = 0.0,
    wind: Optional[Sequence[float]] = None,
    gravity: float = STANDARD_GRAVITY_M_S2,
    linear_drag: Optional[float] = None,
    quadratic_drag: Optional[float] = None,
    ball: Optional[str] = None,
    drag_coefficient: Optional[Any] = None,
    method: str = "hodograph",
) -> Dict[str, Any]:
    # the fast path: the model made once, the numbers converted by the native call
    if wind is not None:
        wind = tuple(_point("wind", wind))
    t = _thrower((gravity, linear_drag, quadratic_drag, ball, drag_coefficient, method, wind))
    try:
        return t.throw(speed, angle, azimuth, from_, catch_height)
    except _native.NativeError as e:
        raise from_native(e) from None
    except (TypeError, ValueError):  # a value that is not a number: say which
        values = (_f("speed", speed), _f("angle", angle), _f("azimuth", azimuth), _point("from_", from_), _f("catch_height", catch_height))
        try:
            return t.throw(*values)
        except _native.NativeError as e:
            raise from_native(e) from None


throw.__doc__ = docstring(
    "throw",
    "Fly one throw in space: flight time, apex, range, landing, catch point and velocity.",
    "dict\n    The document ``cascade throw --json`` prints: the model's parameters, then the "
    "flight (``flight_time_s``, ``apex_height_m``, ``range_m``, ``landing_speed_m_s``, "
    "``landing_position_m``, ...), every number in SI units.",
)

schedule = command(
    "schedule",
    "Positions of every ball of an n-ball cascade over time (the paper's t_{k,m} = kT + mT/n).",
    "dict\n    The document ``cascade schedule --format json`` prints.",
    exclude={"format"},
    fixed=("--format=json",),
)
stability = command(
    "stability",
    "Synchronization, the paper's stability conditions (i)-(vi) and tolerance bounds.",
    "dict\n    The document ``cascade stability --json`` prints.",
)
design = command(
    "design",
    "The ideal and drag-corrected launch a rhythm needs.",
    "dict\n    The document ``cascade design --json`` prints.",
)
lagrange = command(
    "lagrange",
    "Equations of motion from a Lagrangian and a dissipation function, integrated.",
    "dict\n    The document ``cascade lagrange --json`` prints: the final state and the trajectory.",
    exclude={"format"},
)
pattern = command(
    "pattern",
    "A siteswap flown with real physics: launches, dwell timing, collisions.",
    "dict\n    The document ``cascade pattern --json`` prints.",
)


animate = command(
    "animate",
    "Watch a pattern fly: one self-contained HTML viewer (side view, 3D, ladder diagram), or a GIF.",
    "dict\n    The scene ``cascade animate --json`` prints: every number the viewer draws "
    "from (per-throw paths, schedule, margins). With ``out=`` the viewer is also written "
    "there (``interactive=True`` embeds the library as WebAssembly), with ``gif=`` the "
    "side view as an animated GIF.",
)

fit = command(
    "fit",
    "Fit the model to measured throws: a motion-capture take (QTM TSV, CSV or video "
    "tracks) to fitted flights, the siteswap they make and their variability.",
    "dict\n    The document ``cascade fit --json`` prints: ``summary`` (beat, dwell, "
    "siteswap, g, SDs of release time, speed and angles, the paper's bounds), "
    "``flights`` (one per flight, with standard errors), ``rejected_flights``, ``input``, "
    "``warnings``. With ``flights=`` the flights CSV, with ``plot=`` the SVG figure are "
    "also written.",
)


def _take_result(code: int, out: str, args: Dict[str, Any]) -> str:
    return os.fspath(args["out"])


take = command(
    "take",
    "Write a synthetic motion-capture take with known truth (a QTM TSV export).",
    "str\n    The path written (``out``); the true throws go to ``truth=`` as JSON.",
    fixed=(),
    result=_take_result,
)


def _siteswap_result(code: int, out: str, _args: Dict[str, Any]) -> Dict[str, Any]:
    return json.loads(out)


siteswap = command(
    "siteswap",
    "Siteswap notation: validity, balls, period, states, orbits, ground state, prime.",
    "dict\n    The document ``cascade siteswap --json`` prints (``valid`` False and the "
    "``reason`` for a pattern that reads but cannot be juggled; one that does not read "
    "raises SiteswapError). See also :class:`Siteswap`.",
    result=_siteswap_result,
)


generate = command(
    "generate",
    "Every siteswap with given balls, largest throw and period, each once up to "
    "rotation (ground, excited, prime, sync, multiplex, passing), found by a search "
    "over the state graph.",
    "dict\n    ``count`` and ``patterns`` (the siteswap texts), as ``cascade generate "
    "--json`` prints them (at most 1000000 patterns: pass ``limit=`` beyond).",
)

transition = command(
    "transition",
    "The shortest throw sequences from the state one siteswap starts in to the state "
    "another starts in, and back.",
    "dict\n    ``into`` and ``back`` (lists of throw strings, an empty string where none "
    "is needed), their lengths, both patterns' states and balls, as ``cascade "
    "transition --json`` prints them.",
)


def _robot_result(code: int, out: str, args: Dict[str, Any]) -> Any:
    doc = json.loads(out)
    try:
        import pandas as pd
    except ImportError:  # pragma: no cover - pandas is optional
        raise ImportError("robot() returns a DataFrame: pip install pandas") from None
    columns = list(doc["units"])
    frame = pd.DataFrame(doc["rows"], columns=columns)
    frame.attrs = {k: v for k, v in doc.items() if k != "rows"}
    return frame


robot = command(
    "robot",
    "A robot's throw table: for every throw over the cycles, the release, the launch "
    "velocity, the catch, the Jacobian of the catch and the timing, speed and direction "
    "margins (exact and first order).",
    "pandas.DataFrame\n    One row per throw, the columns of ``cascade robot`` (their "
    "units in ``frame.attrs['units']``, the settings in the other ``attrs``).",
    exclude={"format", "output"},
    fixed=("--format", "json"),
    result=_robot_result,
)


def _export_result(code: int, out: str, args: Dict[str, Any]) -> str:
    return os.fspath(args["output"]) if args.get("output") is not None else out


export = command(
    "export",
    "Write a pattern for Juggling Lab (JML, version 3) or Passist (JIF), at this "
    "project's computed release and catch points and times.",
    "str\n    The file's text, or with ``output=`` the path written (whole or not at all).",
    fixed=(),
    result=_export_result,
)

import_pattern = command(
    "import",
    "Read a Juggling Lab (JML) or Passist (JIF) pattern back: its throws and timing, "
    "with the format's rules checked.",
    "dict\n    ``format``, ``title``, ``jugglers``, ``balls``, ``period_s``, ``perm`` and "
    "``throws`` (time, hands, flight time, ball, points), as ``cascade import --json`` "
    "prints them.",
    python_name="import_pattern",
)


def _reproduce_result(code: int, out: str, args: Dict[str, Any]) -> Dict[str, Any]:
    folder = os.fspath(args["out"])
    return {"out": folder, "files": sorted(os.listdir(folder)), "message": out.strip()}


reproduce = command(
    "reproduce",
    "Regenerate the paper's Table 1, Figures 1-11 and errata into a folder.",
    "dict\n    ``out`` (the folder), ``files`` (the names written) and ``message``.",
    fixed=(),
    result=_reproduce_result,
)


def _flights_file_result(code: int, out: str, args: Dict[str, Any]) -> str:
    return os.fspath(args["output"])


flights_file = command(
    "flights",
    "Fly every throw of a CSV file (columns speed_m_s, angle_deg) and write the results.",
    "str\n    The output path (written whole or not at all).",
    fixed=(),
    result=_flights_file_result,
    python_name="flights_file",
)

_montecarlo = command(
    "montecarlo",
    "Monte Carlo survival of a pattern under motor noise, beside the paper's bounds.",
    "dict",
    exclude={"shard"},
    fixed=("--json", "--quiet"),
)
_MC_SIG = inspect.signature(_montecarlo)


def montecarlo(*args: Any, shard: Optional[Tuple[int, int]] = None, client: Any = None, shards: Optional[int] = None, **kwargs: Any) -> Dict[str, Any]:
    """(replaced below by the generated docstring)"""
    if shard is not None and client is not None:
        raise ParameterError("give shard= or client=, not both", "shard")
    if client is not None:
        from ._dask import montecarlo_on

        _MC_SIG.bind(*args, **kwargs)
        return montecarlo_on(client, shards, args, kwargs)
    if shard is None:
        return _montecarlo(*args, **kwargs)
    try:
        i, n = (int(x) for x in shard)
    except (TypeError, ValueError):
        raise ParameterError(f"shard must be a pair (i, n) with 0 <= i < n, got {shard!r}", "shard") from None
    bound = _MC_SIG.bind(*args, **kwargs)
    code, out = call(argv("montecarlo", bound.arguments, ("--quiet", f"--shard={i}/{n}")))
    return json.loads(out)


montecarlo.__signature__ = _MC_SIG.replace(  # type: ignore[attr-defined]
    parameters=[
        *_MC_SIG.parameters.values(),
        inspect.Parameter("shard", inspect.Parameter.KEYWORD_ONLY, default=None),
        inspect.Parameter("client", inspect.Parameter.KEYWORD_ONLY, default=None),
        inspect.Parameter("shards", inspect.Parameter.KEYWORD_ONLY, default=None),
    ]
)
montecarlo.__doc__ = docstring(
    "montecarlo",
    "Monte Carlo survival of a pattern under motor noise, beside the paper's bounds.",
    "dict\n    The document ``cascade montecarlo --json`` prints (a run, or with sweep= a "
    "sweep); with ``shard=(i, n)`` the shard document of slice i of n of the trials, "
    "for :func:`merge`.",
    exclude={"shard"},
).replace(
    "\n\nReturns\n",
    "\nshard : tuple (i, n), default None\n    Run only slice i of n of the trials and return its shard document.\n"
    "client : dask.distributed.Client, default None\n    Run the trials as shards on the client's workers and merge them: the "
    "result equals the serial run's for the same seed.\n"
    "shards : int, default None\n    With client=: the number of shards (default: 4 per worker, at most the trials).\n"
    "\nReturns\n",
)


def merge(shards: Sequence[Any]) -> Dict[str, Any]:
    """Combine the shard documents of one Monte Carlo run into the whole run's result.

    Parameters
    ----------
    shards : sequence of dict, str or os.PathLike
        The shard documents (as :func:`montecarlo` with ``shard=`` returns them), their
        JSON text, or files holding them.

    Returns
    -------
    dict
        The document ``cascade merge --json`` prints: equal to the serial run's.
    """
    docs: List[Tuple[str, str]] = []
    for k, s in enumerate(shards):
        if isinstance(s, Mapping):
            docs.append((f"shard {k}", json.dumps(s)))
        elif isinstance(s, str) and s.lstrip().startswith("{"):
            docs.append((f"shard {k}", s))
        elif isinstance(s, (str, os.PathLike)):
            try:
                with open(s, encoding="utf-8") as f:
                    docs.append((os.fspath(s), f.read()))
            except OSError as e:
                from ._errors import CascadeIOError

                raise CascadeIOError(f"cannot read {os.fspath(s)}: {e.strerror}") from None
        else:
            raise ParameterError(f"shards[{k}] must be a shard document, its JSON text or a file, got {type(s).__name__}", "shards")
    if not docs:
        raise ParameterError("shards must hold at least one shard, got none", "shards")
    try:
        return json.loads(_native.merge(docs))
    except _native.NativeError as e:
        raise from_native(e) from None


# ---------------------------------------------------------------------------------
# Siteswaps


class Siteswap:
    """A siteswap pattern and its analysis (``cascade siteswap``).

    ``Siteswap("531")`` reads the pattern; one that does not read raises
    :class:`SiteswapError`. A pattern that reads but cannot be juggled is a Siteswap
    with ``valid`` False and the ``reason``; :meth:`check` raises it.
    """

    def __init__(self, pattern: str) -> None:
        if not isinstance(pattern, str):
            raise SiteswapError(f"a siteswap is text, got {type(pattern).__name__}")
        code, out = call(["siteswap", "--json", "--", pattern])
        self._doc: Dict[str, Any] = json.loads(out)

    @property
    def pattern(self) -> str:
        """The pattern as given."""
        return self._doc["pattern"]

    @property
    def valid(self) -> bool:
        """Whether it can be juggled."""
        return bool(self._doc["valid"])

    @property
    def reason(self) -> Optional[str]:
        """Why it cannot be juggled (None if it can)."""
        return self._doc["reason"]

    @property
    def balls(self) -> Optional[int]:
        """The number of balls (the average throw); None if invalid."""
        return self._doc["balls"]

    @property
    def period(self) -> int:
        """The period as written, in beats."""
        return self._doc["period"]

    @property
    def position(self) -> Optional[int]:
        """Where an invalid pattern's reason is: the 1-based character position of the
        throw it is about (None when valid, or when the reason is the whole pattern's
        average)."""
        return self._doc["position"]

    @property
    def jugglers(self) -> int:
        """The number of jugglers (1 for a solo pattern)."""
        return self._doc["jugglers"]

    @property
    def minimal_period(self) -> int:
        """The shortest period that repeats."""
        return self._doc["minimal_period"]

    @property
    def states(self) -> List[str]:
        """The states before each throw (the landing schedule, 1 = a ball lands)."""
        return list(self._doc["states"])

    @property
    def orbits(self) -> List[Dict[str, Any]]:
        """The orbits: the beats and throws each group of balls follows."""
        return list(self._doc["orbits"])

    @property
    def ground_state(self) -> bool:
        """Whether it is a ground-state pattern."""
        return bool(self._doc["ground_state"])

    @property
    def prime(self) -> bool:
        """Whether no state repeats within a period."""
        return bool(self._doc["prime"])

    def check(self) -> "Siteswap":
        """Raise :class:`SiteswapError` with the reason if it cannot be juggled."""
        if not self.valid:
            raise SiteswapError(f"{self.pattern} is not a valid siteswap: {self.reason}")
        return self

    def to_dict(self) -> Dict[str, Any]:
        """The document ``cascade siteswap --json`` prints."""
        return json.loads(json.dumps(self._doc))

    def fly(self, **kwargs: Any) -> Dict[str, Any]:
        """:func:`pattern` of this siteswap."""
        return pattern(self.pattern, **kwargs)

    def __repr__(self) -> str:
        if self.valid:
            return f"Siteswap({self.pattern!r}: {self.balls} balls, period {self.period})"
        return f"Siteswap({self.pattern!r}: invalid, {self.reason})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Siteswap) and self._doc == other._doc


# ---------------------------------------------------------------------------------
# Arrays

#: The columns of :func:`flights` beyond its inputs (the CLI's flights table in space,
#: from the library's own list).
FLIGHT_COLUMNS = tuple(_native.FLIGHT_COLUMNS)
#: The columns of :func:`aim`.
AIM_COLUMNS = (
    "speed_m_s",
    "elevation_deg",
    "azimuth_deg",
    "launch_vx_m_s",
    "launch_vy_m_s",
    "launch_vz_m_s",
    "flight_time_s",
    "miss_m",
    "iterations",
    "solutions",
)
#: Most throws of one array call (its output is 15 float64 numbers a throw).
MAX_ELEMENTS = 100_000_000


def _floats(name: str, x: Any) -> np.ndarray:
    try:
        a = np.asarray(x)
        if a.dtype.kind in "cbOSUV":
            raise TypeError
        return a.astype(np.float64, copy=False)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be real numbers (an array or a number), got {x!r:.80}", name) from None


def _shape(named: Mapping[str, Tuple[int, ...]]) -> Tuple[int, ...]:
    try:
        shape = np.broadcast_shapes(*named.values())
    except ValueError:
        shapes = ", ".join(f"{k} {v}" for k, v in named.items())
        raise ParameterError(f"the arrays do not broadcast together: {shapes}", next(iter(named))) from None
    size = int(np.prod(shape, dtype=np.float64))
    if size > MAX_ELEMENTS:
        raise ParameterError(f"the arrays broadcast to {size} throws; at most {MAX_ELEMENTS} are allowed in one call (split it)", next(iter(named)))
    return tuple(shape)


def _flat(a: np.ndarray, shape: Tuple[int, ...]) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1)


def _on_error(on_error: str) -> bool:
    if on_error not in ("raise", "nan"):
        raise ParameterError(f"on_error must be 'raise' or 'nan', got {on_error!r}", "on_error")
    return on_error == "nan"


def _frame(columns: Dict[str, np.ndarray]) -> Any:
    try:
        import pandas as pd
    except ImportError:  # pragma: no cover - pandas is optional
        raise ImportError("frame=True needs pandas: pip install pandas") from None
    return pd.DataFrame({k: v.reshape(-1) for k, v in columns.items()})


def flights(
    speed: Any,
    angle: Any,
    *,
    azimuth: Any = 0.0,
    catch_height: Any = 0.0,
    wind: Optional[Sequence[float]] = None,
    gravity: float = STANDARD_GRAVITY_M_S2,
    linear_drag: Optional[float] = None,
    quadratic_drag: Optional[float] = None,
    ball: Optional[str] = None,
    drag_coefficient: Optional[Any] = None,
    method: str = "hodograph",
    on_error: str = "raise",
    frame: bool = False,
) -> Any:
    """Fly many throws at once: numpy arrays (or numbers) in, float64 arrays out.

    The launches broadcast together (any shapes numpy broadcasts, any dtype that
    converts to float64, any strides); every throw is flown exactly as
    :func:`throw` flies it, in parallel on all cores with the GIL released.

    Parameters
    ----------
    speed : array_like
        Launch speed u0, m/s, in [1e-6, 1e5].
    angle : array_like
        Elevation above the horizontal, degrees, in (-90, 90].
    azimuth : array_like, default 0
        Azimuth from +x toward +z, degrees, in [-360, 360].
    catch_height : array_like, default 0
        Catch height relative to the release, m (below the apex of the throw).
    wind, gravity, linear_drag, quadratic_drag, ball, drag_coefficient, method
        The model, as in :func:`throw` (``gravity`` m/s², ``linear_drag`` 1/s,
        ``quadratic_drag`` 1/m, ``wind`` (x, y, z) m/s).
    on_error : 'raise' or 'nan', default 'raise'
        A throw with no flight (a catch above its apex, a bad value) raises the error of
        the first such element (``UnreachableError``, ``ParameterError``), or gives NaN.
    frame : bool, default False
        Return a pandas DataFrame (one row a throw) instead of a dict.

    Returns
    -------
    dict of numpy.ndarray
        Arrays of the broadcast shape under the names of the CLI's flights table:
        the inputs ``speed_m_s``, ``angle_deg``, ``azimuth_deg``, ``catch_height_m``,
        then ``flight_time_s``, ``apex_time_s``, ``apex_height_m`` (NaN for a throw that
        starts level or downward), ``range_m``, ``landing_speed_m_s``,
        ``landing_angle_deg``, the launch velocity ``launch_vx_m_s`` ..., the catch point
        ``landing_x_m`` ... (relative to the release) and velocity ``landing_vx_m_s`` ....
    """
    nan = _on_error(on_error)
    inputs = {
        "speed": _floats("speed", speed),
        "angle": _floats("angle", angle),
        "azimuth": _floats("azimuth", azimuth),
        "catch_height": _floats("catch_height", catch_height),
    }
    shape = _shape({k: v.shape for k, v in inputs.items()})
    flat = [_flat(v, shape) for v in inputs.values()]
    model = _model_argv(dict(zip(MODEL_KEYWORDS, (gravity, linear_drag, quadratic_drag, ball, drag_coefficient, method, wind))))
    try:
        out = _native.flights(*flat, model, nan)
    except _native.NativeError as e:
        raise from_native(e) from None
    columns: Dict[str, np.ndarray] = {
        "speed_m_s": flat[0].reshape(shape),
        "angle_deg": flat[1].reshape(shape),
        "azimuth_deg": flat[2].reshape(shape),
        "catch_height_m": flat[3].reshape(shape),
    }
    for j, name in enumerate(FLIGHT_COLUMNS):
        columns[name] = out[:, j].reshape(shape)
    return _frame(columns) if frame else columns


def aim(
    to: Any,
    *,
    from_: Any = (0.0, 0.0, 0.0),
    flight_time: Any = None,
    speed: Any = None,
    arc: str = "low",
    wind: Optional[Sequence[float]] = None,
    gravity: float = STANDARD_GRAVITY_M_S2,
    linear_drag: Optional[float] = None,
    quadratic_drag: Optional[float] = None,
    ball: Optional[str] = None,
    drag_coefficient: Optional[Any] = None,
    method: str = "hodograph",
    on_error: str = "raise",
    frame: bool = False,
) -> Any:
    """Aim many throws: the launch from ``from_`` to ``to`` in a flight time, or at a speed.

    Points are arrays whose last axis is (x, y, z), m (y up); they broadcast with
    ``flight_time`` or ``speed`` over the leading axes. Each aim is ``cascade aim``'s
    (``Space::aim`` / ``aim_at_speed``), in parallel with the GIL released.

    Parameters
    ----------
    to : array_like, shape (..., 3)
        The target, m, each coordinate in [-1e6, 1e6].
    from_ : array_like, shape (..., 3), default (0, 0, 0)
        The release point, m.
    flight_time : array_like, optional
        Flight time to the target, s (give this or ``speed``).
    speed : array_like, optional
        Launch speed, m/s, in [1e-6, 1e5]: up to two launches reach the target.
    arc : 'low' or 'high', default 'low'
        With ``speed``: the flat throw or the lob (the one launch where only one reaches).
    wind, gravity, linear_drag, quadratic_drag, ball, drag_coefficient, method
        The model, as in :func:`throw`.
    on_error : 'raise' or 'nan', default 'raise'
        An unreachable target raises ``UnreachableError`` (for the first such element),
        or gives NaN.
    frame : bool, default False
        Return a pandas DataFrame instead of a dict.

    Returns
    -------
    dict of numpy.ndarray
        ``speed_m_s``, ``elevation_deg``, ``azimuth_deg`` (in [0, 360)),
        ``launch_vx_m_s``, ``launch_vy_m_s``, ``launch_vz_m_s``, ``flight_time_s``,
        ``miss_m`` (distance from the target when re-flown), ``iterations`` (of the
        solver; NaN at a speed) and ``solutions`` (launches that reach at that speed).
    """
    nan = _on_error(on_error)
    if arc not in ("low", "high"):
        raise ParameterError(f"arc must be 'low' or 'high', got {arc!r}", "arc")
    if (flight_time is None) == (speed is None):
        raise ParameterError("give exactly one of flight_time and speed", "flight_time")
    t = _floats("to", to)
    f = _floats("from_", from_)
    for name, p in (("to", t), ("from_", f)):
        if p.ndim == 0 or p.shape[-1] != 3:
            raise ParameterError(f"{name} must have x, y, z on its last axis (shape (..., 3)), got shape {p.shape}", name)
    given_name = "flight_time" if speed is None else "speed"
    g = _floats(given_name, flight_time if speed is None else speed)
    shape = _shape({"to": t.shape[:-1], "from_": f.shape[:-1], given_name: g.shape})
    tf = _flat(t, shape + (3,))
    ff = _flat(f, shape + (3,))
    gf = _flat(g, shape)
    model = _model_argv(dict(zip(MODEL_KEYWORDS, (gravity, linear_drag, quadratic_drag, ball, drag_coefficient, method, wind))))
    try:
        out = _native.aim(ff, tf, gf if speed is None else None, gf if speed is not None else None, model, arc == "high", nan)
    except _native.NativeError as e:
        raise from_native(e) from None
    columns = {name: out[:, j].reshape(shape) for j, name in enumerate(AIM_COLUMNS)}
    return _frame(columns) if frame else columns


class Positions(NamedTuple):
    """The ball positions of a pattern over time."""

    #: Sample times, s, shape (samples,).
    t_s: np.ndarray
    #: x, y, z of every ball, m, shape (samples, balls, 3) (x horizontal, y up, z depth).
    xyz_m: np.ndarray
    #: Whether each ball is in flight (else in a hand), shape (samples, balls).
    in_flight: np.ndarray


_POS_EXCLUDE = {"trajectory"}
_POS_SIG = inspect.Signature(parameters("pattern", _POS_EXCLUDE))


def positions(*args: Any, **kwargs: Any) -> Positions:
    bound = _POS_SIG.bind(*args, **kwargs)
    words = argv("pattern", bound.arguments)[1:]
    try:
        t, xyz, fly = _native.pattern_positions(words)
    except _native.NativeError as e:
        raise from_native(e) from None
    return Positions(t, xyz, fly)


positions.__signature__ = _POS_SIG  # type: ignore[attr-defined]
positions.__doc__ = docstring(
    "pattern",
    "The position of every ball of a siteswap flown with real physics, over time.",
    "Positions\n    ``t_s`` (samples,), ``xyz_m`` (samples, balls, 3) in m and ``in_flight`` "
    "(samples, balls): the rows ``cascade pattern --trajectory`` writes, every "
    "``sample_step`` s over ``periods`` periods.",
    _POS_EXCLUDE,
)
